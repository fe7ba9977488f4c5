"""One member's run of a scenario: its plant, camera and recorders (:class:`MemberRun`), and the
plants of both engines. The :class:`omnitwin.sim.runner.Simulation` steps B of them together;
the drive and the log, with a member axis, are the Simulation's."""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.mujoco.window import window_margin_m
from omnitwin.engines.plant import Plant
from omnitwin.model.params import ConveyorParams
from omnitwin.scenario.members import camera_rng
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.drive import combine_limits
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.feed import FeedState
from omnitwin.sim.run_log import (
    Recorder,
    RunContext,
    RunLog,
    RunResult,
    StageClock,
    resident_memory_mb,
    result_from_arrays,
    wheel_slots_per_package,
)
from omnitwin.sim.sensing import make_camera


def make_plant(scenario: Scenario, params: ConveyorParams, options: dict | None = None, faults: WheelFaults | None = None) -> MujocoPlant:
    """The twin's plant for one member, its window's pool sized by the drive's top rim speed
    (window_margin_m). options: layout, use_cache, window_margin_m (benchmark levers). The ideal
    engine's members share one IdealPlant, which :class:`Simulation` builds."""
    faults = wheel_faults(scenario) if faults is None else faults
    bodies = [p.body for p in scenario.packages]
    options = {"window_margin_m": window_margin_m(params, scenario.limits, scenario.control_period_s, scenario.physics_step_s), **(options or {})}
    return MujocoPlant(scenario.floor, params, bodies, list(scenario.obstacles), scenario.physics_step_s, faults=faults, **options)


def ideal_plant(scenarios: Sequence[Scenario], params: Sequence[ConveyorParams]) -> IdealPlant:
    """One IdealPlant for B members of one floor and ideal step."""
    bodies = [[p.body for p in s.packages] for s in scenarios]
    return IdealPlant(scenarios[0].floor, list(params), bodies, scenarios[0].ideal_step_s, [wheel_faults(s) for s in scenarios])


class MemberRun:
    """One member's run: plant, camera and recorders. Sense, then (the Simulation) act, then advance."""

    def __init__(self, scenario: Scenario, engine: str, params: ConveyorParams, recorders: tuple[Recorder, ...], clock: StageClock, plant: Plant):
        self.scenario, self.clock, self.recorders = scenario, clock, recorders
        self.context = RunContext(scenario, engine, params, scenario.seed)
        self.wall_start = time.perf_counter()
        faults = wheel_faults(scenario)
        self.plant = plant
        self.period = scenario.control_period_s
        self.camera = make_camera(scenario, camera_rng(scenario.seed, scenario.member), plant)
        self.limits, self.rim_speed_per_volt, self.faults = combine_limits(scenario.limits, params.drive), params.rim_speed_per_volt_m_per_s, faults
        n = len(scenario.packages)
        # true, measured, velocity, done, recorded, k0 (the Simulation's step at which this run
        # began: Simulation.reset_member), n_steps: its own until shared (share)
        self._state: list = [np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 2)), False, 0, 0, round(scenario.duration_s / self.period)]
        self._shared: tuple[tuple[np.ndarray, ...], int] | None = None
        self.wheel_slots = wheel_slots_per_package(scenario)
        self.feed = FeedState(scenario.feed, first_slot=n - scenario.feed.pool) if scenario.feed is not None else None
        self.memory_mb: list[float] = []
        self.steps_per_minute = round(60.0 / self.period)
        self.aborted: str | None = None
        self.applied_v = np.zeros(scenario.floor.n_wheels)  # its own plant's voltages (a twin run; the ideal engine's shared plant gets them all at once)
        self.sizes_xy = np.array([[p.body.length_m, p.body.width_m] for p in scenario.packages], dtype=float).reshape(n, 2)
        self.trajectories = [p.trajectory for p in scenario.packages]

    def share(self, arrays: tuple[np.ndarray, ...], row: int) -> None:
        """Keep this run's sensed state (true, measured, velocity), whether it is done, how many
        steps it recorded, its first step and its length in row `row` of the Simulation's (B, ...)
        arrays from now on, so that one write senses, counts or screens every member."""
        for value, array in zip(self._state, arrays, strict=True):
            array[row] = value
        self._shared = (arrays, row)

    def _get(self, i: int) -> np.ndarray:
        return self._state[i] if self._shared is None else self._shared[0][i][self._shared[1]]

    def _set(self, i: int, value: np.ndarray) -> None:
        if self._shared is None:
            self._state[i] = value
        else:
            self._shared[0][i][self._shared[1]] = value

    # the sensed state: this step's true poses (n, 3), measured poses (n, 3) and true velocities (n, 2)
    true = property(lambda self: self._get(0), lambda self, value: self._set(0, value))
    measured = property(lambda self: self._get(1), lambda self, value: self._set(1, value))
    velocity = property(lambda self: self._get(2), lambda self, value: self._set(2, value))
    done = property(lambda self: bool(self._get(3)), lambda self, value: self._set(3, value))  # stopped: it ignores actions
    recorded = property(lambda self: int(self._get(4)), lambda self, value: self._set(4, value))  # steps in the log
    k0 = property(lambda self: int(self._get(5)), lambda self, value: self._set(5, value))
    n_steps = property(lambda self: int(self._get(6)))

    def begin(self) -> None:
        for r in self.recorders:
            r.begin(self.context)

    def stop(self, reason: str | None) -> None:
        self.aborted, self.done = reason, True

    def read_state(self, k: int, feed_controller) -> None:
        """Step k's true state (after the feed has placed its packages): the first half of sensing."""
        if self.feed is not None:
            self.feed.update(k * self.period, self.plant.package_poses(), self.plant, feed_controller)
        self.true = self.plant.package_poses()
        self.velocity = np.asarray(self.plant.package_velocities(), dtype=float).reshape(-1, 2)  # the same sensed state

    def advance(self, k: int) -> None:
        try:
            self.plant.step(self.applied_v, self.period)
        except RuntimeError as exc:  # the twin refuses a step it cannot simulate faithfully
            self.stop(f"diverged at t = {k * self.period:.3f} s: {exc}")
        self.clock.lap("physics")

    def sample_memory(self, k: int) -> None:
        """A soak run's resident memory, once a minute of its steps."""
        if self.feed is not None and k % self.steps_per_minute == 0:
            self.memory_mb.append(resident_memory_mb())

    def result(self, log: RunLog, b: int) -> RunResult:
        """This run's RunResult, from its rows (b) of the Simulation's log."""
        if self.feed is not None:
            self.memory_mb.append(resident_memory_mb())
        arrays = log.trimmed(b, self.recorded, self.wheel_slots)
        result = result_from_arrays(self.context, arrays, self.aborted, time.perf_counter() - self.wall_start, self.plant.warning_count())
        if (camera := self.camera.metrics()) is not None:
            result.metrics["camera"] = camera
        if self.feed is not None:  # soak runs: throughput, and resident memory (not deterministic, so only here)
            result.metrics["feed"] = self.feed.metrics(float(result.t_s[-1]))
            after_first_minute = self.memory_mb[1:] if len(self.memory_mb) > 2 else self.memory_mb[-1:]
            result.metrics["memory_mb"] = {"samples_per_minute": self.memory_mb, "growth_after_first_minute": max(after_first_minute) - after_first_minute[0]}
        for r in self.recorders:
            r.end(result)
        return result

    def close(self) -> None:
        if self._shared is not None:  # its row may be the next run's: keep this run's last state
            self._state, self._shared = [self.true.copy(), self.measured.copy(), self.velocity.copy(), self.done, self.recorded, self.k0, self.n_steps], None
        self.plant.close()
        self.camera.close()
        for r in self.recorders:  # a crash still leaves a valid partial recording
            close = getattr(r, "close", None)
            if close is not None:
                close()
