"""`omnitwin check` and `omnitwin suggest-expect`: ensembles of members against the files' bounds."""

from __future__ import annotations

import argparse
import datetime
import json
import stat
import sys
import time
from pathlib import Path
from typing import Any

from omnitwin.analysis.bounds import CI_MEMBERS, FIT_MEMBERS
from omnitwin.analysis.check import (
    default_scenarios,
    evaluate_ensemble,
    expectation_table,
    format_table,
    parameter_sets_expected,
    strip_expect_blocks,
    table_members,
)
from omnitwin.analysis.expect_block import suggest_block
from omnitwin.cli.args import EXIT_FAILED, MAX_MEMBER_INDEX, MAX_MEMBERS, UsageError, ensemble_size, int_in_range, worker_count
from omnitwin.cli.run import add_controller_flag, checked_controller
from omnitwin.io.atomic import ensure_writable_dir, write_atomic, write_json_atomic
from omnitwin.io.paths import output_path
from omnitwin.model.params import PARAMETER_SETS
from omnitwin.scenario.load import ENGINES, load_scenario, with_controller
from omnitwin.scenario.sidecar import sidecar_path
from omnitwin.sim.ensemble import member_specs, run_members
from omnitwin.sim.executor import RunSpec


def _progress(quiet: bool):
    """A line per finished member on stderr, when someone watches (a terminal) and not --quiet."""
    if quiet or not sys.stderr.isatty():
        return None

    def done(spec: RunSpec, metrics: dict) -> None:
        print(f"  {metrics['scenario']}/{spec.engine}/{spec.parameter_set} member {spec.member}: {metrics['wall_time_s']:.1f} s", file=sys.stderr, flush=True)

    return done


def cmd_check(args: argparse.Namespace) -> int:
    paths = [Path(p) for p in args.scenarios] or default_scenarios(Path.cwd())
    if not paths:
        raise UsageError("no scenario files given and none found under ./scenarios")
    engines = list(ENGINES) if args.engine == "all" else [args.engine]
    scenarios = [load_scenario(p, engine="mujoco" if "mujoco" in engines else "ideal") for p in paths]
    if checked_controller(args.controller) is not None:
        scenarios = [with_controller(s, args.controller) for s in scenarios]
    out_dir = ensure_writable_dir(args.out)
    check_json = output_path(out_dir, "check.json")
    groups = []  # (scenario, engine, parameter set, members)
    for scenario in scenarios:
        for engine in engines:
            for pset in parameter_sets_expected(scenario, engine):
                if args.params and pset != args.params:
                    continue
                n = args.members or table_members(expectation_table(scenario, engine, pset) or {})
                groups.append((scenario, engine, pset, list(range(args.first_member, args.first_member + n))))
    tasks = [spec for s, e, p, ks in groups for spec in member_specs(s, e, p, ks)]
    started = time.perf_counter()
    metrics = run_members(tasks, workers=args.workers, done=_progress(args.quiet))
    runs: list[dict[str, Any]] = []
    rows, at = [], 0
    for scenario, engine, pset, ks in groups:
        members = metrics[at : at + len(ks)]
        at += len(ks)
        rows.extend(evaluate_ensemble(scenario, engine, members, pset))
        table = expectation_table(scenario, engine, pset) or {}
        runs.append({"scenario": scenario.name, "engine": engine, "parameter_set": pset, "bounds_for_members": table_members(table), "members": members})
    print(format_table(rows))
    if not rows:
        print("omnitwin: error: no [expect] bounds matched: nothing was checked", file=sys.stderr)
        write_json_atomic(check_json, {"passed": False, "rows": [], "runs": [], "reason": "no expectations matched"})
        return EXIT_FAILED
    failed = [r for r in rows if not r.passed]
    write_json_atomic(check_json, {"passed": not failed, "rows": [r.as_dict() for r in rows], "runs": runs})
    odd = sorted({f"{r['scenario']}/{r['engine']}/{r['parameter_set']}" for r in runs if len(r["members"]) != r["bounds_for_members"]})
    if odd:
        print(f"note: bounds are computed for the ensemble size in each file (`members`); checked with another size: {', '.join(odd)}")
    print(f"{len(rows) - len(failed)} passed, {len(failed)} failed ({len(tasks)} runs, {time.perf_counter() - started:.0f} s)")
    return EXIT_FAILED if failed else 0


def cmd_suggest(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario, engine=args.engine)
    pset = args.params or scenario.parameter_set
    n_fit = args.members or FIT_MEMBERS[args.engine]
    n_ci = args.ci_members or CI_MEMBERS[args.engine]
    if args.append and expectation_table(scenario, args.engine, pset) is not None:
        raise UsageError(f"{args.scenario}: expect.{args.engine} for the {pset} set exists already; use --replace to regenerate")
    if args.members_from:
        members = read_members(Path(args.members_from))
    else:
        tasks = member_specs(scenario, args.engine, pset, range(args.first_member, args.first_member + n_fit))
        members = run_members(tasks, workers=args.workers, done=_progress(args.quiet))
        members_json = output_path(ensure_writable_dir(args.out), f"{scenario.name}.{args.engine}.{pset}.members.json")
        write_json_atomic(
            members_json,
            {"scenario": scenario.name, "engine": args.engine, "parameter_set": pset, "members": members},
        )
    block = suggest_block(scenario, args.engine, pset, members, n_ci, datetime.date.today().isoformat())
    if args.append or args.replace or args.clear:  # the generated bounds go to the sidecar
        side = sidecar_path(Path(args.scenario))
        text = side.read_text() if side.exists() and not args.clear else ""
        if args.replace:
            text = strip_expect_blocks(text, args.engine, pset, scenario.parameter_set) if text else ""
        head = "" if text.strip() else f"# Generated bounds of {Path(args.scenario).name} (omnitwin suggest-expect; scripts/regenerate_expectations.sh).\n"
        write_atomic(side, (head + text.rstrip("\n") + ("\n\n" if text.strip() else "") + block).encode())
    print(block, end="")
    return 0


_first_member = int_in_range("--first-member", 0, MAX_MEMBER_INDEX)
MAX_MEMBERS_FILE_BYTES = 256 * 2**20


def read_members(path: Path) -> list[dict]:
    """--members-from: the members (one metrics table each) of a file suggest-expect wrote; UsageError
    (one line, exit 2) for a file that is not a regular file, too large, not JSON or not that shape."""

    def fail(reason: str) -> UsageError:
        return UsageError(f"--members-from {path}: {reason}")

    try:
        st = path.stat()
        if not stat.S_ISREG(st.st_mode):
            raise fail("not a regular file")
        if st.st_size > MAX_MEMBERS_FILE_BYTES:
            raise fail(f"larger than {MAX_MEMBERS_FILE_BYTES // 2**20} MB")
        data = json.loads(path.read_bytes())
    except OSError as exc:
        raise fail(f"cannot be read ({exc.strerror or exc})") from None
    except (ValueError, RecursionError) as exc:  # JSONDecodeError and UnicodeDecodeError are ValueErrors
        raise fail(f"not JSON ({type(exc).__name__})") from None
    found = data.get("members") if isinstance(data, dict) else None
    if not isinstance(found, list) or not found or not all(isinstance(m, dict) for m in found):
        raise fail('expected {"members": [ {metrics}, ... ]} as suggest-expect writes it')
    if len(found) > MAX_MEMBERS:
        raise fail(f"{len(found)} members; at most {MAX_MEMBERS}")
    return found


def add_check_parsers(sub) -> None:
    check = sub.add_parser("check", help="run ensembles of every scenario and hold their statistics to the [expect] bounds")
    check.add_argument("scenarios", nargs="*", help="scenario files (default: every file under ./scenarios)")
    check.add_argument("--all", action="store_true", help="every file under ./scenarios (the default when none is given)")
    check.add_argument("--engine", choices=(*ENGINES, "all"), default="all")
    check.add_argument("--out", default="runs")
    check.add_argument("--params", choices=tuple(PARAMETER_SETS), help="only this parameter set's expectations")
    check.add_argument("--members", type=ensemble_size("--members"), help="ensemble size (default: the size each table's bounds are computed for)")
    check.add_argument("--first-member", type=_first_member, default=0)
    check.add_argument("--workers", type=worker_count("--workers"), default=1, help="processes running members (default 1)")
    check.add_argument("--quiet", action="store_true", help="no per-member progress lines")
    add_controller_flag(check)
    check.set_defaults(func=cmd_check)
    suggest = sub.add_parser("suggest-expect", help="run an ensemble of a scenario and print [expect] bounds from it")
    suggest.add_argument("scenario")
    suggest.add_argument("--engine", choices=ENGINES, default="ideal")
    suggest.add_argument("--params", choices=tuple(PARAMETER_SETS))
    suggest.add_argument("--members", type=ensemble_size("--members"), help=f"fitted ensemble size (default {FIT_MEMBERS})")
    suggest.add_argument("--first-member", type=_first_member, default=0)
    suggest.add_argument("--ci-members", type=ensemble_size("--ci-members"), help=f"ensemble size the bounds are for (default {CI_MEMBERS})")
    suggest.add_argument("--workers", type=worker_count("--workers"), default=1)
    suggest.add_argument("--out", default="runs/ensembles", help="where the fitted members' metrics are written")
    suggest.add_argument("--members-from", help="fit on the members of this file (written by an earlier suggest-expect) instead of running")
    suggest.add_argument("--quiet", action="store_true")
    mode = suggest.add_mutually_exclusive_group()
    mode.add_argument("--append", action="store_true", help="append the block to the scenario's sidecar (NAME.expect.toml)")
    mode.add_argument("--replace", action="store_true", help="replace this engine and set's block in the sidecar")
    mode.add_argument("--clear", action="store_true", help="start the sidecar afresh with this block")
    suggest.set_defaults(func=cmd_suggest)
