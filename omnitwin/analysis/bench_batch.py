"""Throughput figures for ensembles and sweeps, each measured against its reference in one run.

* ideal batch: B members of one scenario (seeds 0..B-1) through ``run_batch``, against one single
  run measured in the same process just before;
* ensemble members through the check's executor (omnitwin/sim/ensemble.py), batched against one
  at a time, one worker, same process;
* concurrent twin members: two members one after the other, then the same two on two threads;
* scaling of the twin: ms per physics step against packages (straight lanes) and floor area, each
  row right after a fresh measurement of the reference row (10 x 10 m, 4 packages), so slow
  drifts of a shared machine cancel in the ratio; a least-squares fit ms/step = a + b packages.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import mujoco
import numpy as np

from omnitwin.model.floor import Floor
from omnitwin.model.geometry import BoxBody
from omnitwin.model.params import parameter_set
from omnitwin.scenario.schema import PackageSpec, Scenario
from omnitwin.sim.batch import run_batch
from omnitwin.sim.ensemble import member_specs, run_members
from omnitwin.sim.feed import lane_trajectory
from omnitwin.sim.runner import run_scenario

LANE_GAP_M = 0.5  # closest lane spacing before 0.4 m wide boxes on neighbouring lanes touch


def mujoco_stage_times(scenario: Scenario, params, plant_options: dict, steps: int = 2000) -> dict:
    """Mean ms per physics step of each MuJoCo stage, from mjData.timer (timer callback on), over
    the first ``steps`` physics steps of the scenario run by the ordinary run loop (camera,
    controllers, drive and all), so the figures describe the same run as every other row."""
    timers: dict[str, float] = {}

    def read_timers(plant) -> None:
        timer = plant.data.timer
        n = max(int(timer[mujoco.mjtTimer.mjTIMER_STEP].number), 1)
        timers.update({name: 1e3 * float(timer[i].duration) / n for i, name in enumerate(mujoco.mjTIMERSTRING)})

    short = scenario.with_overrides(duration_s=min(scenario.duration_s, steps * scenario.physics_step_s))
    mujoco.set_mjcb_time(time.perf_counter)
    try:
        run_scenario(short, "mujoco", params=params, plant_options=plant_options, inspect_plant=read_timers)
    finally:
        mujoco.set_mjcb_time(None)
    return timers


def ideal_batch_figures(scenario: Scenario, members: int) -> dict:
    """Aggregate real-time factor of `members` batched runs (simulated seconds of all members per
    wall second, on one core) against one single run measured just before, same process."""
    t0 = time.perf_counter()
    single = run_scenario(scenario, "ideal")
    single_wall = time.perf_counter() - t0
    stages: dict[str, list[float]] = {}
    t0 = time.perf_counter()
    results = run_batch([scenario.with_overrides(seed=scenario.seed + i) for i in range(members)], stage_times_s=stages)
    wall = time.perf_counter() - t0
    sim = float(single.t_s[-1])
    aggregate = sum(float(r.t_s[-1]) for r in results) / wall
    return {
        "members": members,
        "sim_time_s_per_member": sim,
        "wall_time_s": wall,
        "aggregate_real_time_factor": aggregate,
        "single_real_time_factor": sim / single_wall,
        "speedup_per_member": aggregate / (sim / single_wall),
        "stage_ms_per_control_step": {k: 1e3 * float(np.mean(v)) for k, v in stages.items()},
    }


def ensemble_batching(scenario: Scenario, members: int) -> dict:
    """`members` ideal members of the scenario through run_members (one worker), one at a time
    and then batched; the metrics must agree (the batch changes the wall time only)."""
    tasks = member_specs(scenario, "ideal", scenario.parameter_set, range(members))
    t0 = time.perf_counter()
    alone = run_members(tasks, workers=1, batch=False)
    alone_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    batched = run_members(tasks, workers=1, batch=True)
    batched_s = time.perf_counter() - t0
    same = all({k: v for k, v in a.items() if k not in _WALL} == {k: v for k, v in b.items() if k not in _WALL} for a, b in zip(alone, batched, strict=True))
    return {"members": members, "one_at_a_time_s": alone_s, "batched_s": batched_s, "speedup": alone_s / batched_s, "same_metrics": same}


_WALL = ("wall_time_s", "real_time_factor")


def twin_concurrent(scenario: Scenario, members: int = 2, threads: int = 2) -> dict:
    """`members` twin runs one after the other, then on `threads` threads; same process."""
    runs = [scenario.with_overrides(seed=scenario.seed + i) for i in range(members)]
    run_scenario(runs[0], "mujoco")  # the model in the cache and the code warm, for both rows
    t0 = time.perf_counter()
    for s in runs:
        run_scenario(s, "mujoco")
    sequential = time.perf_counter() - t0
    t0 = time.perf_counter()
    run_batch(runs, engine="mujoco", threads=threads)
    concurrent = time.perf_counter() - t0
    return {"members": members, "threads": threads, "sequential_s": sequential, "concurrent_s": concurrent, "speedup": sequential / concurrent}


def lane_grid_scenario(base: Scenario, n: int, floor: Floor) -> Scenario:
    """n packages on straight west-east lanes; when one lane per row would put rows closer than
    0.5 m, two lanes share each row (west half and east half of the floor)."""
    per_row = 1 if n <= 1 or (floor.height_m - 1.2) / (n - 1) >= LANE_GAP_M else 2
    rows = math.ceil(n / per_row)
    ys = np.linspace(0.6, floor.height_m - 0.6, rows) if rows > 1 else np.array([floor.height_m / 2])
    if rows > 1 and ys[1] - ys[0] < LANE_GAP_M:
        raise ValueError(f"{n} packages do not fit on a {floor.height_m:g} m floor with two lanes per row")
    spans = [(0.6, floor.width_m - 0.6)] if per_row == 1 else [(0.6, floor.width_m / 2 - 0.6), (floor.width_m / 2 + 0.6, floor.width_m - 0.6)]
    packages = []
    for i in range(n):
        y, (x0, x1) = float(ys[i // per_row]), spans[i % per_row]
        body = BoxBody(f"P{i + 1}", 0.8, 0.4, 0.2, 2.0, (x0, y, 0.0))
        packages.append(PackageSpec(body, "fstc", lane_trajectory((x0, y), (x1, y), 0.4), True, False))
    return replace(
        base,
        name=f"lanes_{n}_{floor.width_m:g}x{floor.height_m:g}",
        floor=floor,
        packages=tuple(packages),
        obstacles=(),
        expect={},
        feed=None,
        faults=type(base.faults)(),
    )


def _twin_row(scenario: Scenario, layout: str) -> dict:
    stages: dict[str, list[float]] = {}
    t0 = time.perf_counter()
    result = run_scenario(scenario, "mujoco", stage_times_s=stages, plant_options={"layout": layout})
    wall = time.perf_counter() - t0
    steps = round(scenario.duration_s / scenario.physics_step_s)
    physics = float(np.sum(stages["physics"]))
    loop = float(sum(np.sum(v) for v in stages.values()))
    sim = float(result.t_s[-1])
    return {"ms_per_physics_step": 1e3 * physics / steps, "real_time_factor": sim / wall, "loop_real_time_factor": sim / loop}


def scaling(base: Scenario, duration_s: float, packages=(1, 2, 4, 8, 12, 24), areas=((10.0, 10.0), (10.0, 20.0), (20.0, 20.0)), layout: str = "auto") -> dict:
    """Twin cost against packages and floor area; every row beside a fresh reference row."""
    margin = base.floor.margin_m
    reference = lane_grid_scenario(base, 4, Floor(10.0, 10.0, margin_m=margin)).with_overrides(duration_s=duration_s)
    _twin_row(reference, layout)  # build / load the models before any row is timed

    def measured(scenario: Scenario, label: dict) -> dict:
        ref = _twin_row(reference, layout)
        row = _twin_row(scenario, layout)
        stages = mujoco_stage_times(scenario, parameter_set(scenario.parameter_set), {"layout": layout}, steps=250)
        return {
            **label,
            **row,
            "mujoco_stage_ms_per_step": {k: stages[k] for k in ("step", "pos_collision", "col_broadphase", "col_narrowphase", "constraint", "pos_kinematics")},
            "reference_ms_per_physics_step": ref["ms_per_physics_step"],
            "ratio_to_reference": row["ms_per_physics_step"] / ref["ms_per_physics_step"],
        }

    rows_p = [
        measured(
            lane_grid_scenario(base, n, Floor(10.0, 10.0, margin_m=margin)).with_overrides(duration_s=duration_s), {"packages": n, "floor_m": [10.0, 10.0]}
        )
        for n in packages
    ]
    rows_a = [
        measured(lane_grid_scenario(base, 4, Floor(w, h, margin_m=margin)).with_overrides(duration_s=duration_s), {"packages": 4, "floor_m": [w, h]})
        for w, h in areas
    ]
    x = np.array([r["packages"] for r in rows_p], dtype=float)
    y = np.array([r["ms_per_physics_step"] for r in rows_p])  # each row's ratio x the mean reference
    y_norm = np.array([r["ratio_to_reference"] for r in rows_p]) * float(np.mean([r["reference_ms_per_physics_step"] for r in rows_p]))
    fit = np.polyfit(x, y, 1) if len(x) > 1 else np.array([0.0, float(y[0])])
    fit_norm = np.polyfit(x, y_norm, 1) if len(x) > 1 else fit
    return {
        "duration_s": duration_s,
        "packages": rows_p,
        "area": rows_a,
        "fit_ms_per_step": {"a_ms": float(fit[1]), "b_ms_per_package": float(fit[0])},
        "fit_reference_normalised": {"a_ms": float(fit_norm[1]), "b_ms_per_package": float(fit_norm[0])},
    }


def full_floor_ratio(scenario: Scenario, duration_s: float) -> dict:
    """The window layout against every module in MuJoCo, one after the other in this run."""
    short = scenario.with_overrides(duration_s=duration_s)
    window = _twin_row(short, "window")
    full = _twin_row(short, "full")
    return {"duration_s": duration_s, "window": window, "full": full, "ratio": full["ms_per_physics_step"] / window["ms_per_physics_step"]}
