"""`omnitwin bench`: speed figures of both engines (omnitwin/analysis/bench.py), never asserted."""

from __future__ import annotations

import argparse
import shutil
from dataclasses import replace
from pathlib import Path

from omnitwin.analysis.bench import DEFAULT_SCENARIO, bench, format_report, lane_packages_scenario
from omnitwin.analysis.bench_twin import SideRun
from omnitwin.cli.args import UsageError, floor_size, int_in_range, output_file, positive_float
from omnitwin.io.atomic import write_json_atomic
from omnitwin.model.floor import Floor
from omnitwin.model.params import PARAMETER_SETS
from omnitwin.scenario.limits import check_engine_limits, check_run_size
from omnitwin.scenario.load import load_scenario
from omnitwin.scenario.schema import SWITCHABLE_CONTROLLERS, with_controller

# lanes 0.6 m apart at most on a 10 m floor: more would start overlapping
_lane_count = int_in_range("--packages", 1, 16)
_members_arg = int_in_range("--members", 1, 1024)
MAX_SHORT_S = 600.0


def add_bench_parser(sub) -> None:
    p = sub.add_parser("bench", help="measure the twin's speed (and the ideal engine's) on the four-package scenario")
    p.add_argument("--scenario", default=str(DEFAULT_SCENARIO))
    p.add_argument("--floor", type=floor_size, help="WxH in metres; packages then run on straight lanes")
    p.add_argument("--packages", type=_lane_count, help="N packages on straight lanes instead of the scenario's")
    p.add_argument("--duration", type=positive_float("--duration"))
    p.add_argument("--layout", choices=("auto", "window", "full"), default="auto")
    p.add_argument("--params", choices=sorted(PARAMETER_SETS), help="the parameter set (default: the scenario's)")
    p.add_argument("--controller", choices=SWITCHABLE_CONTROLLERS, help="every tracked package's controller (default: the scenario's)")
    p.add_argument("--no-record", action="store_true")
    p.add_argument("--levers", action="store_true", help="also measure each speed lever alone")
    p.add_argument("--members", type=_members_arg, default=64, help="ideal batch size (default 64)")
    p.add_argument("--short", type=positive_float("--short"), default=3.0, help="simulated seconds of the batch, concurrency and scaling rows")
    p.add_argument("--scaling", action="store_true", help="also the twin's cost against packages (1..24) and floor area")
    p.add_argument("--envs", action="store_true", help="only the environments' throughput (Track-v0's VectorEnv; needs the [envs] extra)")
    p.add_argument("--env-steps", type=int_in_range("--env-steps", 1, 100000), default=300, help="timed vector steps per --envs row (default 300)")
    p.add_argument(
        "--env-warmup",
        type=int_in_range("--env-warmup", 0, 100000),
        default=None,
        help="untimed vector steps first (default 1000: autoresets at their steady rate)",
    )
    p.add_argument(
        "--side-by-side",
        action="append",
        default=[],
        metavar="LABEL=PYTHON[:TREE]",
        help="also run the scenario file with this interpreter (e.g. another MuJoCo version) and code tree, beside this one; repeatable",
    )
    p.add_argument("--json", type=output_file("--json"), help="write the figures to this file")
    p.set_defaults(func=cmd_bench)


def cmd_bench_envs(args: argparse.Namespace) -> int:
    from omnitwin.envs.bench import WARMUP_STEPS, bench_envs, format_rows  # noqa: PLC0415  (gymnasium: the optional [envs] extra)

    report = bench_envs(args.env_steps, warmup=WARMUP_STEPS if args.env_warmup is None else args.env_warmup)
    print(format_rows(report))
    if args.json:
        write_json_atomic(args.json, report)
    return 0


def _side_run(text: str) -> SideRun:
    """LABEL=PYTHON[:TREE] -> SideRun; the interpreter and the tree must exist."""
    label, sep, rest = text.partition("=")
    python, _, tree = rest.partition(":")
    if not sep or not label or not python:
        raise UsageError(f"--side-by-side: {text!r} is not LABEL=PYTHON[:TREE]")
    if shutil.which(python) is None:
        raise UsageError(f"--side-by-side: no interpreter {python!r}")
    if tree and not Path(tree, "omnitwin").is_dir():
        raise UsageError(f"--side-by-side: {tree!r} holds no omnitwin package")
    return SideRun(label, python, tree or None)


def cmd_bench(args: argparse.Namespace) -> int:
    if args.envs:
        if args.params is not None or args.controller is not None:
            raise UsageError("--params and --controller set the twin's scenario run; --envs measures Track-v0's own tasks")
        return cmd_bench_envs(args)
    scenario = load_scenario(args.scenario)
    if args.floor is not None:
        scenario = replace(scenario, floor=Floor(args.floor[0], args.floor[1], margin_m=scenario.floor.margin_m))
    if args.packages is not None or args.floor is not None:
        scenario = lane_packages_scenario(scenario, args.packages or len(scenario.packages))
    if args.duration is not None:
        scenario = scenario.with_overrides(duration_s=args.duration)
    if args.params is not None:
        scenario = replace(scenario, parameter_set=args.params)
    if args.controller is not None:
        scenario = with_controller(scenario, args.controller)
    side = [_side_run(text) for text in args.side_by_side]
    check_run_size(scenario)
    check_engine_limits(scenario, "mujoco")
    if args.short > MAX_SHORT_S:
        raise UsageError(f"--short must be <= {MAX_SHORT_S:g} s, got {args.short:g}")
    report = bench(
        scenario,
        record=not args.no_record,
        layout=args.layout,
        levers=args.levers,
        members=args.members,
        short_s=args.short,
        with_scaling=args.scaling,
        side_runs=side,
        scenario_path=args.scenario,
        controller=args.controller,
    )
    print(format_report(report))
    if args.json:
        write_json_atomic(args.json, report)
    return 0
