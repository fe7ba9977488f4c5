"""Throughput of the environments (``omnitwin bench --envs``): env steps per second of the native
VectorEnv, measured, never asserted. Steps of random actions in [-1, 1]^3 after a reset and a
few warm-up steps; autoresets count as steps (their cost is part of learning's).

A row with ``processes`` > 1 is Gymnasium's own ``AsyncVectorEnv`` over single Track-v0 envs, one
worker process per env (``vectorization_mode="async"``): on the twin, only ``mj_step`` releases the
GIL, so threads are bounded by its share of the time (``two_thread_bound``), and processes are how
a twin's envs use more than one core."""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable
from datetime import UTC, datetime

import numpy as np

from omnitwin.envs.vector import TrackVectorEnv

# (engine, num_envs, threads, processes): the ideal VectorEnv at 1, 64 and 1,024 envs, the twin at 1
# and 2 threads, and the twin's 2 envs in 2 worker processes (Gymnasium's AsyncVectorEnv)
DEFAULT_ROWS = (("ideal", 1, 1, 1), ("ideal", 64, 1, 1), ("ideal", 1024, 1, 1), ("mujoco", 2, 1, 1), ("mujoco", 2, 2, 1), ("mujoco", 2, 1, 2))
# untimed steps first: a generated task lasts 10.2 s on average (1,020 steps at 10 ms), so the
# timed steps see autoresets at their steady rate, as a learning loop does
WARMUP_STEPS = 1000


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _timed_steps(
    env, num_envs: int, vector_steps: int, rng: np.random.Generator, at_start: Callable[[], object] = lambda: None, warmup: int = WARMUP_STEPS
) -> float:
    """Wall time [s] of vector_steps steps of random actions in [-1, 1]^3, after warmup untimed
    ones (at_start runs between them): every row's loop, native or not."""
    for _ in range(warmup):
        env.step(rng.uniform(-1, 1, (num_envs, 3)).astype(np.float32))
    at_start()
    start = time.perf_counter()
    for _ in range(vector_steps):
        env.step(rng.uniform(-1, 1, (num_envs, 3)).astype(np.float32))
    return time.perf_counter() - start


def measure(engine: str, num_envs: int, threads: int, vector_steps: int, seed: int = 0, processes: int = 1, warmup: int = WARMUP_STEPS) -> dict:
    """One row: {engine, num_envs, threads, processes, steps_per_s} and the wall time it took. A
    native twin row also has mj_step_fraction, the share of the wall time its members spent
    inside mj_step (summed over members), and, at 1 thread, two_thread_bound: Amdahl's bound on 2
    threads' speed-up, 1 / ((1 - f) + f / 2), as only mj_step releases the GIL. processes > 1:
    the module docstring (one process per env; num_envs must equal processes)."""
    if processes > 1:
        return _measure_async(engine, num_envs, processes, vector_steps, seed, warmup)
    env = TrackVectorEnv(num_envs=num_envs, engine=engine, threads=threads)
    rng = np.random.default_rng(seed)
    closed: list[float] = []  # mj_step time of the plants that autoresets replaced [s]
    try:
        env.reset(seed=seed)
        assert env.tracker is not None
        sim = env.tracker.sim
        sim.inspect_plant = lambda plant: closed.append(getattr(plant, "mj_step_wall_s", 0.0))

        def in_mj_step() -> float:
            return sum(closed) + sum(getattr(run.plant, "mj_step_wall_s", 0.0) for run in sim.runs)

        before: list[float] = []
        wall = _timed_steps(env, num_envs, vector_steps, rng, lambda: before.append(in_mj_step()), warmup)
        stepped = in_mj_step() - before[0]
    finally:
        env.close()
    rate = num_envs * vector_steps / wall
    row: dict[str, object] = {"engine": engine, "num_envs": num_envs, "threads": threads, "processes": 1}
    row.update(steps_per_s=rate, vector_steps=vector_steps, warmup_steps=warmup, wall_s=wall)
    if engine == "mujoco":
        fraction = stepped / wall
        row["mj_step_fraction"] = fraction
        if threads == 1:
            row["two_thread_bound"] = 1.0 / ((1.0 - fraction) + fraction / 2.0)
    return row


def _measure_async(engine: str, num_envs: int, processes: int, vector_steps: int, seed: int, warmup: int) -> dict:
    """A row of Gymnasium's AsyncVectorEnv: one worker process per single Track-v0 env, the same
    random actions and warm-up as a native row."""
    import gymnasium as gym  # noqa: PLC0415  (the [envs] extra, as TrackVectorEnv's)

    if num_envs != processes:
        raise ValueError(f"an AsyncVectorEnv row runs one process per env: num_envs {num_envs}, processes {processes}")
    env = gym.make_vec("omnitwin/Track-v0", num_envs=num_envs, vectorization_mode="async", engine=engine)
    rng = np.random.default_rng(seed)
    try:
        env.reset(seed=seed)
        wall = _timed_steps(env, num_envs, vector_steps, rng, warmup=warmup)
    except BaseException:  # an interrupt mid-step: a graceful close would wait on the workers' pipes for ever
        env.close(terminate=True)
        raise
    env.close()
    rate = num_envs * vector_steps / wall
    row = {"engine": engine, "num_envs": num_envs, "threads": 1, "processes": processes, "steps_per_s": rate}
    return {**row, "vector_steps": vector_steps, "warmup_steps": warmup, "wall_s": wall}


def bench_envs(vector_steps: int = 300, rows: tuple[tuple[str, int, int, int], ...] = DEFAULT_ROWS, warmup: int = WARMUP_STEPS) -> dict:
    """The rows, with when and where they were measured (the load average: a shared machine shows)."""
    out = [measure(engine, n, threads, vector_steps, processes=processes, warmup=warmup) for engine, n, threads, processes in rows]
    return {
        "envs": {
            "rows": out,
            "date_utc": datetime.now(UTC).isoformat(timespec="seconds"),
            "cpu": cpu_model(),
            "cpu_count": os.cpu_count(),
            "load_average_after": list(os.getloadavg()),
        }
    }


def format_rows(report: dict) -> str:
    envs = report["envs"]
    warmup = envs["rows"][0].get("warmup_steps", 3) if envs["rows"] else 0  # reports before 2026-12-25 warmed up 3 steps
    lines = [f"env throughput ({envs['date_utc']}, {envs['cpu']}, load average {envs['load_average_after'][0]:.1f}; timed after {warmup} untimed steps)"]
    for r in envs["rows"]:
        line = f"  {r['engine']:<7} num_envs {r['num_envs']:>5}  threads {r['threads']}  processes {r['processes']}  {r['steps_per_s']:>10.0f} env steps/s"
        if "mj_step_fraction" in r:
            line += f"  (in mj_step {100 * r['mj_step_fraction']:.0f} %"
            line += f"; 2 threads can give at most {r['two_thread_bound']:.2f}x)" if "two_thread_bound" in r else ")"
        lines.append(line)
    return "\n".join(lines)
