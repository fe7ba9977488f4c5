"""Runs per hour of `omnitwin sweep` with 1 and 2 workers, and Ray's overhead per task.

    python scripts/sweep_throughput.py [--ideal-runs 64] [--twin-runs 8] [--cases ideal-batched,ideal,mujoco] [--json FILE]

Every row is a real sweep (omnitwin.analysis.sweep.run_sweep on a local Ray started just before it,
ray_start_s, and shut down after) of
two_packages_noise (20 s simulated), seeds 0..N-1, into a fresh temporary folder, measured one
after the other in this process. Ideal-engine sweeps are measured batched (the default) and one
run per task; the twin runs one run per task. Ray overhead per task = (elapsed x workers - sum of
the runs' own wall times) / runs, from the unbatched rows, where each task is one run; Ray's
start is not in it (it is paid once per sweep: ray_start_s).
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
from omnitwin.sim.executor import ray_module, start_ray

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper" / "two_packages_noise.toml"


def measure(engine: str, runs: int, workers: int, batch: bool) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "sweep.toml"
        path.write_text(f'[sweep]\nscenarios = ["{SCENARIO}"]\nengines = ["{engine}"]\nseeds = {{ first = 0, count = {runs} }}\n')
        out = Path(tmp) / "out"
        out.mkdir()
        t0 = time.perf_counter()
        start_ray(workers, None)
        ray_start = time.perf_counter() - t0
        try:
            report = run_sweep(load_sweep(path), out, workers=workers, batch=batch)
        finally:
            ray_module().shutdown()
        elapsed = time.perf_counter() - t0
        rows = pq.read_table(out / "results.parquet").to_pylist()
    task_s = sum(r["wall_time_s"] for r in rows)
    return {
        "engine": engine,
        "runs": runs,
        "workers": workers,
        "batched": batch,
        "elapsed_s": elapsed,  # Ray start and shutdown included
        "ray_start_s": ray_start,
        "sweep_s": report.wall_time_s,  # the runs alone
        "runs_per_hour": 3600.0 * runs / elapsed,
        "runs_per_hour_without_ray_start": 3600.0 * runs / report.wall_time_s,
        "mean_run_wall_s": task_s / runs,
        "overhead_per_task_s": (report.wall_time_s * workers - task_s) / runs,
        "failed": report.failed,
        "statuses": sorted({r["status"] for r in rows}),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ideal-runs", type=int, default=64)
    ap.add_argument("--twin-runs", type=int, default=8)
    ap.add_argument("--cases", default="ideal-batched,ideal,mujoco")
    ap.add_argument("--json")
    args = ap.parse_args()
    cases = {"ideal-batched": ("ideal", args.ideal_runs, True), "ideal": ("ideal", args.ideal_runs, False), "mujoco": ("mujoco", args.twin_runs, False)}
    chosen = [cases[c] for c in args.cases.split(",")]
    rows = []
    for engine, runs, batch in chosen:
        for workers in (1, 2):
            rows.append(measure(engine, runs, workers, batch))
            print(json.dumps(rows[-1]), flush=True)
    report = {"machine": machine_info(), "date": time.strftime("%Y-%m-%d %H:%M"), "rows": rows}
    for engine, _, batch in chosen:
        one, two = (next(r for r in rows if r["engine"] == engine and r["batched"] == batch and r["workers"] == w) for w in (1, 2))
        report[f"{engine}{'_batched' if batch else ''}_two_over_one"] = two["runs_per_hour"] / one["runs_per_hour"]
    print(json.dumps({k: v for k, v in report.items() if k.endswith("_two_over_one")}))
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
