"""`omnitwin bench`: speed of the twin (and the ideal engine beside it), measured, never asserted.

Figures: model build time cold (empty cache) and cached (second load); wall time per physics step
(median and 95th percentile over control periods, each period's wall time divided by its
physics steps); real-time factor; time per MuJoCo stage (mjData.timer, from a separate pass with
a timer callback, whose own cost would otherwise bias the step times) and per Python stage of
the run loop (sensing, controllers, logging, recording, physics). The ideal engine's figures for
the same scenario are always measured in the same run.

Levers (`--levers`): each changed alone against the baseline, in one process, one after another.
"""

from __future__ import annotations

import datetime
import os
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from omnitwin.analysis.bench_batch import ensemble_batching, full_floor_ratio, ideal_batch_figures, mujoco_stage_times, scaling, twin_concurrent
from omnitwin.analysis.bench_twin import SideRun, limit_ratio, side_by_side
from omnitwin.analysis.report import machine_info as platform_info
from omnitwin.engines.mujoco import build
from omnitwin.io.recording import RerunRecorder
from omnitwin.model.geometry import BoxBody
from omnitwin.model.params import parameter_set
from omnitwin.scenario.schema import DEFAULT_BOX_SIZE_M, DEFAULT_MASS_KG, PackageSpec, Scenario
from omnitwin.sim.batch import can_batch
from omnitwin.sim.feed import lane_trajectory
from omnitwin.sim.member import make_plant
from omnitwin.sim.runner import run_scenario

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_SCENARIO = ROOT / "scenarios" / "paper" / "four_packages.toml"


def machine_info() -> dict:

    return {"date": datetime.datetime.now().isoformat(timespec="seconds"), **platform_info(), "mujoco": mujoco.__version__}


def lane_packages_scenario(base: Scenario, n: int) -> Scenario:
    """n packages on straight west-east lanes spread over the floor's height, FSTC + FICA."""

    floor = base.floor
    lanes = np.linspace(0.6, floor.height_m - 0.6, n) if n > 1 else np.array([floor.height_m / 2])
    packages = []
    for i, y in enumerate(lanes):
        traj = lane_trajectory((0.6, float(y)), (floor.width_m - 0.6, float(y)), 0.4)
        packages.append(PackageSpec(BoxBody(f"P{i + 1}", *DEFAULT_BOX_SIZE_M, DEFAULT_MASS_KG, (0.6, float(y), 0.0)), "fstc", traj, True, False))
    if n > 1 and (lanes[1] - lanes[0]) < 0.5:
        raise ValueError(f"{n} lanes on a {floor.height_m:g} m floor are closer than 0.5 m: the boxes would overlap")
    return replace(base, name=f"lanes_{n}", packages=tuple(packages), obstacles=(), expect={}, feed=None, faults=type(base.faults)())


def _percentiles(values: list[float]) -> dict:
    a = np.asarray(values)
    return {"median": float(np.median(a)), "p95": float(np.percentile(a, 95)), "mean": float(np.mean(a))}


def build_times(scenario: Scenario, params, plant_options: dict) -> dict:
    """Cold build (fresh cache dir) and cached load of the twin's model, in seconds."""
    old = os.environ.get("OMNITWIN_CACHE_DIR")
    with tempfile.TemporaryDirectory() as cache:
        os.environ["OMNITWIN_CACHE_DIR"] = cache
        try:
            t0 = time.perf_counter()
            make_plant(scenario, params, plant_options).close()  # the run's own model (its window pool sized by the drive)
            cold = time.perf_counter() - t0
            t0 = time.perf_counter()
            make_plant(scenario, params, plant_options).close()
            cached = time.perf_counter() - t0
        finally:
            if old is None:
                os.environ.pop("OMNITWIN_CACHE_DIR", None)
            else:
                os.environ["OMNITWIN_CACHE_DIR"] = old
    return {"cold_s": cold, "cached_s": cached}


def timed_run(scenario: Scenario, engine: str, params, record: bool, plant_options: dict | None = None) -> dict:

    stages: dict[str, list[float]] = {}
    recorders: tuple[RerunRecorder, ...] = ()
    tmp = tempfile.TemporaryDirectory()
    if record:
        recorders = (RerunRecorder(Path(tmp.name) / "bench.rrd", 50.0),)
    t0 = time.perf_counter()
    result = run_scenario(scenario, engine, recorders, params=params, stage_times_s=stages, plant_options=plant_options)
    wall = time.perf_counter() - t0
    tmp.cleanup()
    substeps = round(scenario.control_period_s / (scenario.physics_step_s if engine == "mujoco" else scenario.ideal_step_s))
    per_step_ms = [1e3 * s / substeps for s in stages.get("physics", [])]
    sim = float(result.t_s[-1])
    loop_s = sum(sum(v) for v in stages.values())
    return {
        "engine": engine,
        "sim_time_s": sim,
        "wall_time_s": wall,
        "real_time_factor": sim / wall,
        "loop_real_time_factor": sim / loop_s if loop_s > 0 else None,  # without model build / load
        "ms_per_physics_step": _percentiles(per_step_ms) if per_step_ms else None,
        "python_stage_ms_per_control_step": {k: _percentiles([1e3 * x for x in v]) for k, v in stages.items()},
        "collisions": result.metrics["collisions"],
        "warnings": result.metrics["warnings"],
    }


def integrator_before_after(scenario: Scenario, params, plant_options: dict) -> dict:
    """The twin's speed with this round's `discrete` integrator and with round 1's `implicitfast`,
    measured one after the other in this process on the same scenario (the cache key covers the
    integrator, so each gets its own compiled model; the first run of each pays its load)."""
    rows = {}
    for name, value in (("implicitfast", mujoco.mjtIntegrator.mjINT_IMPLICITFAST), ("discrete", mujoco.mjtIntegrator.mjINT_DISCRETE)):
        chosen = build.INTEGRATOR
        build.INTEGRATOR = int(value)
        try:
            r = timed_run(scenario, "mujoco", params, False, plant_options)
        finally:
            build.INTEGRATOR = chosen
        rows[name] = {"loop_real_time_factor": r["loop_real_time_factor"], "ms_per_physics_step_median": r["ms_per_physics_step"]["median"]}
    rows["discrete_over_implicitfast_speed"] = rows["discrete"]["loop_real_time_factor"] / rows["implicitfast"]["loop_real_time_factor"]
    return rows


def bench(
    scenario: Scenario,
    record: bool = True,
    layout: str = "auto",
    levers: bool = False,
    members: int = 64,
    short_s: float = 3.0,
    with_scaling: bool = False,
    scaling_options: dict | None = None,
    side_runs: Sequence[SideRun] = (),
    scenario_path: str | Path | None = None,
    controller: str | None = None,
) -> dict:
    """Every figure of `omnitwin bench`; short_s [s] is the simulated time of the batch, concurrency,
    full-floor, side-by-side and scaling rows (each against its reference, measured in this run);
    side_runs: other interpreters / code trees run on scenario_path beside this one (first row), on
    the scenario's parameter set and with controller (the tracked packages', if given: it is already
    applied to scenario)."""

    params = parameter_set(scenario.parameter_set)
    options = {"layout": layout}
    report: dict[str, Any] = {
        "machine": machine_info(),
        "scenario": scenario.name,
        "parameter_set": scenario.parameter_set,
        "controller": controller,
        "floor_m": [scenario.floor.width_m, scenario.floor.height_m],
        "modules": scenario.floor.n_modules,
        "motors": scenario.floor.n_wheels,
        "packages": len(scenario.packages),
        "duration_s": scenario.duration_s,
        "recording": record,
        "layout": layout,
    }
    report["build"] = build_times(scenario, params, options)
    report["mujoco"] = timed_run(scenario, "mujoco", params, record, options)
    report["ideal"] = timed_run(scenario, "ideal", params, record)
    report["mujoco_stage_ms_per_step"] = mujoco_stage_times(scenario, params, options)
    report["ratio_ideal_over_mujoco_speed"] = report["ideal"]["real_time_factor"] / report["mujoco"]["real_time_factor"]
    report["twin"] = report["mujoco"]  # the stable name; "mujoco" kept for older readers
    report["twin_limit"] = limit_ratio(scenario)
    report["twin"]["limit_ratio"] = report["twin_limit"]["limit_ratio"]
    report["twin_limit_sleeping"] = limit_ratio(scenario, plant_options={"sleep_parked_slots": True})  # the lever, not the default
    short = scenario.with_overrides(duration_s=min(short_s, scenario.duration_s))
    batched = can_batch(short)  # the ideal batch rows: not for a pose controller (it runs alone), a feed or the camera
    report["ideal_batch"] = ideal_batch_figures(short, members) if batched else None
    report["ensemble_batching"] = ensemble_batching(short, min(members, 32)) if batched else None
    report["twin_concurrent"] = twin_concurrent(short)
    report["full_floor_ratio"] = full_floor_ratio(scenario, min(short_s, 1.0, scenario.duration_s))
    report["integrator"] = integrator_before_after(short, params, options)
    if side_runs:
        here = SideRun("this tree, this python", sys.executable)
        duration = min(short_s, scenario.duration_s)
        path = scenario_path or DEFAULT_SCENARIO
        report["side_by_side"] = side_by_side(path, duration, [here, *side_runs], parameter_set=scenario.parameter_set, controller=controller or "")
    if with_scaling:
        report["scaling"] = scaling(scenario, min(short_s, scenario.duration_s), layout=layout, **(scaling_options or {}))
    if levers:
        report["levers"] = lever_table(scenario, params, record)
    return report


def lever_table(scenario: Scenario, params, record: bool) -> list[dict]:
    """Each lever alone against the baseline (the scenario's own physics step and control period)."""
    rows = []

    def row(name: str, s: Scenario, rec: bool, options: dict) -> None:
        r = timed_run(s, "mujoco", params, rec, options)
        stages = r["python_stage_ms_per_control_step"]
        rows.append(
            {
                "lever": name,
                "ms_per_physics_step_median": r["ms_per_physics_step"]["median"],
                "ms_per_physics_step_p95": r["ms_per_physics_step"]["p95"],
                "ms_per_control_step_median": sum(v["median"] for v in stages.values()),
                "loop_real_time_factor": r["loop_real_time_factor"],
                "real_time_factor": r["real_time_factor"],
                "collisions": r["collisions"],
                "warnings": r["warnings"],
            }
        )

    step_ms = 1e3 * scenario.physics_step_s
    control_ms = 1e3 * scenario.control_period_s
    row(
        f"baseline: wheel window, parked pairs at the sink, {step_ms:g} ms physics, {control_ms:g} ms control, recording {'on' if record else 'off'}",
        scenario,
        record,
        {"layout": "window"},
    )
    row("recording off", scenario, False, {"layout": "window"})
    row("physics step 1 ms (before)", replace(scenario, physics_step_s=0.001), record, {"layout": "window"})
    row("parked slots keep their pairs on their last boxes", scenario, record, {"layout": "window", "mask_parked_slots": False})
    row("parked slots sleeping (MuJoCo sleeping islands; off by default)", scenario, record, {"layout": "window", "sleep_parked_slots": True})
    row("control period 20 ms", replace(scenario, control_period_s=0.02, ideal_step_s=0.02), record, {"layout": "window"})
    short = scenario.with_overrides(duration_s=min(1.0, scenario.duration_s))
    row("full layout, every module in MuJoCo (before; first 1 s only)", short, record, {"layout": "full"})
    return rows


def format_report(r: dict) -> str:
    m, i = r["mujoco"], r["ideal"]
    lines = [
        f"omnitwin bench  {r['machine']['date']}  {r['machine']['cpu']} ({r['machine']['cores']} cores), mujoco {r['machine']['mujoco']}",
        f"scenario {r['scenario']}: {r['floor_m'][0]:g} x {r['floor_m'][1]:g} m, {r['modules']} modules, {r['motors']} motors, {r['packages']} packages, "
        f"{r['duration_s']:g} s, recording {'on' if r['recording'] else 'off'}, layout {r['layout']}, {r['parameter_set']} set, "
        f"controllers {r['controller'] or 'of the scenario'}",
        f"model build: cold {r['build']['cold_s']:.2f} s, cached {r['build']['cached_s']:.3f} s",
        f"mujoco: {m['ms_per_physics_step']['median']:.3f} ms/step median, {m['ms_per_physics_step']['p95']:.3f} p95, "
        f"real-time factor {m['real_time_factor']:.2f} (loop only {m['loop_real_time_factor']:.2f})",
        f"ideal:  real-time factor {i['real_time_factor']:.1f}  ({r['ratio_ideal_over_mujoco_speed']:.1f}x the twin's speed)",
        "python stages, ms per control step (median): " + ", ".join(f"{k} {v['median']:.3f}" for k, v in m["python_stage_ms_per_control_step"].items()),
        "mujoco stages, ms per physics step (mean): " + ", ".join(f"{k} {v:.3f}" for k, v in r["mujoco_stage_ms_per_step"].items() if v > 0),
    ]
    b, c, f, e = r["ideal_batch"], r["twin_concurrent"], r["full_floor_ratio"], r["ensemble_batching"]
    if b is None or e is None:
        lines.append("ideal batch and ensemble check: not measured (these controllers, a feed or the camera are not batched)")
    else:
        lines.append(
            f"ideal batch: {b['members']} members, aggregate real-time factor {b['aggregate_real_time_factor']:.1f} per core "
            f"(single run beside it {b['single_real_time_factor']:.1f}: {b['speedup_per_member']:.1f}x per member)"
        )
        lines.append(
            f"ensemble check, {e['members']} ideal members on one worker: batched {e['speedup']:.1f}x as fast as one at a time "
            f"({e['batched_s']:.1f} s against {e['one_at_a_time_s']:.1f} s; same metrics: {e['same_metrics']})"
        )
    lines.append(f"twin members on {c['threads']} threads: {c['speedup']:.2f}x the sequential speed")
    lines.append(f"full floor in MuJoCo: {f['ratio']:.2f}x the window layout's ms per physics step")
    t = r["twin_limit"]
    lines.append(
        f"physical limit: window {t['window_ms_per_physics_step']:.3f} ms/step ({t['window_slots_active']} of {t['window_slots']} wheel slots active) "
        f"against {t['limit_ms_per_physics_step']:.3f} ms/step for the {t['wheels_under_boxes']} wheels under the boxes: limit_ratio {t['limit_ratio']:.2f}"
    )
    if "carrying" in t:  # reports since 2026-12-18 (midday)
        lines.append(
            f"  against the {t['carrying']['wheels']} wheels carrying the boxes (under, or a roller touching one): "
            f"limit_ratio {t['carrying']['limit_ratio']:.2f}; MuJoCo contacts at the blocks' ends: window {t['contacts_window_mean']:.1f}, "
            f"limits {t['contacts_limit_mean']:.1f} and {t['carrying']['contacts_mean']:.1f}"
        )
    t = r["twin_limit_sleeping"]
    lines.append(f"  with parked slots sleeping (option, off by default): limit_ratio {t['limit_ratio']:.2f}")
    for row in r.get("side_by_side", {}).get("rows", []):
        lines.append(
            f"  side by side [{row['label']}] mujoco {row['mujoco']}: loop real-time factor {row['loop_real_time_factor']:.2f}, "
            f"{row['physics_ms_per_step']:.3f} ms/physics step, {row['speed_over_first']:.2f}x the first row's speed "
            f"(by CPU time {row['cpu_speed_over_first']:.2f}x)"
        )
    g = r["integrator"]
    lines.append(
        f"integrator: discrete {g['discrete']['loop_real_time_factor']:.2f}x real time, implicitfast (round 1) "
        f"{g['implicitfast']['loop_real_time_factor']:.2f}x: discrete at {g['discrete_over_implicitfast_speed']:.2f}x the speed"
    )
    for row in r.get("scaling", {}).get("packages", []) + r.get("scaling", {}).get("area", []):
        lines.append(
            f"  scaling {row['packages']:>2} packages {row['floor_m'][0]:g}x{row['floor_m'][1]:g} m: {row['ms_per_physics_step']:.3f} ms/step, "
            f"{row['ratio_to_reference']:.2f}x the reference row, real-time factor {row['real_time_factor']:.2f} "
            f"(loop only {row['loop_real_time_factor']:.2f}); mujoco ms/step: " + ", ".join(f"{k} {v:.3f}" for k, v in row["mujoco_stage_ms_per_step"].items())
        )
    if "scaling" in r:
        fit = r["scaling"]["fit_reference_normalised"]
        lines.append(f"  fit: ms/step = {fit['a_ms']:.3f} + {fit['b_ms_per_package']:.4f} x packages")
    for row in r.get("levers", []):
        lines.append(
            f"  lever {row['lever']}: {row['ms_per_physics_step_median']:.3f} ms/physics step, "
            f"{row['ms_per_control_step_median']:.2f} ms/control step, loop RTF {row['loop_real_time_factor']:.2f}"
        )
    return "\n".join(lines)
