"""Track-v0's VectorEnv throughput on this tree and on another checkout, side by side in one run:
each row `--repeats` times, the two trees interleaved, each measurement in its own process run in
its own tree (it reports the omnitwin it imported). The loop is this script's own, the same for
both trees (TrackVectorEnv exists in both): reset(seed=0), ``--warmup`` untimed steps of random
actions in [-1, 1]^3 (default 1000, a mean generated task, so the timed steps see autoresets at
their steady rate), then the timed steps; wall and CPU time both.

    python scripts/envs_side_by_side.py OTHER_TREE OUT.json [--rows ideal] [--repeats 3] [--warmup 1000]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# (engine, num_envs, threads, timed steps)
ROWS = (("ideal", 1, 1, 2000), ("ideal", 64, 1, 300), ("ideal", 1024, 1, 300), ("mujoco", 2, 1, 300), ("mujoco", 2, 2, 300))
CODE = """
import json, sys, time
import numpy as np
import omnitwin
from omnitwin.envs.vector import TrackVectorEnv
engine, (n, threads, warmup, steps) = sys.argv[1], map(int, sys.argv[2:])
env = TrackVectorEnv(num_envs=n, engine=engine, threads=threads)
env.reset(seed=0)
rng = np.random.default_rng(0)
for _ in range(warmup):
    env.step(rng.uniform(-1, 1, (n, 3)).astype(np.float32))
wall, cpu = time.perf_counter(), time.process_time()
for _ in range(steps):
    env.step(rng.uniform(-1, 1, (n, 3)).astype(np.float32))
wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
env.close()
row = dict(engine=engine, num_envs=n, threads=threads, warmup_steps=warmup, vector_steps=steps)
row.update(steps_per_s=n * steps / wall, cpu_steps_per_s=n * steps / cpu, omnitwin=omnitwin.__file__)
print(json.dumps(row))
"""


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="envs_side_by_side.py", description=__doc__.split("\n\n")[0])
    p.add_argument("other", type=Path, help="a checkout holding omnitwin/")
    p.add_argument("out", type=Path, help="the JSON file to write")
    p.add_argument("--rows", choices=("all", "ideal"), default="all")
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--warmup", type=int, default=1000)
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:  # argparse printed its own line
        return int(exc.code or 0)
    problem = next(
        (
            text
            for bad, text in (
                (not (args.other / "omnitwin").is_dir(), f"{args.other}: no omnitwin/ in it"),
                (args.repeats < 1, "--repeats must be >= 1"),
                (args.warmup < 0, "--warmup must be >= 0"),
            )
            if bad
        ),
        None,
    )
    if problem is not None:
        print(f"envs_side_by_side.py: {problem}", file=sys.stderr)
        return 2
    trees = {"this": ROOT, "other": args.other.resolve()}
    rows = []
    for engine, n, threads, steps in ROWS:
        if args.rows == "ideal" and engine != "ideal":
            continue
        for repeat in range(args.repeats):
            for name, tree in trees.items():
                env = dict(os.environ, PYTHONPATH=str(tree))
                command = [sys.executable, "-c", CODE, engine, str(n), str(threads), str(args.warmup), str(steps)]
                done = subprocess.run(command, cwd=tree, env=env, capture_output=True, text=True, check=True)
                row = {**json.loads(done.stdout.strip().splitlines()[-1]), "tree": name, "repeat": repeat}
                if not Path(row["omnitwin"]).resolve().is_relative_to(tree):
                    raise RuntimeError(f"the {name} row imported {row['omnitwin']}, not {tree}'s omnitwin")
                rows.append(row)
                print(json.dumps(row), flush=True)
    from omnitwin.envs.bench import cpu_model  # noqa: PLC0415

    out = {"rows": rows, "date_utc": datetime.now(UTC).isoformat(timespec="seconds"), "cpu": cpu_model(), "load_average_after": list(os.getloadavg())}
    args.out.write_text(json.dumps({**out, "trees": {k: str(v) for k, v in trees.items()}}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
