"""The run loop shared by both engines: sense, control, act, log; then metrics.

Rates: the plant integrates at its own physics step inside Plant.step; this loop runs once per
control period. Controllers see only the camera's measured poses.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import Callable, Protocol

import numpy as np

from controllers.conveyor import ControllerConfig, ControlOutput, ConveyorController
from controllers.pid import PidParams
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.plant import Plant
from omnitwin.model.params import ConveyorParams, parameter_set
from omnitwin.scenario.members import camera_rng
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.drive import Drive, combine_limits
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.feed import FeedState
from omnitwin.sim.metrics import clearance_series, count_intervals, package_metrics
from omnitwin.sim.sensing import Camera


class RunAborted(RuntimeError):
    """The physics diverged (NaN or a MuJoCo warning); the message gives sim time and cause."""


@dataclass
class StepFrame:
    """Everything known at one control step, handed to recorders."""

    step: int
    t_s: float
    true_xyyaw: np.ndarray
    measured_xyyaw: np.ndarray
    control: ControlOutput
    wheel_currents_a: np.ndarray
    wheel_speeds_rad_s: np.ndarray
    diagnostics: dict[str, np.ndarray]


class Recorder(Protocol):
    def begin(self, run: "RunContext") -> None: ...
    def log_step(self, frame: StepFrame) -> None: ...
    def end(self, result: "RunResult") -> None: ...


@dataclass
class RunContext:
    scenario: Scenario
    engine: str
    params: ConveyorParams
    seed: int


@dataclass
class RunResult:
    context: RunContext
    t_s: np.ndarray  # (T,)
    true_xyyaw: np.ndarray  # (T, n, 3)
    measured_xyyaw: np.ndarray  # (T, n, 3)
    reference_xy: np.ndarray  # (T, n, 2)
    error_xy: np.ndarray  # (T, n, 2)
    sigma_xy: np.ndarray  # (T, n, 2)
    command_xy: np.ndarray  # (T, n, 2)
    adjusted_xy: np.ndarray  # (T, n, 2)
    fica_gain: np.ndarray  # (T, n)
    fica_deflection_rad: np.ndarray  # (T, n)
    velocity_xy: np.ndarray  # (T, n, 2) true, for metrics only
    wheels_under: np.ndarray  # (T, n) number of energised wheels
    clearance_m: np.ndarray  # (T,)
    diagnostics: dict[str, np.ndarray]  # (T, ...) each
    metrics: dict = field(default_factory=dict)
    aborted: str | None = None
    wall_time_s: float = 0.0


def speed_gain(params: ConveyorParams) -> float:
    """Package speed per wheel volt with no slip and no load: r_W / (Kb + R zeta / Kt) [m/s/V]."""
    return params.wheel.radius_m * params.no_load_speed_rad_s_per_v()


def build_controller(scenario: Scenario, params: ConveyorParams) -> ConveyorController:
    configs = [ControllerConfig(p.controller, p.trajectory, (p.body.length_m, p.body.width_m), p.fica, p.feedforward) for p in scenario.packages]
    k_v = speed_gain(params)
    lag_s = scenario.packages[0].body.mass_kg / params.friction.package_viscous_n_s_per_m if params.friction.package_viscous_n_s_per_m > 0 else 0.0
    pid = PidParams.simc(k_v, lag_s, scenario.control_period_s, scenario.pid_closed_loop_time_constant_s)
    floor = scenario.floor
    obstacles = scenario.obstacles
    controller = ConveyorController(
        configs,
        scenario.control_period_s,
        floor.wheels_under,
        floor.wheel_xy,
        floor.wheel_drive_xy,
        k_v,
        fstc=scenario.fstc,
        pid=pid,
        obstacles_xy=np.array([o.start_xyyaw[:2] for o in obstacles]).reshape(-1, 2),
        obstacle_width_m=np.array([o.width_m for o in obstacles]),
        max_voltage_v=params.motor.max_voltage_v,
    )
    for i, p in enumerate(scenario.packages):
        if p.fed:
            controller.release(i)  # parked until the feed releases it
    return controller


def make_plant(scenario: Scenario, engine: str, params: ConveyorParams, options: dict | None = None) -> Plant:
    """The engine's plant. options go to the MuJoCo plant (layout, use_cache: benchmark levers)."""
    bodies = [p.body for p in scenario.packages]
    if engine == "ideal":

        return IdealPlant(scenario.floor, params, bodies, scenario.ideal_step_s, faults=wheel_faults(scenario))
    if engine == "mujoco":

        return MujocoPlant(scenario.floor, params, bodies, list(scenario.obstacles), scenario.physics_step_s, faults=wheel_faults(scenario), **(options or {}))
    raise ValueError(f"unknown engine {engine!r}; valid: ideal, mujoco")


def run_scenario(
    scenario: Scenario,
    engine: str = "ideal",
    recorders: tuple[Recorder, ...] = (),
    progress: Callable[[float, float], None] | None = None,
    params: ConveyorParams | None = None,
    stop_requested: Callable[[], bool] | None = None,
    stage_times_s: dict[str, list[float]] | None = None,
    plant_options: dict | None = None,
) -> RunResult:
    """Run one scenario on one engine. stage_times_s, if given, collects per-control-step wall
    times [s] of each stage (sensing, controllers, logging, recording, physics) for benchmarks."""
    params = params or parameter_set(scenario.parameter_set)
    context = RunContext(scenario, engine, params, scenario.seed)
    wall_start = time.perf_counter()
    plant = make_plant(scenario, engine, params, plant_options)
    controller = build_controller(scenario, params)
    camera = Camera(scenario.sensing, scenario.control_period_s, camera_rng(scenario.seed, scenario.member))
    drive = Drive(combine_limits(scenario.limits, params.drive), speed_gain(params), scenario.control_period_s, scenario.floor.n_wheels)
    try:
        for r in recorders:
            r.begin(context)
        period = scenario.control_period_s
        n_steps = int(round(scenario.duration_s / period))
        n = len(scenario.packages)
        log = _Log(n_steps + 1, n)
        feed = FeedState(scenario.feed, first_slot=n - scenario.feed.pool) if scenario.feed is not None else None
        memory_mb = []
        steps_per_minute = int(round(60.0 / period))
        aborted = None
        recorded = 0
        clock = StageClock(stage_times_s)
        for k in range(n_steps + 1):
            t = k * period
            clock.start()
            if feed is not None:
                feed.update(t, plant.package_poses(), plant, controller)
            true = plant.package_poses()
            cause = _divergence(plant, true, None)
            if cause is not None:  # before the controllers see it
                aborted = f"diverged at t = {t:.3f} s: {cause}"
                break
            measured = camera.measure(t, true)
            clock.lap("sensing")
            control = controller.update(t, measured)
            control.wheel_voltages_v = drive.apply(control.wheel_voltages_v)
            clock.lap("controllers")
            frame = StepFrame(k, t, true, measured, control, plant.wheel_currents_a(), plant.wheel_speeds_rad_s(), plant.diagnostics())
            log.record(k, t, true, measured, control, plant.package_velocities(), frame.diagnostics)
            recorded = k + 1
            clock.lap("logging")
            for r in recorders:
                r.log_step(frame)
            clock.lap("recording")
            if feed is not None and k % steps_per_minute == 0:
                memory_mb.append(_resident_memory_mb())
            cause = _divergence(plant, true, control)
            if cause is not None:
                aborted = f"diverged at t = {t:.3f} s: {cause}"
                break
            if k == n_steps or (stop_requested is not None and stop_requested()):
                if k != n_steps:
                    aborted = f"interrupted at t = {t:.3f} s"
                break
            try:
                plant.step(control.wheel_voltages_v, period)
            except RuntimeError as exc:  # the twin refuses a step it cannot simulate faithfully
                aborted = f"diverged at t = {t:.3f} s: {exc}"
                break
            clock.lap("physics")
            if progress is not None:
                progress(t + period, scenario.duration_s)
        if feed is not None:
            memory_mb.append(_resident_memory_mb())
        arr = log.trimmed(recorded)
        sizes = np.array([[p.body.length_m, p.body.width_m] for p in scenario.packages]).reshape(n, 2)
        obstacle_poses = np.array([o.start_xyyaw for o in scenario.obstacles]).reshape(-1, 3)
        obstacle_sizes = np.array([[o.length_m, o.width_m] for o in scenario.obstacles]).reshape(-1, 2)
        clearance, overlap = clearance_series(arr["true"], sizes, obstacle_poses, obstacle_sizes)
        result = RunResult(
            context, arr["t"], arr["true"], arr["meas"], arr["ref"], arr["err"], arr["sig"], arr["cmd"], arr["adj"], arr["gain"], arr["defl"], arr["vel"], arr["under"],
            clearance, arr["diagnostics"], aborted=aborted,
        )
        result.wall_time_s = time.perf_counter() - wall_start
        result.metrics = compute_metrics(result, overlap, plant_warnings=_warning_count(plant))
        if feed is not None:  # soak runs: throughput, and resident memory (not deterministic, so only here)
            result.metrics["feed"] = feed.metrics(float(result.t_s[-1]))
            after_first_minute = memory_mb[1:] if len(memory_mb) > 2 else memory_mb[-1:]
            result.metrics["memory_mb"] = {"samples_per_minute": memory_mb, "growth_after_first_minute": max(after_first_minute) - after_first_minute[0]}
        for r in recorders:
            r.end(result)
    finally:
        for r in recorders:  # a crash still leaves a valid partial recording
            close = getattr(r, "close", None)
            if close is not None:
                close()
    return result


class StageClock:
    """Per-stage wall-clock laps; a no-op unless a dict to fill is given."""

    def __init__(self, sink: dict[str, list[float]] | None) -> None:
        self.sink = sink
        self._last = 0.0

    def start(self) -> None:
        if self.sink is not None:
            self._last = time.perf_counter()

    def lap(self, stage: str) -> None:
        if self.sink is not None:
            now = time.perf_counter()
            self.sink.setdefault(stage, []).append(now - self._last)
            self._last = now


class _Log:
    """Preallocated per-step arrays: a long run's memory stays flat after its first step."""

    def __init__(self, steps: int, n: int) -> None:
        # np.full writes every page now: the resident set is taken at the start, not during the run
        self.a = {
            "t": np.full(steps, 0.0),
            "true": np.full((steps, n, 3), 0.0),
            "meas": np.full((steps, n, 3), 0.0),
            "ref": np.full((steps, n, 2), 0.0),
            "err": np.full((steps, n, 2), 0.0),
            "sig": np.full((steps, n, 2), 0.0),
            "cmd": np.full((steps, n, 2), 0.0),
            "adj": np.full((steps, n, 2), 0.0),
            "gain": np.full((steps, n), 0.0),
            "defl": np.full((steps, n), 0.0),
            "vel": np.full((steps, n, 2), 0.0),
            "under": np.full((steps, n), 0, dtype=np.int64),
        }
        self.steps = steps
        self.diagnostics: dict[str, np.ndarray] = {}

    def record(self, k: int, t: float, true, measured, control: ControlOutput, velocity, diagnostics: dict) -> None:
        a = self.a
        a["t"][k] = t
        a["true"][k] = true
        a["meas"][k] = measured
        a["ref"][k] = control.reference_xy
        a["err"][k] = control.error_xy
        a["sig"][k] = control.sigma_xy
        a["cmd"][k] = control.command_xy
        a["adj"][k] = control.adjusted_xy
        a["gain"][k] = control.fica_gain
        a["defl"][k] = control.fica_deflection_rad
        a["vel"][k] = velocity
        a["under"][k] = [len(w) for w in control.wheel_sets]
        for name, value in diagnostics.items():
            value = np.asarray(value)
            store = self.diagnostics.get(name)
            if store is None or store.shape[1:] != value.shape:
                if store is not None:  # a variable-size signal (e.g. contact points): not kept in the run log
                    continue
                store = self.diagnostics[name] = np.full((self.steps, *value.shape), 0, dtype=value.dtype)
            store[k] = value

    def trimmed(self, count: int) -> dict:
        out = {name: v[:count] for name, v in self.a.items()}
        out["diagnostics"] = {name: v[:count] for name, v in self.diagnostics.items()}
        return out


def _resident_memory_mb() -> float:
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except OSError:  # not Linux
        return float("nan")


def _warning_count(plant: Plant) -> int:
    count = getattr(plant, "warning_count", None)
    if count is not None:
        return int(count())
    return 0


def _divergence(plant: Plant, true: np.ndarray, control: ControlOutput | None) -> str | None:
    if not np.all(np.isfinite(true)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(true), axis=1))[0])
        return f"NaN or inf in the state of package {bad}"
    if control is not None and not np.all(np.isfinite(control.wheel_voltages_v)):
        return "NaN or inf in the wheel voltages"
    warn = getattr(plant, "warning_message", None)
    if warn is not None:
        message = warn()
        if message:
            return message
    return None


def compute_metrics(result: RunResult, overlap: np.ndarray, plant_warnings: int) -> dict:
    s = result.context.scenario
    sim_time = float(result.t_s[-1]) if len(result.t_s) else 0.0
    packages = []
    for i, spec in enumerate(s.packages):
        polyline = spec.trajectory.polyline(2000) if spec.trajectory is not None else None
        m = {"name": spec.body.name, "controller": spec.controller}
        m.update(package_metrics(result.t_s, result.true_xyyaw[:, i, :2], result.reference_xy[:, i], polyline, s.convergence_tolerance_m, s.settle_time_s))
        yaw = np.unwrap(result.true_xyyaw[:, i, 2])
        m["yaw_drift_rad"] = float(np.max(np.abs(yaw - yaw[0])))
        slip = result.diagnostics.get("slip_m_per_s")
        # slip is undefined (NaN) while no wheel is under the package (parked, or off the floor)
        m["max_slip_m_per_s"] = float(np.nanmax(slip[:, i])) if slip is not None and slip.size and np.any(np.isfinite(slip[:, i])) else None
        no_wheels = result.diagnostics.get("wheels_under_count")
        m["time_without_wheels_s"] = float(np.count_nonzero(no_wheels[:-1, i] == 0) * s.control_period_s) if no_wheels is not None and len(no_wheels) > 1 else 0.0
        packages.append(m)
    finite_clear = result.clearance_m[np.isfinite(result.clearance_m)]
    return {
        "scenario": s.name,
        "engine": result.context.engine,
        "parameter_set": result.context.params.name,
        "seed": result.context.seed,
        "member": s.member,
        "sim_time_s": sim_time,
        "wall_time_s": result.wall_time_s,
        "real_time_factor": sim_time / result.wall_time_s if result.wall_time_s > 0 else None,
        "min_clearance_m": float(finite_clear.min()) if finite_clear.size else None,
        "collisions": count_intervals(overlap),
        "warnings": plant_warnings,
        "diverged": result.aborted is not None and result.aborted.startswith("diverged"),
        "aborted": result.aborted,
        "packages": packages,
    }
