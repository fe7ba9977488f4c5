"""The run loop shared by both engines: sense, control, act, log; then metrics.

Rates: the plant integrates at its own physics step inside Plant.step; this loop runs once per
control period. Controllers see only the camera's measured poses.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from controllers.conveyor import ControllerConfig, ControllerSettings, ControlOutput, ConveyorController, Obstacles
from controllers.pid import PidParams
from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.plant import Plant
from omnitwin.model.geometry import PARK_ORIGIN_XY, PARK_SPACING_M
from omnitwin.model.params import ConveyorParams, parameter_set
from omnitwin.model.trajectory import METRIC_POINTS
from omnitwin.scenario.limits import check_run_size
from omnitwin.scenario.members import camera_rng
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.drive import Drive, combine_limits
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.feed import FeedState
from omnitwin.sim.metrics import (
    clearance_series,
    contested_wheel_agreement,
    count_intervals,
    package_metrics,
    wheel_agreement,
    yaw_and_delivery_metrics,
)
from omnitwin.sim.pose import PoseController, build_pose_controller, uses_pose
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
    control: ControlOutput  # what the controllers commanded (control.wheel_voltages_v)
    applied_v: np.ndarray  # (n_wheels,) what the drive let through to the motors [V]
    wheel_currents_a: np.ndarray
    wheel_speeds_rad_s: np.ndarray
    diagnostics: dict[str, np.ndarray]


class Recorder(Protocol):
    def begin(self, run: RunContext) -> None: ...
    def log_step(self, frame: StepFrame) -> None: ...
    def end(self, result: RunResult) -> None: ...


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
    wheel_ids: np.ndarray  # (T, n, slots) the wheels each package owns (-1: unused slot)
    commanded_v: np.ndarray  # (T, n, slots) the controllers' voltages on those wheels [V]
    applied_v: np.ndarray  # (T, n, slots) the drive's output on those wheels [V]
    metrics: dict = field(default_factory=dict)
    aborted: str | None = None
    wall_time_s: float = 0.0


def build_controller(scenario: Scenario, params: ConveyorParams) -> ConveyorController | PoseController:
    if uses_pose(scenario):  # issue 17: one PoseController for the whole floor
        return build_pose_controller(scenario, params)
    configs = [ControllerConfig(p.controller, p.trajectory, (p.body.length_m, p.body.width_m), p.fica, p.feedforward) for p in scenario.packages]
    k_v = params.rim_speed_per_volt_m_per_s
    lag_s = scenario.packages[0].body.mass_kg / params.friction.package_viscous_n_s_per_m if params.friction.package_viscous_n_s_per_m > 0 else 0.0
    pid = PidParams.simc(k_v, lag_s, scenario.control_period_s, scenario.pid_closed_loop_time_constant_s)
    settings = ControllerSettings(scenario.control_period_s, k_v, fstc=scenario.fstc, pid=pid)
    obstacles = Obstacles(np.array([o.start_xyyaw[:2] for o in scenario.obstacles]).reshape(-1, 2), np.array([o.width_m for o in scenario.obstacles]))
    controller = ConveyorController(configs, scenario.floor, settings, obstacles)
    for i, p in enumerate(scenario.packages):
        if p.fed:
            controller.release(i)  # parked until the feed releases it
    return controller


def make_plant(scenario: Scenario, engine: str, params: ConveyorParams, options: dict | None = None, faults: WheelFaults | None = None) -> Plant:
    """The engine's plant. options go to the MuJoCo plant (layout, use_cache: benchmark levers)."""
    bodies = [p.body for p in scenario.packages]
    faults = wheel_faults(scenario) if faults is None else faults
    if engine == "ideal":
        return IdealPlant(scenario.floor, params, bodies, scenario.ideal_step_s, faults=faults)
    if engine == "mujoco":
        return MujocoPlant(scenario.floor, params, bodies, list(scenario.obstacles), scenario.physics_step_s, faults=faults, **(options or {}))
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
    inspect_plant: Callable[[Plant], None] | None = None,
) -> RunResult:
    """Run one scenario on one engine. stage_times_s, if given, collects per-control-step wall
    times [s] of each stage (sensing, controllers, logging, recording, physics) for benchmarks;
    inspect_plant, if given, sees the plant once after the run, before it is closed (benchmarks
    read MuJoCo's stage timers there)."""
    check_run_size(scenario)  # before anything is opened: a --duration override may have grown it
    params = params or parameter_set(scenario.parameter_set)
    context = RunContext(scenario, engine, params, scenario.seed)
    wall_start = time.perf_counter()
    faults = wheel_faults(scenario)
    plant = make_plant(scenario, engine, params, plant_options, faults)
    controller = build_controller(scenario, params)
    camera = Camera(scenario.sensing, scenario.control_period_s, camera_rng(scenario.seed, scenario.member))
    drive = Drive(combine_limits(scenario.limits, params.drive), params.rim_speed_per_volt_m_per_s, scenario.control_period_s, scenario.floor.n_wheels, faults)
    loop = _RunLoop(scenario, plant, controller, camera, drive, recorders, StageClock(stage_times_s))
    try:
        for r in recorders:
            r.begin(context)
        aborted = loop.run(progress, stop_requested)
        result = _result(context, loop, aborted, wall_start)
        for r in recorders:
            r.end(result)
    finally:
        if inspect_plant is not None:
            inspect_plant(plant)
        plant.close()
        for r in recorders:  # a crash still leaves a valid partial recording
            close = getattr(r, "close", None)
            if close is not None:
                close()
    return result


class _RunLoop:
    """One run's control loop: sense, control, drive, log, record, step the plant."""

    def __init__(self, scenario: Scenario, plant: Plant, controller, camera: Camera, drive: Drive, recorders: tuple[Recorder, ...], clock: StageClock) -> None:
        self.scenario, self.plant, self.controller, self.camera, self.drive = scenario, plant, controller, camera, drive
        self.recorders, self.clock = recorders, clock
        self.period = scenario.control_period_s
        self.n_steps = round(scenario.duration_s / self.period)
        n = len(scenario.packages)
        self.log = _Log(self.n_steps + 1, n, wheel_slots_per_package(scenario))
        self.feed = FeedState(scenario.feed, first_slot=n - scenario.feed.pool) if scenario.feed is not None else None
        self.memory_mb: list[float] = []
        self.steps_per_minute = round(60.0 / self.period)
        self.recorded = 0

    def run(self, progress: Callable[[float, float], None] | None, stop_requested: Callable[[], bool] | None) -> str | None:
        """Every control step up to the duration; returns why the run stopped early, or None."""
        aborted = None
        for k in range(self.n_steps + 1):
            t = k * self.period
            aborted = self._control_step(k, t)
            if aborted is not None:
                break
            if k == self.n_steps or (stop_requested is not None and stop_requested()):
                if k != self.n_steps:
                    aborted = f"interrupted at t = {t:.3f} s"
                break
            try:
                self.plant.step(self._applied_v, self.period)
            except RuntimeError as exc:  # the twin refuses a step it cannot simulate faithfully
                aborted = f"diverged at t = {t:.3f} s: {exc}"
                break
            self.clock.lap("physics")
            if progress is not None:
                progress(t + self.period, self.scenario.duration_s)
        if self.feed is not None:
            self.memory_mb.append(_resident_memory_mb())
        return aborted

    def _control_step(self, k: int, t: float) -> str | None:
        """Sense, control, drive, log and record step k; the divergence cause, or None."""
        plant, clock = self.plant, self.clock
        clock.start()
        if self.feed is not None:
            self.feed.update(t, plant.package_poses(), plant, self.controller)
        true = plant.package_poses()
        cause = _divergence(plant, true, None, self.scenario)
        if cause is not None:  # before the controllers see it
            return f"diverged at t = {t:.3f} s: {cause}"
        measured = self.camera.measure(t, true)
        clock.lap("sensing")
        control = self.controller.update(t, measured)
        applied_v = self._applied_v = self.drive.apply(control.wheel_voltages_v)
        clock.lap("controllers")
        frame = StepFrame(k, t, true, measured, control, applied_v, plant.wheel_currents_a(), plant.wheel_speeds_rad_s(), plant.diagnostics())
        self.log.record(k, t, true, measured, control, applied_v, plant.package_velocities(), frame.diagnostics)
        self.recorded = k + 1
        clock.lap("logging")
        for r in self.recorders:
            r.log_step(frame)
        clock.lap("recording")
        if self.feed is not None and k % self.steps_per_minute == 0:
            self.memory_mb.append(_resident_memory_mb())
        # the state and the plant's warnings passed above and have not changed since: the voltages remain
        cause = _voltage_divergence(applied_v)
        return None if cause is None else f"diverged at t = {t:.3f} s: {cause}"


def _result(context: RunContext, loop: _RunLoop, aborted: str | None, wall_start_s: float) -> RunResult:
    """The run's logged arrays, clearance and metrics."""
    scenario = context.scenario
    n = len(scenario.packages)
    arr = loop.log.trimmed(loop.recorded)
    sizes = np.array([[p.body.length_m, p.body.width_m] for p in scenario.packages]).reshape(n, 2)
    obstacle_poses = np.array([o.start_xyyaw for o in scenario.obstacles]).reshape(-1, 3)
    obstacle_sizes = np.array([[o.length_m, o.width_m] for o in scenario.obstacles]).reshape(-1, 2)
    clearance, overlap = clearance_series(arr["true"], sizes, obstacle_poses, obstacle_sizes)
    series = [arr[key] for key in ("t", "true", "meas", "ref", "err", "sig", "cmd", "adj", "gain", "defl", "vel", "under")]
    result = RunResult(context, *series, clearance, arr["diagnostics"], arr["wheel_ids"], arr["commanded_v"], arr["applied_v"], aborted=aborted)
    result.wall_time_s = time.perf_counter() - wall_start_s
    result.metrics = compute_metrics(result, overlap, plant_warnings=loop.plant.warning_count())
    if loop.feed is not None:  # soak runs: throughput, and resident memory (not deterministic, so only here)
        result.metrics["feed"] = loop.feed.metrics(float(result.t_s[-1]))
        after_first_minute = loop.memory_mb[1:] if len(loop.memory_mb) > 2 else loop.memory_mb[-1:]
        result.metrics["memory_mb"] = {"samples_per_minute": loop.memory_mb, "growth_after_first_minute": max(after_first_minute) - after_first_minute[0]}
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


def wheel_slots_per_package(scenario: Scenario) -> int:
    """An upper bound on the wheels one package can own: every wheel's lattice cell lies within
    0.21 m of it (a module is 0.36 m across), so the wheels under a footprint of half-diagonal R
    have their cells inside a disc of radius R + 0.21 m; wheel density is 3 per module area."""
    module_area_m2 = math.sqrt(3.0) / 2.0 * scenario.floor.module.width_m**2
    half_diagonal_m = max((0.5 * math.hypot(p.body.length_m, p.body.width_m) for p in scenario.packages), default=0.0)
    bound = math.ceil(3.0 / module_area_m2 * math.pi * (half_diagonal_m + 0.21) ** 2)
    return max(1, min(bound, scenario.floor.n_wheels))


class _Log:
    """Preallocated per-step arrays: a long run's memory stays flat after its first step."""

    def __init__(self, steps: int, n: int, wheel_slots: int) -> None:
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
            # the wheels each package owns, and their commanded and applied voltages [V]
            # (float32: a voltage log to 1e-7 relative; -1 / 0 pads the unused slots)
            "wheel_ids": np.full((steps, n, wheel_slots), -1, dtype=np.int32),
            "commanded_v": np.full((steps, n, wheel_slots), 0.0, dtype=np.float32),
            "applied_v": np.full((steps, n, wheel_slots), 0.0, dtype=np.float32),
        }
        self.steps = steps
        self.diagnostics: dict[str, np.ndarray] = {}

    def record(self, k: int, t: float, true, measured, control: ControlOutput, applied_v: np.ndarray, velocity, diagnostics: dict) -> None:
        a = self.a
        slots = a["wheel_ids"].shape[2]
        owner = control.wheel_owner
        any_owned = np.flatnonzero(owner >= 0)  # ascending: each package's slice below stays ascending
        for i in range(a["wheel_ids"].shape[1]):
            owned = any_owned[owner[any_owned] == i][:slots]
            a["wheel_ids"][k, i, : len(owned)] = owned
            a["commanded_v"][k, i, : len(owned)] = control.wheel_voltages_v[owned]
            a["applied_v"][k, i, : len(owned)] = applied_v[owned]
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


OFF_FLOOR_MARGIN_M = 5.0  # a package this far beyond the tiled floor (margin included) has left the physics
MAX_SPEED_M_S = 50.0  # no conveyor moves a box this fast: a faster one is a numerical blow-up
MAX_VOLTAGE_V = 1e4


def _divergence(plant: Plant, true: np.ndarray, applied_v: np.ndarray | None, scenario: Scenario) -> str | None:
    """None, or why the state is not physical: NaN or inf, a package far off the floor (feed
    slots parked at their parking pose are exempt), a speed or a voltage beyond physical bounds,
    or a MuJoCo warning."""
    if not np.all(np.isfinite(true)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(true), axis=1))[0])
        return f"NaN or inf in the state of package {bad}"
    floor, edge = scenario.floor, scenario.floor.margin_m + OFF_FLOOR_MARGIN_M
    x, y = true[:, 0], true[:, 1]
    off = (x < -edge) | (x > floor.width_m + edge) | (y < -edge) | (y > floor.height_m + edge)
    if np.any(off):
        index = np.arange(len(true))
        park_x = PARK_ORIGIN_XY[0] - PARK_SPACING_M * index
        fed = np.array([p.fed for p in scenario.packages], dtype=bool)
        off &= ~(fed & (np.hypot(x - park_x, y - PARK_ORIGIN_XY[1]) < 1.0))
        if np.any(off):
            i = int(np.flatnonzero(off)[0])
            return f"package {scenario.packages[i].body.name} at ({x[i]:.3g}, {y[i]:.3g}) m is more than {OFF_FLOOR_MARGIN_M:g} m off the floor"
    with np.errstate(over="ignore", invalid="ignore"):
        speed = np.hypot(*np.asarray(plant.package_velocities(), dtype=float).reshape(-1, 2).T)
    if not np.all(speed <= MAX_SPEED_M_S):  # also NaN
        i = int(np.flatnonzero(~(speed <= MAX_SPEED_M_S))[0])
        return f"package {scenario.packages[i].body.name} speed {speed[i]:.3g} m/s beyond {MAX_SPEED_M_S:g} m/s"
    if applied_v is not None:
        cause = _voltage_divergence(applied_v)
        if cause is not None:
            return cause
    return plant.warning_message()


def _voltage_divergence(volts: np.ndarray) -> str | None:
    """None, or why the applied wheel voltages [V] are not physical (NaN, inf, beyond MAX_VOLTAGE_V)."""
    if not np.all(np.isfinite(volts)):
        return "NaN or inf in the wheel voltages"
    if volts.size and np.max(np.abs(volts)) > MAX_VOLTAGE_V:
        return f"wheel voltage {np.max(np.abs(volts)):.3g} V beyond {MAX_VOLTAGE_V:g} V"
    return None


def compute_metrics(result: RunResult, overlap: np.ndarray, plant_warnings: int) -> dict:
    s = result.context.scenario
    sim_time = float(result.t_s[-1]) if len(result.t_s) else 0.0
    packages = []
    sizes = np.array([[p.body.length_m, p.body.width_m] for p in s.packages]).reshape(-1, 2)
    agreement = wheel_agreement(s.floor, result.true_xyyaw, sizes, result.wheel_ids)
    for i, spec in enumerate(s.packages):
        polyline = spec.trajectory.polyline(METRIC_POINTS) if spec.trajectory is not None else None
        m = {"name": spec.body.name, "controller": spec.controller}
        m.update(package_metrics(result.t_s, result.true_xyyaw[:, i, :2], result.reference_xy[:, i], polyline, s.convergence_tolerance_m, s.settle_time_s))
        yaw = np.unwrap(result.true_xyyaw[:, i, 2])
        m["yaw_drift_rad"] = float(np.max(np.abs(yaw - yaw[0])))
        slip = result.diagnostics.get("slip_m_per_s")
        # slip is undefined (NaN) while no wheel is under the package (parked, or off the floor)
        m["max_slip_m_per_s"] = float(np.nanmax(slip[:, i])) if slip is not None and slip.size and np.any(np.isfinite(slip[:, i])) else None
        no_wheels = result.diagnostics.get("wheels_under_count")
        m["time_without_wheels_s"] = (
            float(np.count_nonzero(no_wheels[:-1, i] == 0) * s.control_period_s) if no_wheels is not None and len(no_wheels) > 1 else 0.0
        )
        contacts = result.diagnostics.get("contact_count")
        yaw_target = spec.yaw if spec.controller == "pose" else "hold"
        contact_i = contacts[:, i] if contacts is not None and polyline is not None and not spec.fed else None
        m.update(
            yaw_and_delivery_metrics(result.t_s, result.true_xyyaw[:, i], result.reference_xy[:, i], yaw_target, polyline, m["final_path_error_m"], contact_i)
        )
        m["wheel_agreement"] = agreement[i]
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
        "contested_wheel_agreement": contested_wheel_agreement(s.floor, result.true_xyyaw, result.measured_xyyaw, sizes, result.wheel_ids),
        "packages": packages,
    }
