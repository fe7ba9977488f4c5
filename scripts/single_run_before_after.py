"""One run of four_packages on several checkouts, interleaved in fresh processes, N times each: the
CPU seconds of the run (time.process_time, which a busy neighbour disturbs far less than wall
time), the real-time factor they imply, and each stage's median ms per control step.

    git worktree add /tmp/before f185aca
    python scripts/single_run_before_after.py --before /tmp/before [--after .] [--repeats 7]
    python scripts/single_run_before_after.py --tree now=. --tree issue=/tmp/issue --engine mujoco \\
        --params physical --controller pose --duration 10 --repeats 5 --json OUT.json

Each child runs in its checkout (``omnitwin.analysis.bench_twin.run_in_tree``: ``python -c`` puts
the working directory first on the import path), reports the ``omnitwin`` it imported (a row that
imported another tree's code is an error) and is recorded with the checkout's commit.
``--params`` and ``--controller`` need trees that have ``with_controller`` (since 93b7a72).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

from omnitwin.analysis.bench_twin import run_in_tree

CHILD = """
import dataclasses, json, os, sys, time
import omnitwin
try:
    from omnitwin.scenario.load import load_scenario
    from omnitwin.sim.runner import run_scenario
except ImportError:  # the flat layout of round 1
    from omnitwin.scenario import load_scenario
    from omnitwin.runner import run_scenario
tree, engine, params, controller, duration = sys.argv[1:6]
s = load_scenario(tree + '/scenarios/paper/four_packages.toml')
if duration:
    s = s.with_overrides(duration_s=float(duration))
if params:
    s = dataclasses.replace(s, parameter_set=params)
if controller:
    from omnitwin.scenario.schema import with_controller
    s = with_controller(s, controller)
run_scenario(s.with_overrides(duration_s=0.1) if duration else s, engine)  # warm: imports, caches
stages = {}
try:
    t0 = time.process_time(); r = run_scenario(s, engine, stage_times_s=stages); cpu = time.process_time() - t0
except TypeError:  # a tree from before stage timing (round 1): the whole run only
    stages = {}
    t0 = time.process_time(); r = run_scenario(s, engine); cpu = time.process_time() - t0
median = {k: 1e3 * sorted(v)[len(v) // 2] for k, v in stages.items()}
print(json.dumps({"rtf_cpu": float(r.t_s[-1]) / cpu, "stages_ms": median, "omnitwin_file": os.path.abspath(omnitwin.__file__)}))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", help="shorthand for --tree before=PATH")
    ap.add_argument("--after", help="shorthand for --tree after=PATH (default this checkout, with --before)")
    ap.add_argument("--tree", action="append", default=[], metavar="LABEL=PATH", help="a checkout to run; repeatable, the first is the reference")
    ap.add_argument("--engine", default="ideal", choices=("ideal", "mujoco"))
    ap.add_argument("--params", default="", help="the parameter set (default: the scenario's)")
    ap.add_argument("--controller", default="", help="every tracked package's controller (default: the scenario's)")
    ap.add_argument("--duration", default="", help="simulated seconds (default: the scenario's)")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--json", help="also write the rows and medians here")
    args = ap.parse_args()
    trees = dict(t.split("=", 1) for t in args.tree)
    if args.before:
        trees = {"before": args.before, "after": args.after or str(Path(__file__).resolve().parents[1]), **trees}
    trees = {k: str(Path(v).resolve()) for k, v in trees.items()}
    if len(trees) < 2:
        ap.error("give --before, or two --tree")
    rows: dict[str, list[dict]] = {k: [] for k in trees}
    for _ in range(args.repeats):
        for name, tree in trees.items():
            child_args = [tree, args.engine, args.params, args.controller, args.duration]
            rows[name].append(run_in_tree(sys.executable, CHILD, child_args, tree, name, env={"OPENBLAS_NUM_THREADS": "1"}))
    first = next(iter(trees))
    median = {k: statistics.median(r["rtf_cpu"] for r in v) for k, v in rows.items()}
    stages = {k: {s: statistics.median(r["stages_ms"][s] for r in v) for s in v[0]["stages_ms"]} for k, v in rows.items()}
    out = {"engine": args.engine, "params": args.params, "controller": args.controller, "duration_s": args.duration, "repeats": args.repeats, "trees": trees}
    speed = {k: v / median[first] for k, v in median.items()}
    out |= {"rows": rows, "median_cpu_real_time_factor": median, "median_stage_ms": stages, "speed_over_first": speed}
    print(json.dumps({k: out[k] for k in ("median_cpu_real_time_factor", "speed_over_first", "median_stage_ms")}, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
