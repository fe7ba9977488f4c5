"""The compiled-model cache: ``.mjb`` files under ``$OMNITWIN_CACHE_DIR`` (else ``~/.cache/omnitwin``),
keyed by a sha256 of every input of the generator (:func:`model_key`).

Building and compiling the 10 m x 10 m floor takes minutes, so the engine compiles each distinct
model once. A stale hit would silently simulate another model, so the key covers the inputs
(floor, parameters, boxes, window size), every module-level constant of the generator's modules,
and the sha256 of their source files: editing the generator invalidates the cache by itself.

A cache file checks itself. It is a header line ``omnitwin-mjb 1 <key> <sha256 of the model bytes>
<size>`` then MuJoCo's .mjb bytes, written in one atomic write (omnitwin/io/atomic.py). On load the
header must name the key that was asked for and the bytes must hash to its checksum, and the
model must have the bodies, actuators and boxes of the floor it was asked for
(:func:`check_model`), before the first step. A file that fails any of these (torn by a full
disk, damaged, another model copied under this key) is removed and rebuilt, with one warning line
on stderr. A cache that cannot be written (a full disk) is a warning too: the run goes on with
the model it compiled.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType

import mujoco
import numpy as np

from omnitwin.engines.mujoco import build, names, parts
from omnitwin.engines.plant import BoxBody
from omnitwin.io.atomic import WriteError, write_atomic
from omnitwin.model import floor as floor_module
from omnitwin.model import geometry
from omnitwin.model import params as params_module
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams, as_dict

# Bump to invalidate every cached model by hand (the source hash below usually does it already).
GENERATOR_VERSION = "3"
HEADER_MAGIC = b"omnitwin-mjb 1"
MAX_HEADER_BYTES = 256
WHEELS_PER_MODULE = 3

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


def mjb_bytes(model: mujoco.MjModel) -> bytes:
    """MuJoCo's .mjb serialisation of model."""
    buf = np.empty(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buf)
    return buf.tobytes()


def save_mjb_atomic(model: mujoco.MjModel, path: Path) -> None:
    """Write the compiled model to path (a plain .mjb) through the project's one atomic-file route
    (omnitwin/io/atomic.py): temporary, fsync, size check, rename, folder fsync."""
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, mjb_bytes(model))


def cache_entry(key: str, payload: bytes) -> bytes:
    """A cache file's bytes: the self-checking header line, then the .mjb payload."""
    header = b" ".join((HEADER_MAGIC, key.encode(), hashlib.sha256(payload).hexdigest().encode(), str(len(payload)).encode()))
    return header + b"\n" + payload


def read_cache_entry(path: Path, key: str) -> bytes:
    """The .mjb payload of a cache file, checked against its header; ValueError says what is wrong."""
    data = path.read_bytes()
    end = data.find(b"\n", 0, MAX_HEADER_BYTES)
    fields = data[:end].split(b" ") if end > 0 else []
    if len(fields) != 5 or b" ".join(fields[:2]) != HEADER_MAGIC:
        raise ValueError("no omnitwin cache header")
    payload = data[end + 1 :]
    if fields[2].decode(errors="replace") != key:
        raise ValueError("its header names another model's key")
    if fields[4] != str(len(payload)).encode():
        raise ValueError(f"{len(payload)} model bytes, its header says {fields[4].decode(errors='replace')}")
    if hashlib.sha256(payload).hexdigest().encode() != fields[3]:
        raise ValueError("the model bytes do not match their checksum")
    return payload


def model_bodies(floor: Floor, params: ConveyorParams, n_boxes: int, n_slots: int | None) -> int:
    """Bodies of the compiled model of the full floor (n_slots None) or of a window of n_slots wheel
    slots (each one hub and its rollers, as build.build_window_spec makes it)."""
    if n_slots is None:
        return build.n_bodies(floor.n_modules, params, n_boxes)
    return 1 + n_boxes + n_slots * (1 + 2 * params.wheel.roller_count)


def model_motors(floor: Floor, n_slots: int | None) -> int:
    """Motors of the compiled model: every wheel of the floor, or one per wheel slot."""
    return WHEELS_PER_MODULE * floor.n_modules if n_slots is None else n_slots


def check_model(
    model: mujoco.MjModel, floor: Floor, params: ConveyorParams, packages: Sequence[BoxBody], obstacles: Sequence[BoxBody], n_slots: int | None
) -> None:
    """ValueError unless model has the bodies and actuators of this floor (or window) and every
    package and obstacle body, by name, with its size [m] and mass [kg]."""
    bodies, motors = model_bodies(floor, params, len(packages) + len(obstacles), n_slots), model_motors(floor, n_slots)
    if model.nbody != bodies or model.nu != motors:
        raise ValueError(f"{model.nbody} bodies and {model.nu} actuators; this floor needs {bodies} and {motors}")
    for box, body_name in [(b, names.package_body_name(b.name)) for b in packages] + [(b, names.obstacle_body_name(b.name)) for b in obstacles]:
        body_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body_name)
        if body_id < 0:
            raise ValueError(f"no body {body_name!r}")
        geom = model.body_geomadr[body_id]
        size_ok = np.allclose(2.0 * model.geom_size[geom], (box.length_m, box.width_m, box.height_m), rtol=1e-9)
        if not size_ok or (box in packages and not np.isclose(model.body_mass[body_id], box.mass_kg)):
            raise ValueError(f"body {body_name!r} is not the {box.length_m:g} x {box.width_m:g} x {box.height_m:g} m box asked for")


def _warn(path: Path, reason: str) -> None:
    print(f"omnitwin: warning: model cache {path}: {reason}; rebuilt", file=sys.stderr)


def _load(path: Path, key: str, check) -> mujoco.MjModel | None:
    """The cached model at path if it passes every check; else None (the file is removed, one warning)."""
    try:
        payload = read_cache_entry(path, key)
        model = mujoco.MjModel.from_binary_path(path.name, {path.name: payload})
        check(model)
        return model
    except (OSError, ValueError) as exc:
        _warn(path, str(exc) if isinstance(exc, ValueError) else f"cannot be read ({exc.strerror or exc})")
    try:
        path.unlink(missing_ok=True)
    except OSError:
        pass
    return None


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
    loaded from ``cache_dir()/floor_<model_key>.mjb`` when present and whole (module docstring),
    else built, compiled and saved there atomically."""
    key = model_key(floor, params, packages, obstacles, n_slots)
    path = cache_dir() / f"floor_{key}.mjb"

    def check(model: mujoco.MjModel) -> None:
        check_model(model, floor, params, packages, obstacles, n_slots)

    if use_cache and path.is_file():
        model = _load(path, key, check)
        if model is not None:
            return model
    model = build.build_spec(floor, params, packages, obstacles, n_slots).compile()
    check(model)  # the generator and this check agree, or the check is wrong: fail loudly
    if use_cache:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_atomic(path, cache_entry(key, mjb_bytes(model)))
        except OSError as exc:  # WriteError included: the run goes on with the model it compiled
            reason = exc if isinstance(exc, WriteError) or not exc.strerror else exc.strerror
            print(f"omnitwin: warning: model cache {path}: not saved ({reason})", file=sys.stderr)
    return model
