"""`omnitwin compare`: the ideal engine against the twin on the same runs (docs/compare.md)."""

from __future__ import annotations

import argparse
import datetime as _dt
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from omnitwin.analysis.claims import ensemble_sentence
from omnitwin.analysis.compare import compare_scenario, paper_scenarios
from omnitwin.analysis.fidelity import DEFAULT_ENGINES
from omnitwin.analysis.report import machine_info, summary_markdown
from omnitwin.cli.args import EXIT_INTERRUPTED, MAX_MEMBER_INDEX, UsageError, ensemble_size, int_in_range, positive_float, seed
from omnitwin.cli.progress import Progress
from omnitwin.cli.run import add_controller_flag, checked_controller, controller_label
from omnitwin.cli.signals import StopOnSignal
from omnitwin.io.atomic import ensure_writable_dir, write_atomic
from omnitwin.io.paths import output_path
from omnitwin.model.params import PARAMETER_SETS
from omnitwin.scenario.limits import check_engine_limits, check_run_size
from omnitwin.scenario.load import ENGINES, ScenarioError, load_scenario, with_controller


def add_compare_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser("compare", help="run a scenario on the ideal and the MuJoCo engine and report where they differ")
    p.add_argument("scenario", nargs="?", help="scenario file (or --all)")
    p.add_argument("--all", action="store_true", help="every scenario in scenarios/paper/ with every parameter set; writes summary.md")
    p.add_argument("--out", default="runs")
    p.add_argument("--seed", type=seed)
    p.add_argument("--duration", type=positive_float("--duration"))
    p.add_argument("--params", choices=tuple(PARAMETER_SETS), help="parameter set for both engines (default: the scenario's; with --all: both sets)")
    p.add_argument("--engines", default=",".join(DEFAULT_ENGINES), help="the two engines to compare, reference first (default: ideal,mujoco)")
    p.add_argument("--members", default="1", help="members run on both engines (default 1: member --first-member only); claims become rates over them")
    p.add_argument("--first-member", default="0", help="first member (default 0, the file as written); it is the illustration: figures and .rrd")
    p.add_argument("--no-record", action="store_true", help="do not write the .rrd recording")
    p.add_argument("--record-hz", type=positive_float("--record-hz"), default=50.0)
    add_controller_flag(p)
    p.set_defaults(func=cmd_compare)
    return p


def _parse_engines(text: str) -> tuple[str, str]:
    parts = tuple(x.strip() for x in text.split(","))
    if len(parts) != 2 or any(x not in ENGINES for x in parts):
        raise UsageError(f"--engines takes two engine names separated by a comma (valid: {', '.join(ENGINES)}), got {text!r}")
    return parts


def _member_flags(args: argparse.Namespace) -> tuple[int, int]:
    """(--members, --first-member) as integers; a bad value is a UsageError "--members: REASON"
    (parsed here, not by argparse, whose message would start "argument --members: --members")."""
    out = []
    for text, parse in ((args.members, ensemble_size("--members:")), (args.first_member, int_in_range("--first-member:", 0, MAX_MEMBER_INDEX))):
        try:
            out.append(parse(text))
        except argparse.ArgumentTypeError as exc:
            raise UsageError(str(exc)) from None
    return out[0], out[1]


def cmd_compare(args: argparse.Namespace) -> int:
    if args.all == (args.scenario is not None):
        raise UsageError("give a scenario file or --all (not both)")
    members, first_member = _member_flags(args)
    engines = _parse_engines(args.engines)
    if args.all:
        paths = paper_scenarios(Path.cwd())
        if not paths:
            raise UsageError(f"--all: no scenario files under {Path.cwd() / 'scenarios' / 'paper'}")
    else:
        paths = [Path(args.scenario)]
    scenarios = [load_scenario(p).with_overrides(seed=args.seed, duration_s=args.duration) for p in paths]  # bad input fails before any output
    if checked_controller(args.controller) is not None:
        scenarios = [replace(with_controller(s, args.controller), name=f"{s.name}.{controller_label(args.controller)}") for s in scenarios]
    for s in scenarios:
        if s.control_period_s > s.duration_s:
            raise ScenarioError(s.path, "duration_s", f"--duration {s.duration_s:g} s is shorter than control_period_s ({s.control_period_s:g} s)")
        check_run_size(s)
        for engine in engines:
            check_engine_limits(s, engine)
    out_dir = ensure_writable_dir(args.out)
    for s in scenarios:  # the names make the file names: every one must stay inside --out
        output_path(out_dir, f"{s.name}.compare.json")
    progress = None if not sys.stderr.isatty() else Progress
    with StopOnSignal() as stop:

        def compare(s: Any, where: Path, pset: str | None) -> tuple[dict, Any]:
            return compare_scenario(
                s,
                where,
                pset,
                engines,
                not args.no_record,
                args.record_hz,
                progress=progress,
                stop_requested=lambda: stop.requested,
                members=members,
                first_member=first_member,
            )

        if not args.all:
            comparison, files = compare(scenarios[0], out_dir, args.params)
            print(ensemble_sentence(comparison["ensemble"], comparison["labels"]))
            print(f"wrote {files.json}, {files.markdown}, " + ", ".join(str(p) for p in files.figures.values()) + (f", {files.rrd}" if files.rrd else ""))
            return EXIT_INTERRUPTED if stop.requested else 0
        sets = [args.params] if args.params else list(PARAMETER_SETS)
        rows = []
        for pset in sets:
            sub = ensure_writable_dir(output_path(out_dir, pset))
            for s in scenarios:
                if stop.requested:
                    break
                comparison, files = compare(s, sub, pset)
                rows.append((pset, comparison, f"{pset}/{files.markdown.name}"))
                print(f"{s.name} ({pset}): {ensemble_sentence(comparison['ensemble'], comparison['labels'])}", flush=True)
        summary = output_path(out_dir, "summary.md")
        write_atomic(summary, summary_markdown(rows, _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"), machine_info()).encode())
        print(f"wrote {summary}")
        return EXIT_INTERRUPTED if stop.requested else 0
