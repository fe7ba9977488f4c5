"""The run loop shared by both engines, with a member axis: :class:`Simulation`.

Each control step: sense (the camera's measured poses), control (any :class:`Controller`: the
scenario's own FSTC with FICA, PID or pose, or yours), act (allocation, drive, log, record), then
the plant integrates one control period at its own physics step. Controllers see only measured
poses. ``run_scenario`` is one member driven by the scenario's own controllers.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from typing import Self

import numpy as np

from controllers.conveyor import ControlOutput, reference_key
from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.plant import Plant
from omnitwin.model.params import ConveyorParams, parameter_set
from omnitwin.scenario.limits import check_run_size
from omnitwin.scenario.members import camera_rng
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.api import Action, Allocation, Controller, ControllerInfo, Observation, PackageCommands, allocate
from omnitwin.sim.drive import Drive, combine_limits
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.feed import FeedState
from omnitwin.sim.laws import ScenarioControllers
from omnitwin.sim.plugins import make_controller
from omnitwin.sim.run_log import (  # noqa: F401  (re-exported: the run's types live in run_log)
    MAX_SPEED_M_S,
    MAX_VOLTAGE_V,
    OFF_FLOOR_MARGIN_M,
    Recorder,
    RunAborted,
    RunContext,
    RunLog,
    RunResult,
    StageClock,
    StepFrame,
    assemble_result,
    compute_metrics,
    divergence,
    resident_memory_mb,
    voltage_divergence,
    wheel_slots_per_package,
)
from omnitwin.sim.sensing import make_camera


def make_plant(scenario: Scenario, params: ConveyorParams, options: dict | None = None, faults: WheelFaults | None = None) -> MujocoPlant:
    """The twin's plant for one member. options: layout, use_cache (benchmark levers). The ideal
    engine's members share one IdealPlant, which :class:`Simulation` builds."""
    faults = wheel_faults(scenario) if faults is None else faults
    bodies = [p.body for p in scenario.packages]
    return MujocoPlant(scenario.floor, params, bodies, list(scenario.obstacles), scenario.physics_step_s, faults=faults, **(options or {}))


def ideal_plant(scenarios: Sequence[Scenario], params: Sequence[ConveyorParams]) -> IdealPlant:
    """One IdealPlant for B members of one floor and ideal step."""
    bodies = [[p.body for p in s.packages] for s in scenarios]
    return IdealPlant(scenarios[0].floor, list(params), bodies, scenarios[0].ideal_step_s, [wheel_faults(s) for s in scenarios])


def control_output(allocation: Allocation, reference_xy: np.ndarray, measured_xyyaw: np.ndarray) -> ControlOutput:
    """The log's view of an action from a controller of your own: no sliding surface, no FICA."""
    n = len(reference_xy)
    command = allocation.command_xy
    return ControlOutput(
        allocation.wheel_voltages_v,
        allocation.wheel_owner,
        reference_xy,
        reference_xy - measured_xyyaw[:, :2],
        np.zeros((n, 2)),
        command,
        command,
        np.ones(n),
        np.zeros(n),
        allocation.wheel_sets,
    )


class MemberRun:
    """One member's run: plant, camera, drive, log and recorders. Sense, then act, then advance."""

    def __init__(self, scenario: Scenario, engine: str, params: ConveyorParams, recorders: tuple[Recorder, ...], clock: StageClock, plant: Plant):
        self.scenario, self.clock, self.recorders = scenario, clock, recorders
        self.context = RunContext(scenario, engine, params, scenario.seed)
        self.wall_start = time.perf_counter()
        faults = wheel_faults(scenario)
        self.plant = plant
        self.period = scenario.control_period_s
        self.camera = make_camera(scenario, camera_rng(scenario.seed, scenario.member), plant)
        self.drive = Drive(combine_limits(scenario.limits, params.drive), params.rim_speed_per_volt_m_per_s, self.period, scenario.floor.n_wheels, faults)
        n = len(scenario.packages)
        self.n_steps = round(scenario.duration_s / self.period)
        self.log = RunLog(self.n_steps + 1, n, wheel_slots_per_package(scenario))
        self.feed = FeedState(scenario.feed, first_slot=n - scenario.feed.pool) if scenario.feed is not None else None
        self.memory_mb: list[float] = []
        self.steps_per_minute = round(60.0 / self.period)
        self.recorded = 0
        self.aborted: str | None = None
        self.done = False
        self.true = self.measured = np.zeros((n, 3))
        self.velocity = np.zeros((n, 2))
        self.applied_v = np.zeros(scenario.floor.n_wheels)
        self.sizes_xy = np.array([[p.body.length_m, p.body.width_m] for p in scenario.packages], dtype=float).reshape(n, 2)
        self.trajectories = [p.trajectory for p in scenario.packages]

    def begin(self) -> None:
        for r in self.recorders:
            r.begin(self.context)

    def stop(self, reason: str | None) -> None:
        self.aborted, self.done = reason, True

    def sense(self, k: int, feed_controller) -> None:
        """Step k's true and measured poses; stops the member if the state is not physical."""
        t = k * self.period
        self.clock.start()
        if self.feed is not None:
            self.feed.update(t, self.plant.package_poses(), self.plant, feed_controller)
        self.true = self.plant.package_poses()
        self.velocity = np.asarray(self.plant.package_velocities(), dtype=float).reshape(-1, 2)  # the same sensed state
        cause = divergence(self.plant, self.true, None, self.scenario)
        if cause is not None:  # before the controllers see it
            self.stop(f"diverged at t = {t:.3f} s: {cause}")
            return
        self.measured = self.camera.measure(t, self.true)
        self.clock.lap("sensing")

    def reference(self, t_s: float, cache: dict[object, tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
        """(n, 2) B(t) [m] and B'(t) [m/s]; a package without a trajectory: its measured position, 0.
        cache: this step's values by trajectory, shared by the members (equal curves are evaluated once)."""
        xy, v = self.measured[:, :2].copy(), np.zeros((len(self.measured), 2))
        for i, tr in enumerate(self.trajectories):
            if tr is not None:
                key = reference_key(tr)
                found = cache.get(key)
                if found is None:
                    found = cache[key] = (tr.position(t_s), tr.velocity(t_s))
                xy[i], v[i] = found
        return xy, v

    def act(self, k: int, control: ControlOutput, stop_requested: bool) -> None:
        """Drive, log and record step k's control; then stop at the end, on request or on a bad voltage."""
        t = k * self.period
        self.applied_v = self.drive.apply(control.wheel_voltages_v)
        self.clock.lap("controllers")
        plant = self.plant
        currents, speeds = plant.wheel_currents_a(), plant.wheel_speeds_rad_s()
        frame = StepFrame(k, t, self.true, self.measured, control, self.applied_v, currents, speeds, plant.diagnostics(), self.camera.frame_taken)
        self.log.record(k, t, self.true, self.measured, control, self.applied_v, plant.package_velocities(), frame.diagnostics)
        self.recorded = k + 1
        self.clock.lap("logging")
        for r in self.recorders:
            r.log_step(frame)
        self.clock.lap("recording")
        if self.feed is not None and k % self.steps_per_minute == 0:
            self.memory_mb.append(resident_memory_mb())
        # the state and the plant's warnings passed at sensing and have not changed since: the voltages remain
        cause = voltage_divergence(self.applied_v)
        if cause is not None:
            self.stop(f"diverged at t = {t:.3f} s: {cause}")
        elif k == self.n_steps:
            self.stop(None)
        elif stop_requested:
            self.stop(f"interrupted at t = {t:.3f} s")

    def advance(self, k: int) -> None:
        try:
            self.plant.step(self.applied_v, self.period)
        except RuntimeError as exc:  # the twin refuses a step it cannot simulate faithfully
            self.stop(f"diverged at t = {k * self.period:.3f} s: {exc}")
        self.clock.lap("physics")

    def result(self) -> RunResult:
        if self.feed is not None:
            self.memory_mb.append(resident_memory_mb())
        result = assemble_result(self.context, self.log, self.recorded, self.aborted, self.wall_start, self.plant.warning_count())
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
        self.plant.close()
        self.camera.close()
        for r in self.recorders:  # a crash still leaves a valid partial recording
            close = getattr(r, "close", None)
            if close is not None:
                close()


class Simulation:
    """B members of one scenario on one engine, stepped together by a controller of your own.

    ``Simulation(scenarios, engine, params)``: one scenario per member (``omnitwin.Simulation``
    takes a scenario file and a member count and builds them). ``reset() -> Observation`` opens
    the plants and senses step 0; ``step(action) -> Observation`` applies one action (a
    :class:`PackageCommands` or :class:`WheelVoltages` for all B members), integrates one control
    period and senses the next step; ``metrics()`` gives one metrics dict per member, the same as
    ``metrics.json``; ``close()`` releases the engines. It is a context manager.

    On the ideal engine the B members are one IdealPlant, stepped in one vectorised call per control
    period; on the twin, B > 1 members step in ``threads`` threads (``mj_step`` releases the GIL).
    Members stop on their own (the duration, a non-physical state); a stopped member ignores
    further actions and ``obs.done[b]`` is true.
    """

    def __init__(
        self,
        scenarios: Sequence[Scenario],
        engine: str = "mujoco",
        params: Sequence[ConveyorParams] | None = None,
        *,
        recorders: Callable[[int], tuple[Recorder, ...]] | None = None,
        threads: int = 1,
        stage_times_s: dict[str, list[float]] | None = None,
        plant_options: dict | None = None,
    ) -> None:
        if not scenarios:
            raise ValueError("a Simulation needs at least one member")
        self.scenarios = list(scenarios)
        self.engine = engine
        params = list(params) if params is not None else [parameter_set(s.parameter_set) for s in self.scenarios]
        # the scenario's [twin] contact wins over the parameter set's
        self.params = [p if p.contact == s.twin_contact else replace(p, contact=s.twin_contact) for s, p in zip(self.scenarios, params, strict=True)]
        first = self.scenarios[0]
        for s in self.scenarios[1:]:
            if (s.floor, s.control_period_s, len(s.packages)) != (first.floor, first.control_period_s, len(first.packages)):
                raise ValueError(f"members must share the floor, control period and packages: {s.name} differs from {first.name}")
            if engine == "ideal" and s.ideal_step_s != first.ideal_step_s:
                raise ValueError(f"members on the ideal engine share one physics step: {s.name} has {s.ideal_step_s} s, {first.name} {first.ideal_step_s} s")
        self._recorders = recorders or (lambda b: ())
        self.threads, self.stage_times_s, self.plant_options = max(1, threads), stage_times_s, plant_options
        self.runs: list[MemberRun] = []
        self.results: list[RunResult | None] = []
        self.k = 0
        self.stop_requested: Callable[[], bool] | None = None
        self.feed_controllers: Sequence | None = None  # the scenario's own controllers, which a feed assigns packages to
        self.outputs: Sequence[ControlOutput | None] | None = None  # their outputs, logged instead of an allocation's
        self._pool: ThreadPoolExecutor | None = None  # the twin's members step in it (mj_step releases the GIL)
        self._shared: IdealPlant | None = None  # the ideal engine's one plant for every member
        self._parked: list[bool] = []  # the shared IdealPlant's stopped members, parked once
        self._references: tuple[int, list[tuple[np.ndarray, np.ndarray]]] = (-1, [])  # (step, each member's B(t), B'(t)) of the last observation
        self.inspect_plant: Callable[[Plant], None] | None = None  # sees each plant once, before it is closed (benchmarks)
        p0 = self.params[0]
        self.info = ControllerInfo(
            first.floor,
            tuple(p.body.name for p in first.packages),
            np.array([[p.body.length_m, p.body.width_m] for p in first.packages], dtype=float).reshape(-1, 2),
            np.array([p.body.mass_kg for p in first.packages], dtype=float),
            first.control_period_s,
            combine_limits(first.limits, p0.drive),
            p0,
            len(self.scenarios),
            p0.rim_speed_per_volt_m_per_s,
        )

    @property
    def members(self) -> int:
        return len(self.scenarios)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def reset(self) -> Observation:
        """Open every member's engine afresh and sense step 0."""
        self.close()
        clock = StageClock(self.stage_times_s)
        pairs = zip(self.scenarios, self.params, strict=True)
        for s in self.scenarios:
            check_run_size(s)  # before any engine is opened: a --duration override may have grown it
        plants: list[Plant]
        if self.engine == "ideal":  # one IdealPlant steps every member
            self._shared = ideal_plant(self.scenarios, self.params)
            plants = [self._shared.member(b) for b in range(self.members)]
        elif self.engine == "mujoco":
            plants = [make_plant(s, p, self.plant_options) for s, p in zip(self.scenarios, self.params, strict=True)]
        else:
            raise ValueError(f"unknown engine {self.engine!r}; valid: ideal, mujoco")
        runs: list[MemberRun] = []
        try:
            for b, (s, p) in enumerate(pairs):
                runs.append(MemberRun(s, self.engine, p, self._recorders(b), clock, plants[b]))
        except BaseException:  # a camera that cannot open (say): close what was opened, then fail
            for run in runs:
                run.close()
            for plant in plants[len(runs) :]:
                plant.close()
            self.close()
            raise
        self.runs = runs
        self._parked = [False] * self.members
        self.results = [None] * self.members
        self.k = 0
        if self.threads > 1 and self.members > 1:  # one pool for the whole run, not one per step
            self._pool = ThreadPoolExecutor(max_workers=self.threads)
        for b, run in enumerate(self.runs):
            run.begin()
            run.sense(0, self._feed_controller(b))
        return self.observation()

    def _feed_controller(self, b: int):
        if self.runs[b].feed is None:
            return None
        if self.feed_controllers is None:
            raise ValueError(f"{self.scenarios[b].name}: a continuous feed hands its packages to the scenario's own controllers; run it with them")
        return self.feed_controllers[b]

    def observation(self) -> Observation:
        t = self.k * self.info.control_period_s
        cache: dict[object, tuple[np.ndarray, np.ndarray]] = {}
        refs = [run.reference(t, cache) for run in self.runs]
        self._references = (self.k, refs)
        return Observation(
            t,
            np.stack([run.measured for run in self.runs]),
            np.stack([r[0] for r in refs]),
            np.stack([r[1] for r in refs]),
            self.info.package_names,
            np.array([run.done for run in self.runs], dtype=bool),
            self.info.floor,
        )

    def step(self, action: Action) -> Observation:
        """Apply action to every running member, integrate one control period, sense the next step."""
        if not self.runs:
            raise RuntimeError("call reset() before step()")
        running = [b for b, run in enumerate(self.runs) if not run.done]
        if not running:
            return self.observation()
        measured = np.stack([run.measured for run in self.runs])
        allocations = allocate(action, self.members, measured, self.info.floor, self.info.package_sizes_m) if self.outputs is None else None
        stop = self.stop_requested is not None and self.stop_requested()
        t = self.k * self.info.control_period_s
        for b in running:
            run = self.runs[b]
            out = self.outputs[b] if self.outputs is not None else None
            if out is None:
                assert allocations is not None
                out = control_output(allocations[b], self._reference(b, t), run.measured)
            run.act(self.k, out, stop)
        advancing = [self.runs[b] for b in running if not self.runs[b].done]
        if self._shared is not None:
            self._advance_ideal(running)
        elif self._pool is not None and len(advancing) > 1:
            list(self._pool.map(lambda run: run.advance(self.k), advancing))
        else:
            for run in advancing:
                run.advance(self.k)
        self.k += 1
        for b in running:
            if not self.runs[b].done:
                self.runs[b].sense(self.k, self._feed_controller(b))
        return self.observation()

    def _reference(self, b: int, t: float) -> np.ndarray:
        """Member b's B(t) at this step: the last observation's, unless the run has moved on since."""
        k, refs = self._references
        return refs[b][0] if k == self.k else self.runs[b].reference(t, {})[0]

    def _advance_ideal(self, running: list[int]) -> None:
        """One call steps every member of the shared IdealPlant. A member that stopped (at its end, on
        request, or diverged when sensed or acted) is parked once at its start, at rest: a
        non-physical state is not stepped on; its last sensed state stays in its MemberRun."""
        plant = self._shared
        assert plant is not None
        volts = np.zeros((self.members, self.info.floor.n_wheels))
        for b, run in enumerate(self.runs):
            if run.done and not self._parked[b]:
                plant.reset_member(b, plant.starts[b])
                self._parked[b] = True
            elif not run.done:
                volts[b] = run.applied_v
        if not all(self._parked):
            plant.step(volts, self.info.control_period_s)
        self.runs[running[0]].clock.lap("physics")

    def finished(self) -> bool:
        return bool(self.runs) and all(run.done for run in self.runs)

    def run_results(self) -> list[RunResult]:
        """Each member's RunResult (arrays and metrics); members still running are cut at this step.
        A cut member's last row is the state it was last sensed in (the one the caller's last
        observation, reward or episode end saw), logged with a zero command and its run stopped
        as interrupted: the state after the last step is never dropped."""
        cut = [b for b, run in enumerate(self.runs) if self.results[b] is None and not run.done and run.recorded == self.k]
        if cut:
            n = len(self.info.package_names)
            measured = np.stack([run.measured for run in self.runs])
            hold = allocate(PackageCommands(np.zeros((self.members, n, 2))), self.members, measured, self.info.floor, self.info.package_sizes_m)
            t = self.k * self.info.control_period_s
            for b in cut:
                self.runs[b].act(self.k, control_output(hold[b], self._reference(b, t), self.runs[b].measured), True)
        for b, run in enumerate(self.runs):
            if self.results[b] is None:
                if not run.done:
                    run.stop(f"interrupted at t = {max(run.recorded - 1, 0) * run.period:.3f} s")
                self.results[b] = run.result()
        return [r for r in self.results if r is not None]

    def metrics(self) -> list[dict]:
        """One metrics dict per member, as metrics.json holds it (after at least one step)."""
        if not self.runs and not any(self.results):
            raise RuntimeError("call reset() and step() before metrics()")
        if any(run.recorded == 0 for run in self.runs):
            raise RuntimeError("metrics() needs at least one step() after reset()")
        return [r.metrics for r in self.run_results()]

    def true_poses(self) -> np.ndarray:
        """(B, n, 3) true poses [m, m, rad] at this step: for rewards and metrics, never for a controller."""
        return np.stack([run.true for run in self.runs])

    def true_velocities(self) -> np.ndarray:
        """(B, n, 2) true planar velocities [m/s] at this step (sensed with :meth:`true_poses`; a stopped
        member keeps its last): for rewards and metrics, never for a controller."""
        return np.stack([run.velocity for run in self.runs])

    def close(self) -> None:
        for run in self.runs:
            if self.inspect_plant is not None:
                self.inspect_plant(run.plant)
            run.close()
        self.runs = []
        if self._shared is not None:
            self._shared.close()
            self._shared = None
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def run(self, controller: Controller, progress: Callable[[float, float], None] | None = None) -> list[RunResult]:
        """Reset, drive every member with controller to its end, and return the RunResults."""
        shipped = controller if isinstance(controller, ScenarioControllers) else None
        controller.reset(self.info)
        if shipped is not None:
            self.feed_controllers, self.outputs = shipped.members, shipped.outputs
        try:
            obs = self.reset()
            while not self.finished():
                obs = self.step(controller(obs))
                if progress is not None:
                    progress(obs.time_s, self.scenarios[0].duration_s)
            return self.run_results()
        finally:
            self.close()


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
    controller: Controller | None = None,
) -> RunResult:
    """One member of a scenario on one engine, driven by controller (default: the scenario's own
    laws, or the one ``scenario.controller_ref`` names). stage_times_s, if given, collects per-control-step wall times [s] of each stage (sensing,
    controllers, logging, recording, physics) for benchmarks; inspect_plant, if given, sees the
    plant once after the run, before it is closed (benchmarks read MuJoCo's stage timers there)."""
    params = params or parameter_set(scenario.parameter_set)
    sim = Simulation([scenario], engine, [params], recorders=lambda b: recorders, stage_times_s=stage_times_s, plant_options=plant_options)
    sim.stop_requested, sim.inspect_plant = stop_requested, inspect_plant
    if controller is None:
        controller = make_controller(scenario.controller_ref) if scenario.controller_ref else ScenarioControllers([scenario], [params])
    return sim.run(controller, progress)[0]
