"""The run loop shared by both engines, with a member axis: :class:`Simulation`.

Each control step: sense (the camera's measured poses), control (any :class:`Controller`: the
scenario's own FSTC with FICA, PID or pose, or yours), act (allocation, drive, log, record), then
the plant integrates one control period at its own physics step. Controllers see only measured
poses. ``run_scenario`` is one member driven by the scenario's own controllers.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from typing import Self

import numpy as np

from controllers.conveyor import ControlOutput
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.plant import Plant
from omnitwin.model.params import ConveyorParams, parameter_set
from omnitwin.model.trajectory import BezierTrajectory, Curves
from omnitwin.scenario.limits import check_run_size
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.api import Action, ActionError, Controller, ControllerInfo, Observation, PackageCommands, allocate
from omnitwin.sim.drive import Drive, combine_limits
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.laws import ScenarioControllers
from omnitwin.sim.member import MemberRun, ideal_plant, make_plant
from omnitwin.sim.plugins import NamedController, make_controller
from omnitwin.sim.run_log import Recorder, RunContext, RunLog, RunResult, StageClock, StepControls, StepFrame  # noqa: F401  (RunContext, StepFrame: re-exported)
from omnitwin.sim.stages import act, allocated, sense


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
    further actions and ``obs.done[b]`` is true. ``end_member(b)`` stops one member now and
    ``reset_member(b, scenario)`` starts it afresh with its own clock while the others run on (an
    environment's autoreset); ``obs.member_time_s`` holds each member's own time.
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
            self._check_member(s)
        self._recorders = recorders or (lambda b: ())
        self.threads, self.stage_times_s, self.plant_options = max(1, threads), stage_times_s, plant_options
        self.runs: list[MemberRun] = []
        self.drive: Drive  # the members' drives and log, with a member axis (reset)
        self.log: RunLog
        n = len(first.packages)  # each run's last sensed state (reset): true and measured poses (B, n, 3), velocities (B, n, 2)
        self._true, self._measured, self._velocity = np.zeros((0, n, 3)), np.zeros((0, n, 3)), np.zeros((0, n, 2))
        self.results: list[RunResult | None] = []
        self.k = 0
        self.stop_requested: Callable[[], bool] | None = None
        self.feed_controllers: Sequence | None = None  # the scenario's own controllers, which a feed assigns packages to
        self.outputs: Sequence[ControlOutput | None] | None = None  # their outputs, logged instead of an allocation's
        self._pool: ThreadPoolExecutor | None = None  # the twin's members step in it (mj_step releases the GIL)
        self._shared: IdealPlant | None = None  # the ideal engine's one plant for every member
        self._parked = np.zeros(0, dtype=bool)  # the shared IdealPlant's stopped members, parked once
        self._done, self._recorded, self._k0, self._n_steps = np.zeros(0, dtype=bool), *(np.zeros(0, dtype=np.int64) for _ in range(3))
        self._references: tuple[int, np.ndarray, np.ndarray] = (-1, np.zeros(0), np.zeros(0))  # (step, (B, n, 2) B(t), B'(t)) of the last observation
        self._curves: Curves | None = None  # every member's Bezier trajectories, one row per (member, package) that has one
        self._other_refs: list[tuple[int, int]] = []  # (member, package) of any other reference
        self._curve_rows = (np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))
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

    def _check_member(self, s: Scenario) -> None:
        first = self.scenarios[0]
        if (s.floor, s.control_period_s, len(s.packages)) != (first.floor, first.control_period_s, len(first.packages)):
            raise ValueError(f"members must share the floor, control period and packages: {s.name} differs from {first.name}")
        if self.engine == "ideal" and s.ideal_step_s != first.ideal_step_s:
            raise ValueError(f"members on the ideal engine share one physics step: {s.name} has {s.ideal_step_s} s, {first.name} {first.ideal_step_s} s")

    @property
    def members(self) -> int:
        return len(self.scenarios)

    def _times(self) -> np.ndarray:
        """(B,) each member's own time at this step [s]."""
        return (self.k - self._k0) * self.info.control_period_s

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
        self.drive = Drive(runs[0].limits, runs[0].rim_speed_per_volt, self.info.control_period_s, self.info.floor.n_wheels, members=self.members)
        for b, run in enumerate(runs):
            self.drive.set_member(b, run.limits, run.rim_speed_per_volt, run.faults)
        self.log = RunLog(self.members, max(run.n_steps + 1 for run in runs), len(self.info.package_names), max(run.wheel_slots for run in runs))
        self._parked = np.zeros(self.members, dtype=bool)
        self.results = [None] * self.members
        n = len(self.info.package_names)
        self._true, self._measured, self._velocity = np.zeros((self.members, n, 3)), np.zeros((self.members, n, 3)), np.zeros((self.members, n, 2))
        self._done, self._recorded, self._k0, self._n_steps = np.zeros(self.members, dtype=bool), *(np.zeros(self.members, dtype=np.int64) for _ in range(3))
        self._member_arrays = (self._true, self._measured, self._velocity, self._done, self._recorded, self._k0, self._n_steps)  # MemberRun.share
        for b, run in enumerate(runs):
            run.share(self._member_arrays, b)
        self.k = 0
        if self.threads > 1 and self.members > 1:  # one pool for the whole run, not one per step
            self._pool = ThreadPoolExecutor(max_workers=self.threads)
        self._curves_from_runs()
        for run in self.runs:
            run.begin()
        self._sense(list(range(self.members)))
        return self.observation()

    def _sense(self, members: list[int]) -> None:
        """The given members' state at this step, one divergence screen for all of them (a member
        whose state is not physical stops before any controller sees it), then their cameras."""
        runs = [self.runs[b] for b in members]
        if not runs:
            return
        runs[0].clock.start()
        feeds = [self._feed_controller(b) for b in members] if any(run.feed is not None for run in runs) else None
        rows = np.array(members, dtype=np.int64)
        sense(runs, rows, self.k - self._k0[rows], self._shared, feeds, (self._true, self._measured, self._velocity))
        runs[0].clock.lap("sensing", len(runs))

    def _feed_controller(self, b: int):
        if self.runs[b].feed is None:
            return None
        if self.feed_controllers is None:
            raise ValueError(f"{self.scenarios[b].name}: a continuous feed hands its packages to the scenario's own controllers; run it with them")
        return self.feed_controllers[b]

    def observation(self) -> Observation:
        t = self.k * self.info.control_period_s
        times = self._times()
        measured = self._measured.copy()
        xy, v = self._evaluate_references(measured, times)
        self._references = (self.k, xy, v)
        done = self._done.copy()
        for a in (measured, xy, v, done, times):  # a controller reads them: writing to one (the logged reference) would change its own score
            a.flags.writeable = False
        return Observation(t, measured, xy, v, self.info.package_names, done, self.info.floor, times)

    def step(self, action: Action) -> Observation:
        """Apply action to every running member, integrate one control period, sense the next step."""
        if not self.runs:
            raise RuntimeError("call reset() before step()")
        running = np.flatnonzero(~self._done).tolist()
        if not running:
            return self.observation()
        measured = self._measured
        stop = self.stop_requested is not None and self.stop_requested()
        if self.outputs is None:
            rows = None if len(running) == self.members else np.array(running, dtype=np.int64)
            allocation = allocate(action, self.members, measured, self.info.floor, self.info.package_sizes_m, rows)
            reference = self.references()[0]
            controls = allocated(allocation, reference if rows is None else reference[rows], measured if rows is None else measured[rows])
        else:  # the scenario's own controllers: each running member's output
            outputs = [out for b in running if (out := self.outputs[b]) is not None]
            if len(outputs) != len(running):
                raise RuntimeError("the scenario's controllers gave a running member no output")
            controls = StepControls.stack(outputs)
        applied = self._act(running, controls, stop)
        on = np.array(running, dtype=np.int64)
        on = on[~self._done[on]].tolist()  # the members still running after acting
        if self._shared is not None:
            self._advance_ideal(running, applied, controls.support if applied is controls.wheel_voltages_v else None)
        elif self._pool is not None and len(on) > 1:
            list(self._pool.map(lambda run: run.advance(self.k - run.k0), [self.runs[b] for b in on]))
        else:
            for b in on:
                self.runs[b].advance(self.k - self.runs[b].k0)
        self.k += 1
        self._sense(on)
        return self.observation()

    def _curves_from_runs(self) -> None:
        """One Curves over every member's Bezier trajectories (rows: (member, package) with one);
        any other reference (an object with position(t) and velocity(t)) is evaluated on its own."""
        rows = [(b, i, tr) for b, run in enumerate(self.runs) for i, tr in enumerate(run.trajectories) if isinstance(tr, BezierTrajectory)]
        self._curve_rows = (np.array([r[0] for r in rows], dtype=np.int64), np.array([r[1] for r in rows], dtype=np.int64))
        self._curves = Curves([r[2] for r in rows]) if rows else None
        others = [(b, i, tr) for b, run in enumerate(self.runs) for i, tr in enumerate(run.trajectories) if tr is not None]
        self._other_refs = [(b, i) for b, i, tr in others if not isinstance(tr, BezierTrajectory)]

    def _evaluate_references(self, measured: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, n, 2) B(t) [m] and B'(t) [m/s] at each member's time; a package without a trajectory:
        its measured position and 0. One evaluation for all members (rows elementwise)."""
        xy, v = measured[..., :2].copy(), np.zeros(measured[..., :2].shape)
        if self._curves is not None:
            b, i = self._curve_rows
            t = times[b]
            xy[b, i], v[b, i] = self._curves.position(t), self._curves.velocity(t)
        for m, j in self._other_refs:
            ref = self.runs[m].trajectories[j]
            assert ref is not None
            xy[m, j], v[m, j] = ref.position(float(times[m])), ref.velocity(float(times[m]))
        return xy, v

    def references(self) -> tuple[np.ndarray, np.ndarray]:
        """(B, n, 2) B(t) [m] and B'(t) [m/s] at this step: the last observation's, unless the run
        has moved on since."""
        if self._references[0] != self.k:
            self._references = (self.k, *self._evaluate_references(self._measured, self._times()))
        return self._references[1], self._references[2]

    def _act(self, members: list[int], controls: StepControls, stop_requested: bool) -> np.ndarray:
        """The act stage of the given members (omnitwin/sim/stages.py): their applied voltages."""
        runs = [self.runs[b] for b in members]
        rows = np.array(members, dtype=np.int64)
        k = self.k - self._k0[rows]
        sensed = (self._true[rows], self._measured[rows], self._velocity[rows])
        return act(runs, rows, k, controls, self.drive, self.log, sensed, self._shared, stop_requested, (self._recorded, self._n_steps))

    def _advance_ideal(self, running: list[int], applied: np.ndarray, support: tuple[np.ndarray, np.ndarray] | None) -> None:
        """One call steps every member of the shared IdealPlant (running: the members acted on,
        applied: their voltages, support: the (row, wheel) pairs outside which they are 0 V, if
        known). A member that stopped (at its end, on request, or diverged when sensed or acted)
        is parked once at its start, at rest, and gets 0 V: a non-physical state is not stepped
        on; its last sensed state stays in its MemberRun."""
        plant = self._shared
        assert plant is not None
        for b in np.flatnonzero(self._done & ~self._parked).tolist():
            plant.reset_member(b, plant.starts[b])
        self._parked |= self._done
        rows = np.array(running, dtype=np.int64)
        rows[self._done[rows]] = -1  # a row that stopped gets 0 V
        if not self._parked.all():
            plant.step(applied, self.info.control_period_s, None if len(running) == self.members and rows.min() >= 0 else rows, support)
        self.runs[running[0]].clock.lap("physics")

    def at_end(self) -> np.ndarray:
        """(B,) true where a member's run is over: stopped, or at its duration (this step's state is
        its last; a further step would only log it). An environment's episode ends here."""
        return self._done | (self.k - self._k0 >= self._n_steps)

    def finished(self) -> bool:
        return bool(self.runs) and bool(self._done.all())

    def run_results(self) -> list[RunResult]:
        """Each member's RunResult (arrays and metrics); members still running are cut at this step.
        A cut member's last row is the state it was last sensed in (the one the caller's last
        observation, reward or episode end saw), logged with a zero command and its run stopped
        as interrupted: the state after the last step is never dropped."""
        self._end(list(range(len(self.runs))))
        return [r for r in self.results if r is not None]

    def _end(self, members: list[int]) -> None:
        """Cut and stop the given members that have no result yet (run_results' docstring), and store their results."""
        members = [b for b in members if self.results[b] is None]
        cut = [b for b in members if not self.runs[b].done and self.runs[b].recorded == self.k - self.runs[b].k0]
        if cut:
            n = len(self.info.package_names)
            measured = self._measured[cut]
            hold = allocate(PackageCommands(np.zeros((len(cut), n, 2))), len(cut), measured, self.info.floor, self.info.package_sizes_m)
            self._act(cut, allocated(hold, self.references()[0][cut], measured), True)
        for b in members:
            run = self.runs[b]
            if not run.done:
                run.stop(f"interrupted at t = {max(run.recorded - 1, 0) * run.period:.3f} s")
            self.results[b] = run.result(self.log, b)

    def _member_index(self, b: int, what: str) -> int:
        """b as a member index, checked (before anything is changed)."""
        if not self.runs:
            raise RuntimeError(f"call reset() before {what}()")
        if isinstance(b, bool) or not isinstance(b, int | np.integer) or not 0 <= b < len(self.runs):
            raise IndexError(f"{what}: member {b!r} is not one of 0..{len(self.runs) - 1}")
        return int(b)

    def end_member(self, b: int) -> RunResult:
        """End member b's run at this step, as run_results() cuts it, and return its RunResult;
        the member then ignores actions (``obs.done[b]``) until :meth:`reset_member`."""
        b = self._member_index(b, "end_member")
        self._end([b])
        result = self.results[b]
        assert result is not None
        return result

    def hold_member(self, b: int) -> None:
        """Stop member b at this step without ending its run's log (its result, if wanted, comes
        from :meth:`end_member` before this): it ignores actions until :meth:`reset_member`."""
        run = self.runs[self._member_index(b, "hold_member")]
        if not run.done:
            run.stop(f"interrupted at t = {max(run.recorded - 1, 0) * run.period:.3f} s")

    def check_restart(self, s: Scenario) -> None:
        """Raise (before anything is changed) if a member cannot restart with scenario s now."""
        if not self.runs:
            raise RuntimeError("call reset() before reset_member()")
        if self.outputs is not None:
            raise RuntimeError("the scenario's own controllers have no per-member restart: reset_member needs a controller of your own")
        self._check_member(s)
        sizes = np.array([[p.body.length_m, p.body.width_m] for p in s.packages], dtype=float).reshape(-1, 2)
        if not np.array_equal(sizes, self.info.package_sizes_m):
            raise ValueError(f"members must share their package sizes: {s.name} differs from {self.scenarios[0].name}")
        check_run_size(s)

    def reset_member(
        self, b: int, scenario: Scenario | None = None, recorders: tuple[Recorder, ...] | None = None, params: ConveyorParams | None = None
    ) -> None:
        """Start member b afresh at this step (an environment's next episode) with scenario (default
        its own), recorders (default the Simulation's for b) and params (default: the member's own
        while the parameter set's name is unchanged, else the new scenario's set), while the other
        members run on: its engine state, camera, drive, log and clock restart, as :meth:`reset`
        starts a member, and step 0 is sensed now. Its previous run is ended first
        (:meth:`end_member`) if it has recorders (their summary) and dropped otherwise. The new
        scenario must fit the others' (floor, control period, package count and sizes). A
        controller that keeps per-member state must restart member b's too (it sees
        ``obs.member_time_s``); the scenario's own controllers cannot, so a Simulation they drive
        refuses restarts."""
        b = self._member_index(b, "reset_member")
        s = self.scenarios[b] if scenario is None else scenario
        self.check_restart(s)
        old = self.runs[b]
        if self.results[b] is None and old.recorders:
            self._end([b])
        if params is None:
            params = self.params[b] if s.parameter_set == self.scenarios[b].parameter_set else parameter_set(s.parameter_set)
        params = params if params.contact == s.twin_contact else replace(params, contact=s.twin_contact)
        self.hold_member(b)  # until the new run exists: a failure below leaves member b stopped, not half-built
        plant: Plant
        if self._shared is not None:
            self._shared.restart_member(b, params, [p.body for p in s.packages], wheel_faults(s))
            plant = self._shared.member(b)
        else:
            plant = make_plant(s, params, self.plant_options)
        try:
            run = MemberRun(s, self.engine, params, self._recorders(b) if recorders is None else recorders, old.clock, plant)
        except BaseException:
            if self._shared is None:
                plant.close()
            raise
        if self.inspect_plant is not None:
            self.inspect_plant(old.plant)
        old.close()
        run.share(self._member_arrays, b)
        run.k0 = self.k
        self.drive.set_member(b, run.limits, run.rim_speed_per_volt, run.faults)
        self.log.fit(run.n_steps + 1, run.wheel_slots)
        self.runs[b], self.scenarios[b], self.params[b] = run, s, params
        self._parked[b], self.results[b] = False, None

        def kinds(r: MemberRun) -> list[str]:
            return ["bezier" if isinstance(tr, BezierTrajectory) else "none" if tr is None else "other" for tr in r.trajectories]

        if self._curves is not None and kinds(old) == kinds(run):  # member b's rows keep their places
            self._curves.set(int(np.searchsorted(self._curve_rows[0], b)), [tr for tr in run.trajectories if isinstance(tr, BezierTrajectory)])
        else:
            self._curves_from_runs()
        run.begin()
        self._sense([b])
        if self._references[0] == self.k:  # the last observation's references, with member b's new run
            self._references = (self.k, *self._evaluate_references(self._measured, self._times()))

    def metrics(self) -> list[dict]:
        """One metrics dict per member, as metrics.json holds it (after at least one step)."""
        if not self.runs and not any(self.results):
            raise RuntimeError("call reset() and step() before metrics()")
        if any(run.recorded == 0 for run in self.runs):
            raise RuntimeError("metrics() needs at least one step() after reset()")
        return [r.metrics for r in self.run_results()]

    def true_poses(self) -> np.ndarray:
        """(B, n, 3) true poses [m, m, rad] at this step: for rewards and metrics, never for a controller."""
        if not self.runs:
            raise RuntimeError("call reset() before true_poses()")
        return self._true.copy()

    def true_velocities(self) -> np.ndarray:
        """(B, n, 2) true planar velocities [m/s] at this step (sensed with :meth:`true_poses`; a stopped
        member keeps its last): for rewards and metrics, never for a controller."""
        if not self.runs:
            raise RuntimeError("call reset() before true_velocities()")
        return self._velocity.copy()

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
        inner = controller.controller if isinstance(controller, NamedController) else controller
        shipped = inner if isinstance(inner, ScenarioControllers) else None
        controller.reset(self.info)
        if shipped is not None:
            self.feed_controllers, self.outputs = shipped.members, shipped.outputs
        try:
            obs = self.reset()
            while not self.finished():
                action = controller(obs)
                try:
                    obs = self.step(action)
                except ActionError as exc:  # a controller loaded by reference is named in the error
                    if isinstance(controller, NamedController):
                        raise controller.failed_action(obs, exc) from exc
                    raise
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
