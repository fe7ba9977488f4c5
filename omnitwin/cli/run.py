"""`omnitwin run`: one scenario on one engine; metrics JSON and a Rerun recording."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from omnitwin.cli.args import EXIT_FAILED, EXIT_INTERRUPTED, UsageError, member_index, positive_float, seed
from omnitwin.cli.progress import Progress
from omnitwin.cli.signals import StopOnSignal
from omnitwin.io.atomic import ensure_writable_dir, write_json_atomic
from omnitwin.io.paths import output_path
from omnitwin.io.recording import RerunRecorder
from omnitwin.model.params import PARAMETER_SETS
from omnitwin.scenario.limits import check_run_size
from omnitwin.scenario.load import ENGINES, Scenario, load_scenario, with_controller
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import SWITCHABLE_CONTROLLERS
from omnitwin.sim.plugins import is_reference, make_controller
from omnitwin.sim.runner import run_scenario


def summary(metrics: dict) -> str:
    lines = [
        f"{metrics['scenario']} on {metrics['engine']} ({metrics['parameter_set']} parameters, seed {metrics['seed']}"
        + (f", member {metrics['member']}" if metrics.get("member") else "")
        + "): "
        f"{metrics['sim_time_s']:.2f} s simulated in {metrics['wall_time_s']:.2f} s "
        f"({metrics['real_time_factor']:.1f}x real time)",
        f"min clearance {metrics['min_clearance_m'] if metrics['min_clearance_m'] is None else round(metrics['min_clearance_m'], 3)} m, "
        f"collisions {metrics['collisions']}, warnings {metrics['warnings']}" + (f", {metrics['aborted']}" if metrics.get("aborted") else ""),
        f"{'package':<8}{'ctrl':<6}{'conv [s]':>10}{'rms err [m]':>13}{'final err [m]':>15}{'path rms [m]':>14}{'final path [m]':>16}",
    ]

    def f(v: float | None) -> str:
        return "-" if v is None else f"{v:.3f}"

    for p in metrics["packages"]:
        lines.append(
            f"{p['name']:<8}{controller_label(p['controller']):<6}{f(p['convergence_time_s']):>10}{f(p['rms_error_m']):>13}"
            f"{f(p['final_error_m']):>15}{f(p['path_rms_error_m']):>14}{f(p['final_path_error_m']):>16}"
        )
    return "\n".join(lines)


def run_one(
    scenario: Scenario,
    engine: str,
    out_dir: Path,
    seed: int | None,
    duration: float | None,
    record: bool,
    record_hz: float,
    quiet: bool = False,
    params: str | None = None,
    controller: str | None = None,
    member: int = 0,
) -> dict:
    scenario = member_scenario(scenario.with_overrides(seed=seed, duration_s=duration), member)
    stem = f"{scenario.name}.{engine}" + (f".m{member}" if member else "")
    if controller is not None:  # every tracked package switched (issue 17), or your own controller: its own file names
        scenario = with_controller(scenario, controller)
        stem += f".{controller_label(controller)}"
    if params is not None and params != scenario.parameter_set:
        scenario = replace(scenario, parameter_set=params)
        stem += f".{params}"  # never overwrite the scenario's own-set files
    metrics_path = output_path(out_dir, f"{stem}.metrics.json")  # both checked before simulating
    recorders = [RerunRecorder(output_path(out_dir, f"{stem}.rrd"), record_hz)] if record else []
    with StopOnSignal() as stop:
        result = run_scenario(
            scenario, engine, tuple(recorders), progress=None if quiet else Progress(f"{scenario.name}/{engine}"), stop_requested=lambda: stop.requested
        )
    write_json_atomic(metrics_path, result.metrics)
    if not quiet:
        print(summary(result.metrics))
        print(f"wrote {metrics_path}" + "".join(f", {r.path}" for r in recorders))
    return result.metrics


def cmd_run(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario, engine=args.engine)  # bad input fails before anything is created
    duration = args.duration if args.duration is not None else scenario.duration_s
    if duration < scenario.control_period_s:
        raise UsageError(f"--duration {duration:g} s is shorter than one control period ({scenario.control_period_s:g} s)")
    check_run_size(scenario.with_overrides(duration_s=duration))
    checked_controller(args.controller)
    out_dir = ensure_writable_dir(args.out)
    record = not args.no_record
    metrics = run_one(
        scenario, args.engine, out_dir, args.seed, args.duration, record, args.record_hz, params=args.params, controller=args.controller, member=args.member
    )
    if metrics.get("aborted"):
        print(f"omnitwin: run stopped: {metrics['aborted']}", file=sys.stderr)
        return EXIT_FAILED if metrics.get("diverged") else EXIT_INTERRUPTED
    return 0


def add_run_parser(sub) -> None:
    run = sub.add_parser("run", help="run one scenario, write metrics and a Rerun recording")
    run.add_argument("scenario")
    run.add_argument("--engine", choices=ENGINES, default="mujoco")
    run.add_argument("--out", default="runs")
    run.add_argument("--seed", type=seed)
    run.add_argument("--duration", type=positive_float("--duration"))
    run.add_argument("--no-record", action="store_true", help="do not write the .rrd recording")
    run.add_argument("--record-hz", type=positive_float("--record-hz"), default=50.0)
    run.add_argument("--params", choices=tuple(PARAMETER_SETS), help="parameter set instead of the scenario's own")
    add_controller_flag(run)
    run.add_argument("--member", type=member_index, default=0, help="ensemble member: 0 the file as written, k > 0 perturbed (members.py)")
    run.set_defaults(func=cmd_run)


def controller_name(value: str) -> str:
    """An argparse type: a shipped controller's name, or your own as module:attr or file.py:attr."""
    if value in SWITCHABLE_CONTROLLERS or is_reference(value):
        return value
    raise argparse.ArgumentTypeError(f"unknown controller {value!r}; valid: {', '.join(SWITCHABLE_CONTROLLERS)}, or your own as module:attr or file.py:attr")


def checked_controller(name: str | None) -> str | None:
    """name, after importing and building your own controller once: a bad reference fails here
    (exit 2, one line), before any run starts."""
    if name is not None and is_reference(name):
        make_controller(name)
    return name


def controller_label(name: str) -> str:
    """The part of a controller's name that goes into file names: a reference's attribute."""
    return name.rpartition(":")[2] if is_reference(name) else name


def add_controller_flag(parser) -> None:
    parser.add_argument(
        "--controller",
        type=controller_name,
        help="switch every tracked package to fstc, pid or pose, or drive the floor with your own controller: module:attr or path/to/file.py:attr",
    )
