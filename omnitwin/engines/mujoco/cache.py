"""The compiled-model cache: ``.mjb`` files under ``$OMNITWIN_CACHE_DIR`` (else ``~/.cache/omnitwin``),
keyed by a sha256 of every input of the generator (:func:`model_key`).

Building and compiling the 10 m x 10 m floor takes minutes, so the engine compiles each distinct
model once. A stale hit would silently simulate another model, so the key covers the inputs
(floor, parameters, boxes, window size), every module-level constant of the generator's modules,
and the sha256 of their source files: editing the generator invalidates the cache by itself.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType

import mujoco

from omnitwin.engines.mujoco import build, names, parts
from omnitwin.engines.plant import BoxBody
from omnitwin.io.atomic import make_temp, publish
from omnitwin.model import floor as floor_module
from omnitwin.model import geometry
from omnitwin.model import params as params_module
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams, as_dict

# Bump to invalidate every cached model by hand (the source hash below usually does it already).
GENERATOR_VERSION = "3"

# Modules whose code or constants shape the compiled model.
GENERATOR_MODULES: tuple[ModuleType, ...] = (build, names, parts, floor_module, geometry, params_module)


def cache_dir() -> Path:
    """$OMNITWIN_CACHE_DIR, else ~/.cache/omnitwin."""
    env = os.environ.get("OMNITWIN_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "omnitwin"


@functools.cache
def generator_source_sha256() -> str:
    """sha256 over the source files of GENERATOR_MODULES (read once per process)."""
    h = hashlib.sha256()
    for module in GENERATOR_MODULES:
        h.update(module.__name__.encode() + b"\0")
        assert module.__file__ is not None  # our own source modules: always loaded from a file
        h.update(Path(module.__file__).read_bytes())
    return h.hexdigest()


def generator_constants() -> dict[str, object]:
    """Every UPPER_CASE module-level number, string or tuple of the generator's own modules
    (engines.mujoco.build, names, parts), as '<module>.<NAME>' -> value, read at call time."""
    out: dict[str, object] = {}
    for module in (build, names, parts):
        for key, value in vars(module).items():
            if key.isupper() and isinstance(value, int | float | str | tuple):
                out[f"{module.__name__}.{key}"] = value
    return out


def _box_dict(b: BoxBody) -> dict:
    return {"name": b.name, "size_m": [b.length_m, b.width_m, b.height_m], "mass_kg": b.mass_kg, "start_xyyaw": list(b.start_xyyaw)}


def model_key(floor: Floor, params: ConveyorParams, packages: Sequence[BoxBody] = (), obstacles: Sequence[BoxBody] = (), n_slots: int | None = None) -> str:
    """sha256 of everything the compiled model depends on: generator version, constants and source,
    MuJoCo version, floor size and module geometry, all parameters, packages, obstacles, and the
    window size (None: the full floor)."""
    payload = {
        "n_slots": n_slots,
        "generator_version": GENERATOR_VERSION,
        "generator_constants": generator_constants(),
        "generator_source_sha256": generator_source_sha256(),
        "mujoco_version": mujoco.__version__,
        "floor": {"width_m": floor.width_m, "height_m": floor.height_m, "margin_m": floor.margin_m, "module": as_dict(floor.module)},
        "params": as_dict(params),
        "packages": [_box_dict(b) for b in packages],
        "obstacles": [_box_dict(b) for b in obstacles],
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()


def save_mjb_atomic(model: mujoco.MjModel, path: Path) -> None:
    """Write the compiled model to path (.mjb) through the project's one atomic-file route
    (omnitwin/io/atomic.py): a temporary naming this process, renamed into place."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = make_temp(path)
    try:
        mujoco.mj_saveModel(model, str(tmp), None)
        publish(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def compile_cached(
    floor: Floor,
    params: ConveyorParams,
    packages: Sequence[BoxBody] = (),
    obstacles: Sequence[BoxBody] = (),
    *,
    n_slots: int | None = None,
    use_cache: bool = True,
) -> mujoco.MjModel:
    """Compiled model of the full floor (n_slots None) or of a window of n_slots module slots,
    loaded from ``cache_dir()/floor_<model_key>.mjb`` when present, else built, compiled and saved
    there (temp file + os.replace, so a crash never leaves a torn file)."""
    path = cache_dir() / f"floor_{model_key(floor, params, packages, obstacles, n_slots)}.mjb"
    if use_cache and path.is_file():
        try:
            return mujoco.MjModel.from_binary_path(str(path))
        except ValueError:  # a file from an incompatible MuJoCo build: rebuild it
            path.unlink(missing_ok=True)
    model = build.build_spec(floor, params, packages, obstacles, n_slots).compile()
    if use_cache:
        save_mjb_atomic(model, path)
    return model
