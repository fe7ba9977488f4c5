"""Track-v0's VectorEnv throughput on this tree and on another checkout, side by side in one run:
each row twice, the two trees interleaved, each measurement in its own process
(omnitwin.envs.bench.measure, as ``omnitwin bench --envs`` measures a row).

    python scripts/envs_side_by_side.py OTHER_TREE OUT.json
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from datetime import UTC, datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROWS = (("ideal", 1, 1, 200), ("ideal", 64, 1, 30), ("ideal", 1024, 1, 10), ("mujoco", 2, 1, 300), ("mujoco", 2, 2, 300))
CODE = "import json, sys; from omnitwin.envs.bench import measure; print(json.dumps(measure(sys.argv[1], *map(int, sys.argv[2:]))))"


def main(argv: list[str]) -> int:
    if len(argv) != 2 or not (Path(argv[0]) / "omnitwin").is_dir():
        print("usage: envs_side_by_side.py OTHER_TREE OUT.json (OTHER_TREE: a checkout holding omnitwin/)", file=sys.stderr)
        return 2
    trees = {"this": ROOT, "other": Path(argv[0]).resolve()}
    rows = []
    for engine, n, threads, steps in ROWS:
        for repeat in range(2):
            for name, tree in trees.items():
                env = dict(os.environ, PYTHONPATH=str(tree))
                command = [sys.executable, "-c", CODE, engine, str(n), str(threads), str(steps)]
                done = subprocess.run(command, cwd=tree, env=env, capture_output=True, text=True, check=True)
                row = {**json.loads(done.stdout.strip().splitlines()[-1]), "tree": name, "repeat": repeat}
                rows.append(row)
                print(json.dumps(row), flush=True)
    from omnitwin.envs.bench import cpu_model  # noqa: PLC0415

    out = {"rows": rows, "date_utc": datetime.now(UTC).isoformat(timespec="seconds"), "cpu": cpu_model(), "load_average_after": list(os.getloadavg())}
    Path(argv[1]).write_text(json.dumps({**out, "trees": {k: str(v) for k, v in trees.items()}}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
