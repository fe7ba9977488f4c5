"""`omnitwin build-model`: write a floor's MJCF (scene.xml + assets/) and its compiled .mjb."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from omnitwin.cli.args import UsageError, floor_size, int_in_range
from omnitwin.engines.mujoco import build, parts, scene_files
from omnitwin.engines.mujoco.cache import mjb_bytes, model_bodies
from omnitwin.io.atomic import ensure_writable_dir, write_atomic
from omnitwin.io.paths import output_path
from omnitwin.model.floor import Floor
from omnitwin.model.params import PARAMETER_SETS
from omnitwin.scenario.limits import MUJOCO_MAX_BODIES

MAX_SLOTS = 10_000  # far above any model under MUJOCO_MAX_BODIES: the body count is the real cap


def add_build_model_parser(sub) -> None:
    p = sub.add_parser("build-model", help="write a floor's scene.xml (+ assets/) and compiled scene.mjb")
    p.add_argument("--floor", type=floor_size, required=True, metavar="WxH", help="floor size in metres, e.g. 2x1.5")
    p.add_argument("--params", choices=sorted(PARAMETER_SETS), default="physical", help="parameter set (default: physical)")
    p.add_argument("--layout", choices=("full", "window"), default="full", help="every module (full) or a pool of movable wheel slots (window)")
    p.add_argument("--slots", type=int_in_range("--slots", 1, MAX_SLOTS), help="window layout: number of wheel slots (default 1)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output directory (created)")
    p.set_defaults(func=cmd_build_model)


def cmd_build_model(args: argparse.Namespace) -> int:
    if args.slots is not None and args.layout != "window":
        raise UsageError("--slots needs --layout window")
    try:
        floor = Floor(*args.floor)
    except ValueError as exc:
        raise UsageError(f"--floor: {exc}") from None
    if floor.n_modules < 1:
        raise UsageError(f"--floor {args.floor[0]:g}x{args.floor[1]:g} holds no module")
    params = PARAMETER_SETS[args.params]
    n_slots = (args.slots or 1) if args.layout == "window" else None
    bodies = model_bodies(floor, params, 0, n_slots)
    if bodies > MUJOCO_MAX_BODIES:
        flag = "--slots" if n_slots is not None else "--floor"
        raise UsageError(f"{flag}: the model would have {bodies:,} bodies; at most {MUJOCO_MAX_BODIES:,}")
    if args.out.exists() and not args.out.is_dir():
        raise UsageError(f"--out {args.out} exists and is not a directory")
    assets = parts.mesh_assets(params)
    # every path checked (no symlink out of --out) before anything is built or written
    scene, mjb = output_path(args.out, "scene.xml"), output_path(args.out, "scene.mjb")
    asset_paths = {name: output_path(args.out, "assets", name) for name in assets}
    out = ensure_writable_dir(args.out)  # before the build: a folder that cannot be written fails at once
    started = time.perf_counter()

    def say(what: str) -> None:  # progress of a long build, on stderr when someone watches (a terminal)
        if sys.stderr.isatty():
            print(f"build-model: {what} ({time.perf_counter() - started:.0f} s)", file=sys.stderr, flush=True)

    xml = scene_files.scene_xml(floor, params, (), (), n_slots, progress=lambda done, total: say(f"scene.xml: {done}/{total} modules"))
    spec = build.build_spec(floor, params, n_slots=n_slots, progress=lambda done, total: say(f"scene.mjb: {done}/{total} modules added"))
    say("compiling")
    model = spec.compile()
    ensure_writable_dir(output_path(out, "assets"))
    for name, data in assets.items():
        write_atomic(asset_paths[name], data)
    write_atomic(scene, xml.encode())
    write_atomic(mjb, mjb_bytes(model))
    say(f"wrote {mjb}")
    print(scene)
    print(mjb)
    return 0
