"""Runs per hour of `omnitwin sweep` with 1 and 2 workers, and Ray's overhead per task.

    python scripts/sweep_throughput.py [--ideal-runs 64] [--twin-runs 8] [--json FILE]

Every row is a real sweep (omnitwin.analysis.sweep.run_sweep, local Ray started by the sweep) of
two_packages_noise (20 s simulated), seeds 0..N-1, into a fresh temporary folder, measured one
after the other in this process. Ideal-engine sweeps are measured batched (the default) and one
run per task; the twin runs one run per task. Ray overhead per task = (elapsed x workers - sum of
the runs' own wall times) / runs, from the unbatched rows, where each task is one run.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import pyarrow.parquet as pq

from omnitwin.analysis.report import machine_info
from omnitwin.analysis.sweep import run_sweep
from omnitwin.analysis.sweep_file import load_sweep

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper" / "two_packages_noise.toml"


def measure(engine: str, runs: int, workers: int, batch: bool) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "sweep.toml"
        path.write_text(f'[sweep]\nscenarios = ["{SCENARIO}"]\nengines = ["{engine}"]\nseeds = {{ first = 0, count = {runs} }}\n')
        out = Path(tmp) / "out"
        out.mkdir()
        t0 = time.perf_counter()
        report = run_sweep(load_sweep(path), out, workers=workers, batch=batch)
        elapsed = time.perf_counter() - t0
        rows = pq.read_table(out / "results.parquet").to_pylist()
    task_s = sum(r["wall_time_s"] for r in rows)
    return {
        "engine": engine,
        "runs": runs,
        "workers": workers,
        "batched": batch,
        "elapsed_s": elapsed,  # Ray start and shutdown included
        "sweep_s": report.wall_time_s,  # the runs alone
        "runs_per_hour": 3600.0 * runs / elapsed,
        "mean_run_wall_s": task_s / runs,
        "overhead_per_task_s": (report.wall_time_s * workers - task_s) / runs,
        "failed": report.failed,
        "statuses": sorted({r["status"] for r in rows}),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ideal-runs", type=int, default=64)
    ap.add_argument("--twin-runs", type=int, default=8)
    ap.add_argument("--json")
    args = ap.parse_args()
    rows = []
    for engine, runs, batch in (("ideal", args.ideal_runs, True), ("ideal", args.ideal_runs, False), ("mujoco", args.twin_runs, False)):
        for workers in (1, 2):
            rows.append(measure(engine, runs, workers, batch))
            print(json.dumps(rows[-1]), flush=True)
    report = {"machine": machine_info(), "date": time.strftime("%Y-%m-%d %H:%M"), "rows": rows}
    for engine, batch in (("ideal", True), ("ideal", False), ("mujoco", False)):
        one, two = (next(r for r in rows if r["engine"] == engine and r["batched"] == batch and r["workers"] == w) for w in (1, 2))
        report[f"{engine}{'_batched' if batch else ''}_two_over_one"] = two["runs_per_hour"] / one["runs_per_hour"]
    print(json.dumps({k: v for k, v in report.items() if k.endswith("_two_over_one")}))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
