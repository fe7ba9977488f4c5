"""A single ideal-engine run of four_packages (20 s simulated, no recording) on two checkouts,
alternating in fresh processes, N times each: the CPU seconds of the run (time.process_time, which
a busy neighbour disturbs far less than wall time) and the real-time factor they imply.

    git worktree add /tmp/before f185aca        # round 1's last commit
    python scripts/single_run_before_after.py --before /tmp/before [--after .] [--repeats 7]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

CHILD = """
import sys, time
try:
    from omnitwin.scenario.load import load_scenario
    from omnitwin.sim.runner import run_scenario
except ImportError:  # the flat layout of round 1
    from omnitwin.scenario import load_scenario
    from omnitwin.runner import run_scenario
s = load_scenario(sys.argv[1] + '/scenarios/paper/four_packages.toml')
run_scenario(s, 'ideal')  # warm: imports, caches
t0 = time.process_time(); r = run_scenario(s, 'ideal'); cpu = time.process_time() - t0
print(float(r.t_s[-1]) / cpu)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", required=True)
    ap.add_argument("--after", default=str(Path(__file__).resolve().parents[1]))
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    trees = {"before": str(Path(args.before).resolve()), "after": str(Path(args.after).resolve())}
    rtf: dict[str, list[float]] = {k: [] for k in trees}
    for _ in range(args.repeats):
        for name, tree in trees.items():
            env = {"PYTHONPATH": tree, "PATH": "/usr/bin:/bin", "OPENBLAS_NUM_THREADS": "1"}
            p = subprocess.run([sys.executable, "-c", CHILD, tree], env=env, capture_output=True, text=True, cwd=tree, check=True)
            rtf[name].append(float(p.stdout.strip().splitlines()[-1]))
    median = {k: statistics.median(v) for k, v in rtf.items()}
    print(json.dumps({"cpu_real_time_factor": rtf, "median": median, "after_over_before": median["after"] / median["before"]}))


if __name__ == "__main__":
    main()
