"""Many runs of one floor at once: ensembles and sweeps.

``run_batch(scenarios)`` returns, for each scenario, the RunResult that ``run_scenario`` would
give it alone, array for array and metric for metric (tests/test_batch.py checks it with ==).
Only the wall-clock figures differ: each member's wall_time_s is its share (1/B) of the batch.

* ``engine="ideal"``: the members are stepped together, one vectorised call per stage and
  control step (omnitwin/engines/ideal_batch.py, controllers.conveyor.BatchConveyorController).
  They must share the floor, package count, control period, physics step and duration; they may
  differ in start poses, seeds, sensing noise, trajectories, faults and parameter sets. No feed.
* ``engine="mujoco"``: each member is an ordinary run with its own MjData, on ``threads`` threads
  (MuJoCo releases the GIL inside mj_step).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from controllers.conveyor import BatchConveyorController, Obstacles
from omnitwin.engines.ideal_batch import BatchIdealPlant
from omnitwin.model.params import ConveyorParams, parameter_set
from omnitwin.scenario.limits import check_run_size, run_log_bytes
from omnitwin.scenario.members import camera_rng
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.batch_log import BatchLog
from omnitwin.sim.drive import Drive, combine_limits
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.pose import uses_pose
from omnitwin.sim.run_log import MAX_SPEED_M_S, MAX_VOLTAGE_V, OFF_FLOOR_MARGIN_M, RunContext, RunResult, StageClock, divergence
from omnitwin.sim.runner import build_controller, run_scenario
from omnitwin.sim.sensing import Camera


def run_batch(
    scenarios: list[Scenario],
    engine: str = "ideal",
    params: list[ConveyorParams] | None = None,
    stage_times_s: dict[str, list[float]] | None = None,
    threads: int = 2,
    stop_requested: Callable[[], bool] | None = None,
) -> list[RunResult]:
    """One RunResult per scenario, each equal to run_scenario's for it (module docstring)."""
    if not scenarios:
        return []
    params = list(params) if params is not None else [parameter_set(s.parameter_set) for s in scenarios]
    if len(params) != len(scenarios):
        raise ValueError(f"{len(params)} parameter sets for {len(scenarios)} scenarios")
    if engine == "mujoco":
        with ThreadPoolExecutor(max_workers=max(1, threads)) as pool:
            return list(pool.map(lambda sp: run_scenario(sp[0], "mujoco", params=sp[1], stop_requested=stop_requested), zip(scenarios, params, strict=True)))
    if engine != "ideal":
        raise ValueError(f"unknown engine {engine!r}; valid: ideal, mujoco")
    _check_batchable(scenarios)
    return _IdealBatch(scenarios, params).run(stage_times_s, stop_requested)


BATCH_LOG_BUDGET_BYTES = 2 * 2**30  # the run logs of one batch together: one run's own limit (MAX_RUN_LOG_BYTES)


def can_batch(scenario: Scenario) -> bool:
    """Whether the ideal batch can step this scenario (with others of the same batch_key):
    packages on the paper's controllers (not your own), no continuous feed."""
    s = scenario
    return bool(s.packages) and s.feed is None and not any(p.fed for p in s.packages) and not uses_pose(s) and s.controller_ref is None


def batch_key(scenario: Scenario) -> tuple:
    """What the members of one batch must share: floor, timing, numbers of packages and obstacles."""
    s = scenario
    return (s.floor, s.control_period_s, s.ideal_step_s, s.duration_s, len(s.packages), len(s.obstacles))


def members_per_batch(scenario: Scenario, wanted: int) -> int:
    """At most `wanted` members of this scenario, and no more than fit BATCH_LOG_BUDGET_BYTES."""
    return max(1, min(wanted, int(BATCH_LOG_BUDGET_BYTES // max(run_log_bytes(scenario), 1.0))))


def _check_batchable(scenarios: list[Scenario]) -> None:
    key = batch_key(scenarios[0])
    names = ("floor", "control period", "ideal step", "duration", "number of packages", "number of obstacles")
    for s in scenarios:
        check_run_size(s)
        for name, mine, first in zip(names, batch_key(s), key, strict=True):
            if mine != first:
                raise ValueError(f"batched runs must share the {name}: {s.name} has {mine!r}, {scenarios[0].name} {first!r}")
        if not can_batch(s):
            raise ValueError(f"{s.name}: a continuous feed, a pose controller or a run without packages is not batched; run it alone")
    if sum(run_log_bytes(s) for s in scenarios) > BATCH_LOG_BUDGET_BYTES:
        raise ValueError(f"{len(scenarios)} run logs exceed the batch's {BATCH_LOG_BUDGET_BYTES / 2**30:g} GiB; batch fewer (members_per_batch)")


class _MemberView:
    """What run_log.divergence asks of a plant, for one member of the batch."""

    def __init__(self, velocities: np.ndarray) -> None:
        self._velocities = velocities

    def package_velocities(self) -> np.ndarray:
        return self._velocities

    def warning_message(self) -> str | None:
        return None


class _IdealBatch:
    def __init__(self, scenarios: list[Scenario], params: list[ConveyorParams]) -> None:
        self.scenarios, self.params = scenarios, params
        s0 = scenarios[0]
        self.period = s0.control_period_s
        self.n_steps = round(s0.duration_s / self.period)
        self.b, self.n = len(scenarios), len(s0.packages)
        faults = [wheel_faults(s) for s in scenarios]
        bodies = [[p.body for p in s.packages] for s in scenarios]
        self.plant = BatchIdealPlant(s0.floor, params, bodies, s0.ideal_step_s, faults)
        singles = [build_controller(s, p) for s, p in zip(scenarios, params, strict=True)]
        self.controller = BatchConveyorController(
            [c.packages for c in singles],
            self.plant.footprints,
            s0.floor.wheel_drive_xy,
            [c.settings for c in singles],
            [Obstacles(c.obstacles_xy, c.obstacle_width_m) for c in singles],
        )
        self.cameras = [Camera(s.sensing, self.period, camera_rng(s.seed, s.member)) for s in scenarios]
        w = s0.floor.n_wheels
        self.drives = [
            Drive(combine_limits(s.limits, p.drive), p.rim_speed_per_volt_m_per_s, self.period, w, f) for s, p, f in zip(scenarios, params, faults, strict=True)
        ]
        self.pass_through = all(d.cut is None and not d.limits.active for d in self.drives)
        self.log = BatchLog(scenarios, self.n_steps + 1)
        self.recorded = np.zeros(self.b, dtype=np.int64)
        self.aborted: list[str | None] = [None] * self.b
        self.running = np.ones(self.b, dtype=bool)

    def _suspects(self, true: np.ndarray, velocities: np.ndarray, applied: np.ndarray | None) -> np.ndarray:
        """Members run_log.divergence might reject (a superset: the exact test then decides)."""
        floor = self.scenarios[0].floor
        edge = floor.margin_m + OFF_FLOOR_MARGIN_M
        x, y = true[..., 0], true[..., 1]
        bad = ~np.all(np.isfinite(true), axis=(1, 2))
        bad |= np.any((x < -edge) | (x > floor.width_m + edge) | (y < -edge) | (y > floor.height_m + edge), axis=1)
        with np.errstate(over="ignore", invalid="ignore"):
            bad |= ~np.all(np.hypot(velocities[..., 0], velocities[..., 1]) <= MAX_SPEED_M_S, axis=1)
            if applied is not None:
                bad |= ~np.all(np.abs(applied) <= MAX_VOLTAGE_V, axis=1)
        return np.flatnonzero(bad & self.running)

    def _check(self, t: float, true: np.ndarray, applied: np.ndarray | None, recorded: int) -> None:
        velocities = self.plant.package_velocities()
        for m in self._suspects(true, velocities, applied):
            cause = divergence(_MemberView(velocities[m]), true[m], None if applied is None else applied[m], self.scenarios[m])
            if cause is not None:
                self._stop(m, f"diverged at t = {t:.3f} s: {cause}", recorded)

    def _stop(self, m: int, message: str | None, recorded: int) -> None:
        self.aborted[m], self.recorded[m], self.running[m] = message, recorded, False
        self.plant.reset_member(m, np.array([p.body.start_xyyaw for p in self.scenarios[m].packages], dtype=float))

    def run(self, stage_times_s: dict[str, list[float]] | None, stop_requested: Callable[[], bool] | None) -> list[RunResult]:
        wall_start = time.perf_counter()
        clock = StageClock(stage_times_s)
        try:
            for k in range(self.n_steps + 1):
                t = k * self.period
                clock.start()
                true = self.plant.package_poses()
                self._check(t, true, None, k)
                if not np.any(self.running):
                    break
                measured = np.stack([cam.measure(t, true[m]) for m, cam in enumerate(self.cameras)])
                clock.lap("sensing")
                control = self.controller.update(t, measured)
                commanded = control.wheel_voltages_v
                applied = commanded if self.pass_through else np.stack([d.apply(commanded[m]) for m, d in enumerate(self.drives)])
                clock.lap("controllers")
                self.log.record(k, t, true, measured, control, applied, self.plant.package_velocities(), self.plant.wheels_under_count, self.running)
                clock.lap("logging")
                self._check(t, true, applied, k + 1)
                if k == self.n_steps or (stop_requested is not None and stop_requested()):
                    for m in np.flatnonzero(self.running):
                        self._stop(m, None if k == self.n_steps else f"interrupted at t = {t:.3f} s", k + 1)
                    break
                self.plant.step(applied, self.period)
                clock.lap("physics")
        finally:
            self.plant.close()
        share = (time.perf_counter() - wall_start) / self.b
        return [self._result(m, share) for m in range(self.b)]

    def _result(self, m: int, wall_time_s: float) -> RunResult:
        s = self.scenarios[m]
        context = RunContext(s, "ideal", self.params[m], s.seed)
        return self.log.result(m, int(self.recorded[m]), context, self.aborted[m], wall_time_s)
