"""What one run leaves behind: its context, per-step log, divergence checks, result and metrics.

The run loop (omnitwin/sim/runner.py) fills one :class:`RunLog` for all its members once per
control step and turns each member's rows into a :class:`RunResult` with :func:`result_from_arrays`.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from controllers.conveyor import ControlOutput
from omnitwin.model.geometry import PARK_ORIGIN_XY, PARK_SPACING_M
from omnitwin.model.params import ConveyorParams
from omnitwin.model.trajectory import METRIC_POINTS
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.metrics import clearance_series, contested_wheel_agreement, count_intervals, package_metrics, wheel_agreement, yaw_and_delivery_metrics

if TYPE_CHECKING:
    from omnitwin.sim.vision.pipeline import Frame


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
    camera_frame: Frame | None = None  # model "camera": the frame the rig took at this step


@dataclass
class StepControls:
    """One control step of R members, as the drive, the log and the recorders read it: a
    ControlOutput with a member axis first. owned_ids (R, n, K): the wheels each package owns,
    ascending, -1 padded; under (R, n): the number of wheels under each measured footprint.
    outputs: the members' own ControlOutputs where they came from controllers (recorders get them
    as they were); otherwise :meth:`member` makes one from the arrays and wheel_sets."""

    wheel_voltages_v: np.ndarray  # (R, n_wheels)
    reference_xy: np.ndarray  # (R, n, 2)
    error_xy: np.ndarray
    sigma_xy: np.ndarray
    command_xy: np.ndarray
    adjusted_xy: np.ndarray
    fica_gain: np.ndarray  # (R, n)
    fica_deflection_rad: np.ndarray
    owned_ids: np.ndarray  # (R, n, K)
    under: np.ndarray  # (R, n)
    wheel_sets: np.ndarray | None = None  # (R, n, K) the wheels under each footprint, padded with n_wheels (when outputs is None)
    support: tuple[np.ndarray, np.ndarray] | None = None  # (row, wheel) outside which wheel_voltages_v is 0 V; None: anywhere
    outputs: Sequence[ControlOutput] | None = None

    @classmethod
    def stack(cls, outputs: Sequence[ControlOutput]) -> StepControls:
        """The ControlOutputs of R members (any controller's): the owned wheels from each one's
        owned_ids, else looked up (:func:`owned_wheels`)."""
        n = len(outputs[0].reference_xy)
        rows = [o.owned_ids if o.owned_ids is not None else _padded(owned_wheels(o.wheel_owner, o.wheel_sets, n)) for o in outputs]
        width = max((r.shape[1] for r in rows), default=0)
        owned = np.full((len(outputs), n, width), -1, dtype=np.int64)
        for j, r in enumerate(rows):
            owned[j, :, : r.shape[1]] = r

        def stacked(field: str) -> np.ndarray:
            return np.stack([np.asarray(getattr(o, field)) for o in outputs])

        under = np.array([[len(w) for w in o.wheel_sets] for o in outputs], dtype=np.int64).reshape(len(outputs), -1)
        return cls(
            stacked("wheel_voltages_v"),
            stacked("reference_xy"),
            stacked("error_xy"),
            stacked("sigma_xy"),
            stacked("command_xy"),
            stacked("adjusted_xy"),
            stacked("fica_gain"),
            stacked("fica_deflection_rad"),
            owned,
            under,
            outputs=outputs,
        )

    def member(self, j: int) -> ControlOutput:
        """Member j's ControlOutput (its own, if it came from a controller)."""
        if self.outputs is not None:
            return self.outputs[j]
        assert self.wheel_sets is not None
        w = self.wheel_voltages_v.shape[1]
        owner = np.full(w, -1, dtype=np.int64)
        for i, ids in enumerate(self.owned_ids[j]):
            owner[ids[ids >= 0]] = i
        return ControlOutput(
            self.wheel_voltages_v[j],
            owner,
            self.reference_xy[j],
            self.error_xy[j],
            self.sigma_xy[j],
            self.command_xy[j],
            self.adjusted_xy[j],
            self.fica_gain[j],
            self.fica_deflection_rad[j],
            [row[row < w] for row in self.wheel_sets[j]],
            self.owned_ids[j],
        )


def _padded(rows: list[np.ndarray]) -> np.ndarray:
    """(n, K) the n index arrays, -1 padded."""
    out = np.full((len(rows), max((len(r) for r in rows), default=0)), -1, dtype=np.int64)
    for i, r in enumerate(rows):
        out[i, : len(r)] = r
    return out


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


class StageClock:
    """Per-stage wall-clock laps; a no-op unless a dict to fill is given."""

    def __init__(self, sink: dict[str, list[float]] | None) -> None:
        self.sink = sink
        self._last = 0.0

    def start(self) -> None:
        if self.sink is not None:
            self._last = time.perf_counter()

    def lap(self, stage: str, members: int = 1) -> None:
        """The time since the last lap, as `members` equal laps of one member each (a stage timed
        for several members at once stays a per-member time, as the stages timed one by one)."""
        if self.sink is not None:
            now = time.perf_counter()
            self.sink.setdefault(stage, []).extend([(now - self._last) / members] * members)
            self._last = now


SERIES = ("t", "true", "meas", "ref", "err", "sig", "cmd", "adj", "gain", "defl", "vel", "under")  # RunResult's per-step arrays, in order


def result_from_arrays(context: RunContext, arr: dict, aborted: str | None, wall_time_s: float, plant_warnings: int) -> RunResult:
    """A RunResult, its clearance and metrics, from one run's logged arrays (SERIES, wheel_ids,
    commanded_v, applied_v and a dict of diagnostics): the one assembly of a single run and of a
    batch's member."""
    scenario = context.scenario
    n = len(scenario.packages)
    sizes = np.array([[p.body.length_m, p.body.width_m] for p in scenario.packages]).reshape(n, 2)
    obstacle_poses = np.array([o.start_xyyaw for o in scenario.obstacles]).reshape(-1, 3)
    obstacle_sizes = np.array([[o.length_m, o.width_m] for o in scenario.obstacles]).reshape(-1, 2)
    clearance, overlap = clearance_series(arr["true"], sizes, obstacle_poses, obstacle_sizes)
    series = [arr[key] for key in SERIES]
    result = RunResult(context, *series, clearance, arr["diagnostics"], arr["wheel_ids"], arr["commanded_v"], arr["applied_v"], aborted=aborted)  # type: ignore[call-arg, misc]  # *series is the 12 arrays t..under in field order; mypy cannot count a list
    result.wall_time_s = wall_time_s
    result.metrics = compute_metrics(result, overlap, plant_warnings=plant_warnings)
    return result


def wheel_slots_per_package(scenario: Scenario) -> int:
    """An upper bound on the wheels one package can own: every wheel's lattice cell lies within
    0.21 m of it (a module is 0.36 m across), so the wheels under a footprint of half-diagonal R
    have their cells inside a disc of radius R + 0.21 m; wheel density is 3 per module area."""
    module_area_m2 = math.sqrt(3.0) / 2.0 * scenario.floor.module.width_m**2
    half_diagonal_m = max((0.5 * math.hypot(p.body.length_m, p.body.width_m) for p in scenario.packages), default=0.0)
    bound = math.ceil(3.0 / module_area_m2 * math.pi * (half_diagonal_m + 0.21) ** 2)
    return max(1, min(bound, scenario.floor.n_wheels))


def owned_wheels(owner: np.ndarray, wheel_sets: Sequence[np.ndarray], n: int) -> list[np.ndarray]:
    """Per package i of n: the wheels it owns (``owner == i``), ascending. A package owns only
    wheels under its footprint, so they are looked for in its sorted wheel set (a few dozen
    wheels, not the floor's thousands); if the sets do not account for every owned wheel (an
    output that keeps no such sets), the whole owner array is searched."""
    if len(wheel_sets) == n:
        by_sets = [w[owner[w] == i] for i, w in enumerate(wheel_sets)]
        if sum(len(w) for w in by_sets) == np.count_nonzero(owner >= 0):
            return by_sets
    any_owned = np.flatnonzero(owner >= 0)  # ascending: each package's slice stays ascending
    return [any_owned[owner[any_owned] == i] for i in range(n)]


# RunLog's per-step arrays other than the wheels' ((B, T, *shape) float64 unless "under")
_SERIES_SHAPES = {
    "t": (),
    "true": (3,),
    "meas": (3,),
    "ref": (2,),
    "err": (2,),
    "sig": (2,),
    "cmd": (2,),
    "adj": (2,),
    "gain": (),
    "defl": (),
    "vel": (2,),
    "under": (),
}
_WHEEL_ARRAYS = {"wheel_ids": (-1, np.int32), "commanded_v": (0.0, np.float32), "applied_v": (0.0, np.float32)}


class RunLog:
    """Preallocated per-step arrays of B members, (B, T, ...): a long run's memory stays flat
    after its first step. Row b holds member b's current run (its steps from 0); a member's
    next run (an environment's episode) reuses its row, and ``trimmed`` copies a run out. T is
    the longest run's: members of different durations take B times the longest's memory."""

    def __init__(self, members: int, steps: int, n: int, wheel_slots: int) -> None:
        self.members, self.steps, self.n, self.slots = members, 0, n, 0
        self.a: dict[str, np.ndarray] = {}
        self.diagnostics: dict[str, np.ndarray] = {}
        self.variable: set[str] = set()  # diagnostics of varying shape: not logged
        self.fit(steps, wheel_slots)

    def fit(self, steps: int, wheel_slots: int) -> None:
        """Room for runs of `steps` steps and `wheel_slots` wheels per package; what is logged stays."""
        if steps <= self.steps and wheel_slots <= self.slots:
            return
        old, old_diag, t0, s0 = self.a, self.diagnostics, self.steps, self.slots
        self.steps, self.slots = max(steps, t0), max(wheel_slots, s0)
        b, t, n = self.members, self.steps, self.n
        # np.full writes every page now: the resident set is taken at the start, not during the run
        self.a = {"t": np.full((b, t), 0.0)}
        for name, shape in _SERIES_SHAPES.items():
            if name != "t":
                self.a[name] = np.full((b, t, n, *shape), 0, dtype=np.int64 if name == "under" else float)
        # the wheels each package owns, and their commanded and applied voltages [V]
        # (float32: a voltage log to 1e-7 relative; -1 / 0 pads the unused slots)
        self.a.update({name: np.full((b, t, n, self.slots), pad, dtype=dtype) for name, (pad, dtype) in _WHEEL_ARRAYS.items()})
        for name, value in old.items():
            if name in _WHEEL_ARRAYS:
                self.a[name][:, :t0, :, :s0] = value
            else:
                self.a[name][:, :t0] = value
        self.diagnostics = {}
        for name, value in old_diag.items():
            self.diagnostics[name] = np.full((b, t, *value.shape[2:]), 0, dtype=value.dtype)
            self.diagnostics[name][:, :t0] = value

    def record(
        self,
        members: np.ndarray,
        k: np.ndarray,
        period_s: float,
        true,
        measured,
        control: StepControls,
        applied_v: np.ndarray,
        velocity,
        diagnostics: dict,
        variable: Iterable[str] = (),
    ) -> None:
        """Step k[j] of member members[j], for R members at once: true, measured (R, n, 3), applied_v
        (R, n_wheels), velocity (R, n, 2), diagnostics {name: (R, ...)}. A variable-size signal
        (named in variable, whose shape differs between the members, or whose shape differs from
        the one logged so far) is not logged at all, from now on and for what was logged."""
        a, at = self.a, (members, k)
        ids = control.owned_ids[..., : self.slots]
        owned = ids >= 0
        safe = np.where(owned, ids, 0)
        row = np.arange(len(members))[:, None, None]
        width = ids.shape[2]
        a["wheel_ids"][members, k, :, :width] = ids
        a["commanded_v"][members, k, :, :width] = np.where(owned, control.wheel_voltages_v[row, safe], 0.0)
        a["applied_v"][members, k, :, :width] = np.where(owned, applied_v[row, safe], 0.0)
        if width < self.slots:  # the pads, written: a member's row may hold its previous run
            for name, (pad, _) in _WHEEL_ARRAYS.items():
                a[name][members, k, :, width:] = pad
        a["t"][at] = k * period_s
        a["true"][at] = true
        a["meas"][at] = measured
        a["ref"][at] = control.reference_xy
        a["err"][at] = control.error_xy
        a["sig"][at] = control.sigma_xy
        a["cmd"][at] = control.command_xy
        a["adj"][at] = control.adjusted_xy
        a["gain"][at] = control.fica_gain
        a["defl"][at] = control.fica_deflection_rad
        a["vel"][at] = velocity
        a["under"][at] = control.under
        self.variable.update(
            name for name, value in diagnostics.items() if name in self.diagnostics and self.diagnostics[name].shape[2:] != np.shape(value)[1:]
        )
        self.variable.update(variable)
        for name in self.variable:
            self.diagnostics.pop(name, None)
        for name, value in diagnostics.items():
            if name in self.variable:
                continue
            value = np.asarray(value)
            store = self.diagnostics.get(name)
            if store is None:
                store = self.diagnostics[name] = np.full((self.members, self.steps, *value.shape[1:]), 0, dtype=value.dtype)
            store[at] = value

    def trimmed(self, b: int, count: int, wheel_slots: int) -> dict:
        """Member b's first count steps, copied (its row is reused by its next run), with its own wheel_slots."""
        out: dict[str, Any] = {name: v[b, :count, ..., :wheel_slots].copy() if name in _WHEEL_ARRAYS else v[b, :count].copy() for name, v in self.a.items()}
        out["diagnostics"] = {name: v[b, :count].copy() for name, v in self.diagnostics.items()}
        return out


def resident_memory_mb() -> float:
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except OSError:  # not Linux
        return float("nan")


OFF_FLOOR_MARGIN_M = 5.0  # a package this far beyond the tiled floor (margin included) has left the physics
MAX_SPEED_M_S = 50.0  # no conveyor moves a box this fast: a faster one is a numerical blow-up
MAX_VOLTAGE_V = 1e4


def divergence(true: np.ndarray, velocity: np.ndarray, scenarios: Sequence[Scenario], warnings: Sequence[str | None]) -> list[str | None]:
    """Per member of B: None, or why its state is not physical: NaN or inf, a package far off the
    floor (feed slots parked at their parking pose are exempt), a speed beyond physical bounds, or
    its plant's warning (``warnings[b]``: a MuJoCo warning). true (B, n, 3) poses, velocity (B, n, 2)
    [m/s]. One screen over all members; only a member it flags is looked at alone."""
    causes = list(warnings)
    if not len(true):
        return causes
    floor = scenarios[0].floor  # members share the floor (Simulation checks)
    edge = floor.margin_m + OFF_FLOOR_MARGIN_M
    x, y = true[..., 0], true[..., 1]
    with np.errstate(over="ignore", invalid="ignore"):
        speed = np.hypot(velocity[..., 0], velocity[..., 1])
        off = (x < -edge) | (x > floor.width_m + edge) | (y < -edge) | (y > floor.height_m + edge)
    finite = np.isfinite(true).all(axis=2)
    suspects = np.flatnonzero(~finite.all(axis=1) | off.any(axis=1) | ~(speed <= MAX_SPEED_M_S).all(axis=1))  # also NaN speeds
    for b in map(int, suspects):
        causes[b] = _member_divergence(true[b], speed[b], finite[b], off[b], scenarios[b]) or warnings[b]
    return causes


def _member_divergence(true: np.ndarray, speed: np.ndarray, finite: np.ndarray, off: np.ndarray, scenario: Scenario) -> str | None:
    """One flagged member's cause (divergence), its checks in order."""
    if not np.all(finite):
        return f"NaN or inf in the state of package {int(np.flatnonzero(~finite)[0])}"
    x, y = true[:, 0], true[:, 1]
    if np.any(off):
        park_x = PARK_ORIGIN_XY[0] - PARK_SPACING_M * np.arange(len(true))
        fed = np.array([p.fed for p in scenario.packages], dtype=bool)
        off = off & ~(fed & (np.hypot(x - park_x, y - PARK_ORIGIN_XY[1]) < 1.0))
        if np.any(off):
            i = int(np.flatnonzero(off)[0])
            return f"package {scenario.packages[i].body.name} at ({x[i]:.3g}, {y[i]:.3g}) m is more than {OFF_FLOOR_MARGIN_M:g} m off the floor"
    if not np.all(speed <= MAX_SPEED_M_S):
        i = int(np.flatnonzero(~(speed <= MAX_SPEED_M_S))[0])
        return f"package {scenario.packages[i].body.name} speed {speed[i]:.3g} m/s beyond {MAX_SPEED_M_S:g} m/s"
    return None


def voltages_fine(volts: np.ndarray) -> np.ndarray:
    """(R,) true where a row of (R, n_wheels) voltages [V] is finite and within MAX_VOLTAGE_V: two
    reductions screen it (NaN fails both)."""
    if not volts.shape[-1]:
        return np.ones(len(volts), dtype=bool)
    return (volts.max(axis=-1) <= MAX_VOLTAGE_V) & (volts.min(axis=-1) >= -MAX_VOLTAGE_V)


def voltage_divergence(volts: np.ndarray) -> str | None:
    """None, or why the applied wheel voltages [V] are not physical (NaN, inf, beyond MAX_VOLTAGE_V)."""
    if voltages_fine(volts[None])[0]:
        return None
    if not np.all(np.isfinite(volts)):
        return "NaN or inf in the wheel voltages"
    return f"wheel voltage {np.max(np.abs(volts)):.3g} V beyond {MAX_VOLTAGE_V:g} V"


def compute_metrics(result: RunResult, overlap: np.ndarray, plant_warnings: int) -> dict:
    s = result.context.scenario
    sim_time = float(result.t_s[-1]) if len(result.t_s) else 0.0
    packages = []
    sizes = np.array([[p.body.length_m, p.body.width_m] for p in s.packages]).reshape(-1, 2)
    agreement = wheel_agreement(s.floor, result.true_xyyaw, sizes, result.wheel_ids)
    for i, spec in enumerate(s.packages):
        polyline = spec.trajectory.polyline(METRIC_POINTS) if spec.trajectory is not None else None
        m: dict[str, Any] = {"name": spec.body.name, "controller": s.controller_ref or spec.controller}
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
