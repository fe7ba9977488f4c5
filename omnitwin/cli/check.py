"""`omnitwin check` and `omnitwin suggest-expect`: regression against the scenario files' bounds."""

from __future__ import annotations

import argparse
import datetime
import sys
from pathlib import Path

from omnitwin.analysis.check import default_scenarios, evaluate, expectation_table, format_table, parameter_sets_expected, suggest_expectations
from omnitwin.cli.args import EXIT_FAILED, UsageError
from omnitwin.cli.run import add_controller_flag
from omnitwin.io.atomic import ensure_writable_dir, write_atomic, write_json_atomic
from omnitwin.io.paths import output_path
from omnitwin.model.params import PARAMETER_SETS, parameter_set
from omnitwin.scenario.load import ENGINES, load_scenario, with_controller
from omnitwin.sim.runner import run_scenario


def cmd_check(args: argparse.Namespace) -> int:
    paths = [Path(p) for p in args.scenarios] or default_scenarios(Path.cwd())
    if not paths:
        raise UsageError("no scenario files given and none found under ./scenarios")
    engines = list(ENGINES) if args.engine == "all" else [args.engine]
    scenarios = [load_scenario(p, engine="mujoco" if "mujoco" in engines else "ideal") for p in paths]
    if args.controller is not None:
        scenarios = [with_controller(s, args.controller) for s in scenarios]
    out_dir = ensure_writable_dir(args.out)
    check_json = output_path(out_dir, "check.json")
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
        write_json_atomic(check_json, {"passed": False, "rows": [], "reason": "no expectations matched"})
        return EXIT_FAILED
    failed = [r for r in rows if not r.passed]
    write_json_atomic(check_json, {"passed": not failed, "rows": [r.as_dict() for r in rows]})
    print(f"{len(rows) - len(failed)} passed, {len(failed)} failed")
    return EXIT_FAILED if failed else 0


def cmd_suggest(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    pset = args.params or scenario.parameter_set
    metrics = run_scenario(scenario, args.engine, params=parameter_set(pset)).metrics
    block = suggest_expectations(scenario, args.engine, metrics, pset, datetime.date.today().isoformat())
    if args.append:
        if expectation_table(scenario, args.engine, pset) is not None:
            raise UsageError(f"{args.scenario}: expect.{args.engine} for the {pset} set exists already; remove it to regenerate")
        text = Path(args.scenario).read_text()
        write_atomic(args.scenario, (text.rstrip("\n") + "\n\n" + block).encode())
    print(block, end="")
    return 0


def add_check_parsers(sub) -> None:
    check = sub.add_parser("check", help="run scenarios and compare their metrics with the [expect] bounds")
    check.add_argument("scenarios", nargs="*")
    check.add_argument("--engine", choices=(*ENGINES, "all"), default="all")
    check.add_argument("--out", default="runs")
    check.add_argument("--params", choices=tuple(PARAMETER_SETS), help="only this parameter set's expectations")
    add_controller_flag(check)
    check.set_defaults(func=cmd_check)
    suggest = sub.add_parser("suggest-expect", help="run a scenario and print [expect] bounds from what it measures")
    suggest.add_argument("scenario")
    suggest.add_argument("--engine", choices=ENGINES, default="ideal")
    suggest.add_argument("--params", choices=tuple(PARAMETER_SETS))
    suggest.add_argument("--append", action="store_true", help="append the block to the scenario file")
    suggest.set_defaults(func=cmd_suggest)
