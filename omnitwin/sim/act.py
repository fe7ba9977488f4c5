"""The act stage of a control step, for R members at once: the commanded voltages through the
drive, into the log and the recorders, then each member's stop (its end, a request, a voltage that
is not physical). :class:`omnitwin.sim.runner.Simulation` calls it once per step for its running
members, whatever engine they run on and whoever controls them."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from omnitwin.engines.ideal import IdealPlant
from omnitwin.sim.api import Allocation
from omnitwin.sim.drive import Drive
from omnitwin.sim.member import MemberRun
from omnitwin.sim.run_log import MAX_VOLTAGE_V, RunLog, StepControls, StepFrame, voltage_divergence


def allocated(allocation: Allocation, rows: np.ndarray | None, reference: np.ndarray, measured: np.ndarray) -> StepControls:
    """The log's view of an allocation's given rows (None: all), from a controller of your own:
    no sliding surface, no FICA. reference (R, n, 2), measured (R, n, 3): those rows'."""

    def pick(a: np.ndarray) -> np.ndarray:
        return a if rows is None else a[rows]

    count, n = measured.shape[0], measured.shape[1]
    sets = allocation.wheel_sets
    members = range(count) if rows is None else rows.tolist()
    command = pick(allocation.command_xy)
    under = np.array([len(w) for w in sets], dtype=np.int64).reshape(-1, n) if n else np.zeros((len(allocation.command_xy), 0), dtype=np.int64)
    return StepControls(
        pick(allocation.wheel_voltages_v),
        pick(allocation.wheel_owner),
        reference,
        reference - measured[..., :2],
        np.zeros((count, n, 2)),
        command,
        command,
        np.ones((count, n)),
        np.zeros((count, n)),
        pick(allocation.owned_ids),
        pick(under),
        [sets[b * n : (b + 1) * n] for b in members],
    )


def member_diagnostics(shared: IdealPlant | None, runs: Sequence[MemberRun], members: Sequence[int]) -> dict[str, np.ndarray]:
    """{name: (R, ...)} the plants' diagnostics of the given runs (members: their indices; shared:
    the ideal engine's one plant, read once); a signal whose shape differs between members (a
    variable-size one) is left out."""
    if shared is not None:
        rows = np.array(members, dtype=np.int64)
        return {name: value[rows] for name, value in shared.diagnostics().items()}
    each = [run.plant.diagnostics() for run in runs]
    out = {}
    for name in each[0]:
        values = [np.asarray(d[name]) for d in each]
        if all(v.shape == values[0].shape for v in values):
            out[name] = np.stack(values)
    return out


def act(
    runs: Sequence[MemberRun],
    members: np.ndarray,
    k: np.ndarray,
    controls: StepControls,
    drive: Drive,
    log: RunLog,
    diagnostics: dict[str, np.ndarray],
    stop_requested: bool,
) -> np.ndarray:
    """Drive, log and record one control step of R runs (members: their rows of drive and log;
    k: each one's own step); then stop each at its end, on request or on a bad voltage. The (R,
    n_wheels) applied voltages (each run's applied_v is its row)."""
    applied = drive.apply(controls.wheel_voltages_v, members)
    clock = runs[0].clock
    clock.lap("controllers", len(runs))
    true, measured = np.stack([run.true for run in runs]), np.stack([run.measured for run in runs])
    velocity = np.stack([run.velocity for run in runs])
    log.record(members, k, runs[0].period, true, measured, controls, applied, velocity, diagnostics)
    clock.lap("logging", len(runs))
    for j, run in enumerate(runs):
        step = int(k[j])
        run.recorded, run.applied_v = step + 1, applied[j]
        if run.recorders:
            currents, speeds = run.plant.wheel_currents_a(), run.plant.wheel_speeds_rad_s()
            own = {name: value[j] for name, value in diagnostics.items()}
            frame = StepFrame(step, step * run.period, run.true, run.measured, controls.member(j), applied[j], currents, speeds, own, run.camera.frame_taken)
            for r in run.recorders:
                r.log_step(frame)
        run.sample_memory(step)
    clock.lap("recording", len(runs))
    # the state and the plants' warnings passed at sensing and have not changed since: the voltages
    # remain. Two reductions screen every member (NaN fails both); only a flagged one is looked at alone.
    if applied.shape[1]:
        fine = (applied.max(axis=1) <= MAX_VOLTAGE_V) & (applied.min(axis=1) >= -MAX_VOLTAGE_V)
    else:
        fine = np.ones(len(runs), dtype=bool)
    for j, run in enumerate(runs):
        step = int(k[j])
        cause = None if fine[j] else voltage_divergence(applied[j])
        if cause is not None:
            run.stop(f"diverged at t = {step * run.period:.3f} s: {cause}")
        elif step == run.n_steps:
            run.stop(None)
        elif stop_requested:
            run.stop(f"interrupted at t = {step * run.period:.3f} s")
    return applied
