"""MJCF files of the twin's scenes for inspection (``omnitwin build-model``, models/): the text of
a scene built by :mod:`omnitwin.engines.mujoco.build`, meshes referenced from ``assets/``."""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from pathlib import Path

import mujoco
import numpy as np

from omnitwin.engines.mujoco import names, parts
from omnitwin.engines.mujoco.build import _add_module, _classes, _scene_spec, build_window_spec, n_bodies
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams


def scene_xml(
    floor: Floor,
    params: ConveyorParams,
    packages: Sequence[BoxBody] = (),
    obstacles: Sequence[BoxBody] = (),
    n_slots: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> str:
    """MJCF text of the scene (full floor: :func:`floor_xml`, progress as there), meshes from ``assets/``."""
    if n_slots is None:
        return floor_xml(floor, params, packages, obstacles, progress)
    return spec_xml(build_window_spec(floor, params, n_slots, packages, obstacles))


def spec_xml(spec: mujoco.MjSpec) -> str:
    """MJCF text of a scene spec, meshes referenced from ``assets/``, saved as written in the spec
    (savecompiled off: MjSpec.to_xml otherwise compiles the spec first, minutes on the full floor).
    The spec is left as it was (compilable from its in-memory assets)."""
    meshdir, savecompiled = spec.meshdir, spec.compiler.savecompiled
    spec.meshdir, spec.compiler.savecompiled = "assets", False
    try:
        return spec.to_xml()
    finally:
        spec.meshdir, spec.compiler.savecompiled = meshdir, savecompiled


ROW_XML_SKIP = ("sun", "ground_visual")  # a row spec's own scene elements, not copied into the floor's XML


def floor_xml(
    floor: Floor,
    params: ConveyorParams,
    packages: Sequence[BoxBody] = (),
    obstacles: Sequence[BoxBody] = (),
    progress: Callable[[int, int], None] | None = None,
) -> str:
    """MJCF text of :func:`build_floor_spec`'s scene without writing that spec: MjSpec.to_xml
    compiles the spec first, and compiling the 10 m x 10 m floor costs minutes (mj_setConst grows
    as bodies x dofs). The scene without modules and one spec per lattice row (same classes,
    meshes and element names) are written by MjSpec, and the rows' bodies, geoms and actuators
    are moved into the scene's XML tree in floor order (tests/test_mjcf.py compiles both and
    compares the models). progress(done, total) after each row."""
    n_total = n_bodies(floor.n_modules, params, len(packages) + len(obstacles))
    extent = (floor.width_m, floor.height_m)
    root = ET.fromstring(spec_xml(_scene_spec(params, extent, n_total, packages, obstacles)))
    world, actuators = root.find("worldbody"), root.find("actuator")
    if actuators is None:
        actuators = ET.SubElement(root, "actuator")
    assert world is not None  # spec_xml always writes a worldbody
    centres = floor.module_centres_xy
    row_of = np.round(centres[:, 1] / (floor.module.width_m * math.sqrt(3.0) / 2.0)).astype(int)
    done = 0
    for r in np.unique(row_of):  # modules are numbered row by row, so this keeps the floor order
        members = np.flatnonzero(row_of == r)
        row = _scene_spec(params, extent, n_bodies(len(members), params, 0), (), ())
        for k in members:
            _add_module(row, centres[k], params, _classes(row), names.module_prefix(int(k)))
        tree = ET.fromstring(spec_xml(row))
        row_world, row_actuators = tree.find("worldbody"), tree.find("actuator")
        assert row_world is not None and row_actuators is not None  # spec_xml always writes both
        world.extend(e for e in row_world if e.get("name") not in ROW_XML_SKIP)
        actuators.extend(row_actuators)
        done += len(members)
        if progress is not None:
            progress(done, floor.n_modules)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode") + "\n"


def write_model(
    floor: Floor,
    params: ConveyorParams,
    out_dir: str | os.PathLike,
    packages: Sequence[BoxBody] = (),
    obstacles: Sequence[BoxBody] = (),
    n_slots: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write ``out_dir/scene.xml`` and its meshes to ``out_dir/assets/``; returns the scene path.
    The full floor's text comes from :func:`floor_xml` (progress as there)."""
    out = Path(out_dir)
    (out / "assets").mkdir(parents=True, exist_ok=True)
    for name, data in parts.mesh_assets(params).items():
        (out / "assets" / name).write_bytes(data)
    path = out / "scene.xml"
    path.write_text(scene_xml(floor, params, packages, obstacles, n_slots, progress))
    return path
