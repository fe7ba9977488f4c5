"""The `omnitwin` command: run, compare, check, suggest-expect, bench."""

from __future__ import annotations

import argparse
import signal
import sys
import time
from pathlib import Path

from omnitwin.params import PARAMETER_SETS
from omnitwin.scenario import ENGINES, ScenarioError, load_scenario

EXIT_BAD_INPUT = 2


class UsageError(Exception):
    pass


def _positive_float(name: str):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not (value > 0 and value < float("inf")):
            raise argparse.ArgumentTypeError(f"{name} must be a finite number > 0, got {text!r}")
        return value

    return parse


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--seed must be an integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"--seed must be >= 0, got {value}")
    return value


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        print(f"omnitwin: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


class Progress:
    """A one-line progress bar on stderr, only when stderr is a terminal."""

    def __init__(self, label: str) -> None:
        self.label = label
        self.enabled = sys.stderr.isatty()
        self._last = 0.0

    def __call__(self, t: float, total: float) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._last < 0.2 and t < total:
            return
        self._last = now
        frac = min(1.0, t / total)
        bar = "#" * int(30 * frac)
        print(f"\r{self.label} [{bar:<30}] {t:6.2f}/{total:.2f} s", end="", file=sys.stderr, flush=True)
        if frac >= 1.0:
            print(file=sys.stderr)


def _summary(metrics: dict) -> str:
    lines = [
        f"{metrics['scenario']} on {metrics['engine']} ({metrics['parameter_set']} parameters, seed {metrics['seed']}): "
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
            f"{p['name']:<8}{p['controller']:<6}{f(p['convergence_time_s']):>10}{f(p['rms_error_m']):>13}"
            f"{f(p['final_error_m']):>15}{f(p['path_rms_error_m']):>14}{f(p['final_path_error_m']):>16}"
        )
    return "\n".join(lines)


class _StopOnSignal:
    """Ctrl-C / SIGTERM end the run at the next control step; the old handlers come back after."""

    def __init__(self) -> None:
        self.requested = False

    def __enter__(self) -> "_StopOnSignal":
        def handler(signum, frame):  # noqa: ARG001
            self.requested = True

        self._old = {sig: signal.signal(sig, handler) for sig in (signal.SIGTERM, signal.SIGINT)}
        return self

    def __exit__(self, *exc) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)


def run_one(
    path: str, engine: str, out_dir: Path, seed: int | None, duration: float | None, record: bool, record_hz: float, quiet: bool = False, params: str | None = None
) -> dict:
    from omnitwin.io import write_json_atomic
    from omnitwin.runner import run_scenario

    from dataclasses import replace

    scenario = load_scenario(path).with_overrides(seed=seed, duration_s=duration)
    stem = f"{scenario.name}.{engine}"
    if params is not None and params != scenario.parameter_set:
        scenario = replace(scenario, parameter_set=params)
        stem += f".{params}"  # never overwrite the scenario's own-set files
    recorders = []
    if record:
        from omnitwin.recording import RerunRecorder

        recorders.append(RerunRecorder(out_dir / f"{stem}.rrd", record_hz))
    with _StopOnSignal() as stop:
        result = run_scenario(scenario, engine, tuple(recorders), progress=None if quiet else Progress(f"{scenario.name}/{engine}"), stop_requested=lambda: stop.requested)
    metrics_path = out_dir / f"{stem}.metrics.json"
    write_json_atomic(metrics_path, result.metrics)
    if not quiet:
        print(_summary(result.metrics))
        print(f"wrote {metrics_path}" + "".join(f", {r.path}" for r in recorders))
    return result.metrics


def cmd_run(args: argparse.Namespace) -> int:
    from omnitwin.io import ensure_writable_dir

    scenario = load_scenario(args.scenario)  # bad input fails before anything is created
    duration = args.duration if args.duration is not None else scenario.duration_s
    if duration < scenario.control_period_s:
        raise UsageError(f"--duration {duration:g} s is shorter than one control period ({scenario.control_period_s:g} s)")
    out_dir = ensure_writable_dir(args.out)
    metrics = run_one(args.scenario, args.engine, out_dir, args.seed, args.duration, not args.no_record, args.record_hz, params=args.params)
    if metrics.get("aborted"):
        print(f"omnitwin: run stopped: {metrics['aborted']}", file=sys.stderr)
        return 1 if metrics.get("diverged") else 130
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    from omnitwin.check import default_scenarios, evaluate, format_table, parameter_sets_expected
    from omnitwin.params import parameter_set
    from omnitwin.io import ensure_writable_dir, write_json_atomic
    from omnitwin.runner import run_scenario

    paths = [Path(p) for p in args.scenarios] or default_scenarios(Path.cwd())
    if not paths:
        raise UsageError("no scenario files given and none found under ./scenarios")
    scenarios = [load_scenario(p) for p in paths]
    out_dir = ensure_writable_dir(args.out)
    engines = list(ENGINES) if args.engine == "all" else [args.engine]
    rows = []
    for scenario in scenarios:
        for engine in engines:
            for pset in parameter_sets_expected(scenario, engine):
                if args.params and pset != args.params:
                    continue
                result = run_scenario(scenario, engine, params=parameter_set(pset))
                rows.extend(evaluate(scenario, engine, result.metrics, pset))
    print(format_table(rows))
    if not rows:
        print("omnitwin: error: no [expect] bounds matched: nothing was checked", file=sys.stderr)
        write_json_atomic(out_dir / "check.json", {"passed": False, "rows": [], "reason": "no expectations matched"})
        return 1
    failed = [r for r in rows if not r.passed]
    write_json_atomic(out_dir / "check.json", {"passed": not failed, "rows": [r.as_dict() for r in rows]})
    print(f"{len(rows) - len(failed)} passed, {len(failed)} failed")
    return 1 if failed else 0


def cmd_suggest(args: argparse.Namespace) -> int:
    import datetime

    from omnitwin.check import suggest_expectations
    from omnitwin.params import parameter_set
    from omnitwin.runner import run_scenario

    scenario = load_scenario(args.scenario)
    pset = args.params or scenario.parameter_set
    metrics = run_scenario(scenario, args.engine, params=parameter_set(pset)).metrics
    block = suggest_expectations(scenario, args.engine, metrics, pset, datetime.date.today().isoformat())
    if args.append:
        from omnitwin.check import expectation_table
        from omnitwin.io import write_atomic

        if expectation_table(scenario, args.engine, pset) is not None:
            raise UsageError(f"{args.scenario}: expect.{args.engine} for the {pset} set exists already; remove it to regenerate")
        text = Path(args.scenario).read_text()
        write_atomic(args.scenario, (text.rstrip("\n") + "\n\n" + block).encode())
    print(block, end="")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="omnitwin", description="Digital twin of an omnidirectional conveyor (IEEE Access 2023).")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="run one scenario, write metrics and a Rerun recording")
    run.add_argument("scenario")
    run.add_argument("--engine", choices=ENGINES, default="mujoco")
    run.add_argument("--out", default="runs")
    run.add_argument("--seed", type=_seed)
    run.add_argument("--duration", type=_positive_float("--duration"))
    run.add_argument("--no-record", action="store_true", help="do not write the .rrd recording")
    run.add_argument("--record-hz", type=_positive_float("--record-hz"), default=50.0)
    run.add_argument("--params", choices=tuple(PARAMETER_SETS), help="parameter set instead of the scenario's own")
    run.set_defaults(func=cmd_run)
    check = sub.add_parser("check", help="run scenarios and compare their metrics with the [expect] bounds")
    check.add_argument("scenarios", nargs="*")
    check.add_argument("--engine", choices=(*ENGINES, "all"), default="all")
    check.add_argument("--out", default="runs")
    check.add_argument("--params", choices=tuple(PARAMETER_SETS), help="only this parameter set's expectations")
    check.set_defaults(func=cmd_check)
    suggest = sub.add_parser("suggest-expect", help="run a scenario and print [expect] bounds from what it measures")
    suggest.add_argument("scenario")
    suggest.add_argument("--engine", choices=ENGINES, default="ideal")
    suggest.add_argument("--params", choices=tuple(PARAMETER_SETS))
    suggest.add_argument("--append", action="store_true", help="append the block to the scenario file")
    suggest.set_defaults(func=cmd_suggest)
    from omnitwin.compare import add_compare_parser

    add_compare_parser(sub)
    from omnitwin.bench import add_bench_parser

    add_bench_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ScenarioError as exc:
        print(f"omnitwin: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (UsageError, NotADirectoryError, PermissionError, FileExistsError) as exc:
        print(f"omnitwin: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
