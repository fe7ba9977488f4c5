"""The sense and act stages of a control step, for R members at once. Sense: the plants' state,
one divergence screen, the cameras. Act: the commanded voltages through the drive, into the log
and the recorders, then each member's stop (its end, a request, a voltage that is not physical).
:class:`omnitwin.sim.runner.Simulation` calls them once per step for its running members,
whatever engine they run on and whoever controls them."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from omnitwin.engines.ideal import IdealPlant
from omnitwin.sim.api import Allocation
from omnitwin.sim.drive import Drive
from omnitwin.sim.member import MemberRun
from omnitwin.sim.run_log import MAX_VOLTAGE_V, RunLog, StepControls, StepFrame, divergence, voltage_divergence, voltages_fine
from omnitwin.sim.sensing import measure_many


def sense(
    runs: Sequence[MemberRun], members: np.ndarray, k: np.ndarray, shared: IdealPlant | None, feeds: Sequence | None, sensed: tuple[np.ndarray, ...]
) -> None:
    """The state of R runs at their own steps k (R,) (members: their rows; feeds: each one's feed
    controller or None, or None when no run has a feed): true poses and velocities (one read of the ideal engine's shared plant,
    unless a feed places packages first), one divergence screen for all of them (a member whose
    state is not physical stops before any controller sees it, keeping its last measured poses),
    then their cameras. sensed: the Simulation's (B, n, 3) true and measured poses and (B, n, 2)
    velocities, whose rows are written."""
    all_true, all_measured, all_velocity = sensed
    if shared is not None and feeds is None:
        true, velocity = shared.package_poses()[members], shared.package_velocities()[members]
        warnings: list[str | None] = [None] * len(runs)  # the ideal engine has none (IdealMember.warning_message)
    else:
        for j, (run, feed) in enumerate(zip(runs, feeds or [None] * len(runs), strict=True)):
            run.read_state(int(k[j]), feed)
        true, velocity = np.stack([r.true for r in runs]), np.stack([r.velocity for r in runs])
        warnings = [r.plant.warning_message() for r in runs]
    all_true[members], all_velocity[members] = true, velocity  # the runs' own state (MemberRun.share)
    causes = divergence(true, velocity, [r.scenario for r in runs], warnings)
    for j, cause in enumerate(causes):
        if cause is not None:  # its measured poses stay the last ones
            runs[j].stop(f"diverged at t = {int(k[j]) * runs[j].period:.3f} s: {cause}")
    sane = [j for j, cause in enumerate(causes) if cause is None]
    if sane:
        times = k[sane] * runs[0].period  # members share the control period
        all_measured[members[sane]] = measure_many([runs[j].camera for j in sane], times, true[sane])


def allocated(allocation: Allocation, reference: np.ndarray, measured: np.ndarray) -> StepControls:
    """The log's view of an allocation (of R rows), from a controller of your own: no sliding
    surface, no FICA. reference (R, n, 2), measured (R, n, 3): those rows'."""
    count, n = measured.shape[0], measured.shape[1]
    command = allocation.command_xy
    sets = allocation.wheel_sets
    w = allocation.wheel_voltages_v.shape[1]
    return StepControls(
        allocation.wheel_voltages_v,
        reference,
        reference - measured[..., :2],
        np.zeros((count, n, 2)),
        command,
        command,
        np.ones((count, n)),
        np.zeros((count, n)),
        allocation.owned_ids,
        (sets < w).sum(axis=2),
        sets,
        allocation.support,
    )


def member_diagnostics(shared: IdealPlant | None, runs: Sequence[MemberRun], members: np.ndarray) -> tuple[dict[str, np.ndarray], list[dict] | None, list[str]]:
    """The plants' diagnostics of the given runs (members: their rows; shared: the ideal engine's
    one plant, read once): {name: (R, ...)}, each run's own dict (None for the shared plant, whose
    rows are the runs'), and the names whose shape differs between the runs (left out: a
    variable-size signal)."""
    if shared is not None:
        return {name: value[members] for name, value in shared.diagnostics().items()}, None, []
    each = [run.plant.diagnostics() for run in runs]
    out, variable = {}, []
    for name in each[0]:
        values = [np.asarray(d[name]) for d in each]
        if all(v.shape == values[0].shape for v in values):
            out[name] = np.stack(values)
        else:
            variable.append(name)
    return out, each, variable


def act(
    runs: Sequence[MemberRun],
    members: np.ndarray,
    k: np.ndarray,
    controls: StepControls,
    drive: Drive,
    log: RunLog,
    sensed: tuple[np.ndarray, np.ndarray, np.ndarray],
    shared: IdealPlant | None,
    stop_requested: bool,
    counts: tuple[np.ndarray, np.ndarray],
) -> np.ndarray:
    """Drive, log and record one control step of R runs (members: their rows of drive and log;
    k: each one's own step; sensed: their true and measured poses (R, n, 3) and velocities (R, n,
    2) at this step; shared: the ideal engine's one plant, if theirs; counts: the Simulation's
    (B,) recorded steps and run lengths, MemberRun.share); then stop each at its end, on request or on a bad voltage. The (R,
    n_wheels) applied voltages (on the twin each run's applied_v is its row, which its plant
    advances on)."""
    applied = drive.apply(controls.wheel_voltages_v, members)
    clock = runs[0].clock
    clock.lap("controllers", len(runs))
    true, measured, velocity = sensed
    diagnostics, each, variable = member_diagnostics(shared, runs, members)
    log.record(members, k, runs[0].period, true, measured, controls, applied, velocity, diagnostics, variable)
    clock.lap("logging", len(runs))
    recorded, n_steps = counts
    recorded[members] = k + 1  # each run's count
    # per run: the twin's voltages for its own plant's advance, the recorders, a soak's memory
    for j in range(len(runs)) if shared is None else [j for j, run in enumerate(runs) if run.recorders or run.feed is not None]:
        run, step = runs[j], int(k[j])
        run.applied_v = applied[j]
        if run.recorders:
            currents, speeds = run.plant.wheel_currents_a(), run.plant.wheel_speeds_rad_s()
            own = each[j] if each is not None else {name: value[j] for name, value in diagnostics.items()}
            frame = StepFrame(
                step, step * run.period, true[j], measured[j], controls.member(j), applied[j], currents, speeds, own, run.camera.frame_taken
            )  # this step's copies
            for r in run.recorders:
                r.log_step(frame)
        run.sample_memory(step)
    clock.lap("recording", len(runs))
    # the state and the plants' warnings passed at sensing and have not changed since: the voltages
    # remain; only a member the screen flags, or at its end, or asked to stop, is looked at alone
    fine, ended = _voltages_fine(applied, controls), k == n_steps[members]
    for j in np.flatnonzero(~fine | ended | stop_requested).tolist():
        run, step = runs[j], int(k[j])
        cause = None if fine[j] else voltage_divergence(applied[j])
        if cause is not None:
            run.stop(f"diverged at t = {step * run.period:.3f} s: {cause}")
        elif ended[j]:
            run.stop(None)
        elif stop_requested:
            run.stop(f"interrupted at t = {step * run.period:.3f} s")
    return applied


def _voltages_fine(applied: np.ndarray, controls: StepControls) -> np.ndarray:
    """(R,) true where a member's applied voltages are all finite and within MAX_VOLTAGE_V: two
    reductions over its row (NaN fails both), or, where the drive let the commanded voltages
    through unchanged and they are 0 V outside a known support, a test of the support alone."""
    if applied is controls.wheel_voltages_v and controls.support is not None:
        fine = np.ones(len(applied), dtype=bool)
        row, wheel = controls.support
        fine[row[~(np.abs(applied[row, wheel]) <= MAX_VOLTAGE_V)]] = False
        return fine
    return voltages_fine(applied)
