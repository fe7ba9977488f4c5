"""`omnitwin validate`: the twin's validation items against their budgets (analysis/validate.py)."""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys

from omnitwin.analysis.validate import format_table, run_validation
from omnitwin.analysis.validate_camera import run_camera_validation
from omnitwin.cli.args import EXIT_FAILED, UsageError, output_file, positive_float
from omnitwin.engines.mujoco.build import MAX_PHYSICS_STEP_S
from omnitwin.io.atomic import write_json_atomic
from omnitwin.model.params import CONTACT_SETS, PARAMETER_SETS, parameter_set

CONTROL_STEP_S = 0.01  # the probes step in 10 ms control steps too: the physics step must divide it
MIN_PHYSICS_STEP_S = 1e-5  # the scenario file's smallest physics_step_s: 1,000 steps per control step


def check_step(step_s: float) -> float:
    """The physics step [s], or UsageError: at most MAX_PHYSICS_STEP_S and a divisor of 10 ms."""
    if step_s > MAX_PHYSICS_STEP_S:
        raise UsageError(f"--step must be <= {MAX_PHYSICS_STEP_S} s (the largest validated physics step), got {step_s!r}")
    if step_s < MIN_PHYSICS_STEP_S:
        raise UsageError(f"--step must be >= {MIN_PHYSICS_STEP_S:g} s (at most 1,000 physics steps per control step), got {step_s!r}")
    n = CONTROL_STEP_S / step_s
    if not math.isclose(n, round(n), rel_tol=1e-9):
        raise UsageError(f"--step must divide the 10 ms control step (e.g. 0.001 or 0.002), got {step_s!r}")
    return step_s


def cmd_validate(args: argparse.Namespace) -> int:
    step_s = check_step(args.step)
    if args.json is not None:
        write_json_atomic(
            args.json, {"params": "camera" if args.camera else args.params, "contact": args.contact, "step_s": step_s, "passed": None, "status": "running"}
        )
    progress = lambda name: print(f"  {name} ...", file=sys.stderr, flush=True)  # noqa: E731
    params = dataclasses.replace(parameter_set(args.params), contact=args.contact)
    result = run_camera_validation(progress) if args.camera else run_validation(params, step_s, progress=progress)
    print(format_table(result))
    if args.json is not None:
        write_json_atomic(args.json, result.as_dict())
    return 0 if result.passed else EXIT_FAILED


def add_validate_parser(sub) -> None:
    p = sub.add_parser("validate", help="measure the MuJoCo twin against its validation budgets (exit 1 if any fails)")
    p.add_argument("--params", choices=sorted(PARAMETER_SETS), default="physical", help="parameter set (default: physical)")
    p.add_argument("--step", type=positive_float("--step"), default=MAX_PHYSICS_STEP_S, help="physics step [s] (default: 0.002)")
    p.add_argument("--contact", choices=CONTACT_SETS, default="default", help="the twin's contact set (default: default; low_damping for slip studies)")
    p.add_argument("--json", type=output_file("--json"), metavar="FILE", help="also write the items and raw results as JSON")
    p.add_argument("--camera", action="store_true", help="instead: the camera model's detection errors, rate and cost per frame (analysis/validate_camera.py)")
    p.set_defaults(func=cmd_validate)
