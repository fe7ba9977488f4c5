"""The whole floor's controller: tracking (FSTC or PID), FICA, then allocation (eq. 16).

One update per control step: (time, measured poses of B members) -> one commanded voltage per
motor and member. It never sees velocities, forces or MuJoCo; the floor's footprint queries are
injected (:class:`FootprintQuery`, which ``omnitwin.model.footprints.FootprintIndex`` satisfies).
What the motors actually get is decided after it, by the drive (omnitwin/sim/drive.py).

Members: B runs of one floor in one update, a single run being B = 1. Member b's numbers do not
depend on the others or on B: every step is elementwise arithmetic on arrays with a leading member
axis, and the row-wise reductions (fuzzy centre of gravity, FICA's weights) see the same rows.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from controllers.allocation import allocate_wheel_voltages, owned_rows, owning_mask
from controllers.fica import FicaParams, fica_adjust, fica_inference, nearest_neighbour_inputs
from controllers.fstc import FstcParams, fstc_output, sliding_surface
from controllers.pid import PidParams, pid_command

TRACKING_KINDS = ("fstc", "pid", "none")
# Where a package that is not on the floor is placed for FICA's neighbour search, and the
# distance FICA sees with no neighbour at all: out of every membership set's reach [m].
FAR_AWAY_M = 1e9


class Reference(Protocol):  # structural type: anything with position(t) and velocity(t)
    def position(self, t_s: float) -> np.ndarray: ...
    def velocity(self, t_s: float) -> np.ndarray: ...


@dataclass(frozen=True)
class ControllerConfig:
    """How one package is controlled."""

    tracking: str  # "fstc", "pid" or "none" (an uncontrolled package: its wheels get 0 V)
    reference: Reference | None
    size_xy: tuple[float, float]
    fica: bool = True
    feedforward: bool = False  # add B'(t) / k_v; off in the paper scenarios

    def __post_init__(self) -> None:
        if self.tracking not in TRACKING_KINDS:
            raise ValueError(f"unknown controller {self.tracking!r}; valid: {', '.join(TRACKING_KINDS)}")
        if self.tracking != "none" and self.reference is None:
            raise ValueError(f"a {self.tracking} package needs a trajectory")


@dataclass(frozen=True)
class ControlOutput:
    """One member's control step: what the log, the recordings and the drive read."""

    wheel_voltages_v: np.ndarray  # (n_wheels,) commanded; the drive decides what is applied
    wheel_owner: np.ndarray  # (n_wheels,), package index or -1
    reference_xy: np.ndarray  # (n, 2) B(t)
    error_xy: np.ndarray  # (n, 2) e = B(t) - measured
    sigma_xy: np.ndarray  # (n, 2) sliding surface (FSTC); zeros otherwise
    command_xy: np.ndarray  # (n, 2) u* from the tracking controller [V]
    adjusted_xy: np.ndarray  # (n, 2) u_c after FICA [V]
    fica_gain: np.ndarray  # (n,) g_sg
    fica_deflection_rad: np.ndarray  # (n,) theta_da
    wheel_sets: list[np.ndarray] = field(default_factory=list)
    owned_ids: np.ndarray | None = None  # (n, K) the wheels each package owns, ascending, -1 padded; None: the log finds them


class FloorQuery(Protocol):
    """What the controller may ask of the floor (``omnitwin.model.floor.Floor`` is one)."""

    @property
    def wheel_xy(self) -> np.ndarray: ...  # (n_wheels, 2) wheel positions [m]
    @property
    def wheel_drive_xy(self) -> np.ndarray: ...  # (n_wheels, 2) rows of D

    def wheels_under(self, pose_xyyaw: np.ndarray, size_xy: np.ndarray) -> list[np.ndarray]: ...
    def wheel_owners(self, wheel_sets: list[np.ndarray], centres_xy: np.ndarray) -> np.ndarray: ...


@dataclass(frozen=True)
class ControllerSettings:
    """Gains and rates shared by every package's control law."""

    control_period_s: float
    rim_speed_per_volt_m_per_s: float  # k_v: for the velocity feed-forward B'(t) / k_v
    fstc: FstcParams = FstcParams()
    pid: PidParams | None = None
    fica: FicaParams = FicaParams()
    fstc_overrides: Mapping[int, FstcParams] = field(default_factory=dict)  # package index -> its own FSTC
    pid_overrides: Mapping[int, PidParams] = field(default_factory=dict)  # package index -> its own PID (gains from its mass)


@dataclass(frozen=True)
class Obstacles:
    """Static obstacles FICA avoids: centres (m, 2) [m] and widths (m,) [m]."""

    centres_xy: np.ndarray
    width_m: np.ndarray

    @classmethod
    def none(cls) -> Obstacles:
        return cls(np.zeros((0, 2)), np.zeros(0))


class FootprintQuery(Protocol):
    """Footprint queries over P = B x n packages (``omnitwin.model.footprints.FootprintIndex``)."""

    n_wheels: int

    def wheels_under(self, pose_xyyaw: np.ndarray, size_xy: np.ndarray) -> np.ndarray: ...  # (P, K) sorted, padded with n_wheels
    def owners(self, sets: np.ndarray, centres_xy: np.ndarray, packages_per_member: int) -> np.ndarray: ...  # (B, n_wheels)


class ConveyorController:
    """FSTC or PID, FICA and allocation for B members of n packages each (the module docstring).

    members[b][i] configures package i of member b; settings[b] and obstacles[b] are member b's.
    The members share the control period and FICA's sets. ``update`` returns one ControlOutput
    per member. A fed package's slot is parked with ``release(b, i)`` and given a package with
    ``assign(b, i, config)``; ``member(b)`` is member b's handle for a feed.
    """

    def __init__(
        self,
        members: Sequence[Sequence[ControllerConfig]],
        footprints: FootprintQuery,
        wheel_drive_xy: np.ndarray,
        settings: Sequence[ControllerSettings],
        obstacles: Sequence[Obstacles] | None = None,
    ) -> None:
        self.b, self.n = len(members), len(members[0]) if members else 0
        if self.b < 1 or any(len(m) != self.n for m in members) or len(settings) != self.b:
            raise ValueError("every member needs the same number of packages and one ControllerSettings")
        self.configs = [c for m in members for c in m]
        self.footprints, self.wheel_drive_xy = footprints, np.asarray(wheel_drive_xy, dtype=float)
        self.period_s = settings[0].control_period_s
        if any(s.control_period_s != self.period_s or s.fica != settings[0].fica for s in settings):
            raise ValueError("the members of one controller need one control period and one FICA parameter set")
        self.fica = settings[0].fica
        self.settings = [settings[i // self.n] for i in range(len(self.configs))]
        self.fstc_per_package = [s.fstc_overrides.get(i % self.n, s.fstc) for i, s in enumerate(self.settings)]
        self.pid_per_package = [s.pid_overrides.get(i % self.n, s.pid) for i, s in enumerate(self.settings)]
        obstacles = list(obstacles) if obstacles is not None else [Obstacles.none()] * self.b
        self.obstacles_xy = np.stack([np.asarray(o.centres_xy, float).reshape(-1, 2) for o in obstacles])
        self.obstacle_width_m = np.stack([np.asarray(o.width_m, float).reshape(-1) for o in obstacles])
        self.active = np.ones(self.b * self.n, dtype=bool)
        self.size_xy = np.array([c.size_xy for c in self.configs], dtype=float).reshape(-1, 2)
        self._alpha = np.zeros((self.b * self.n, 1))
        self._fresh = np.ones(self.b * self.n, dtype=bool)  # no previous error: the derivative starts at 0
        self._previous = np.zeros((self.b * self.n, 2))
        self._derivative = np.zeros((self.b * self.n, 2))
        self._integral = np.zeros((self.b * self.n, 2))
        for row in range(len(self.configs)):
            self._alpha[row] = self._filter_alpha(row)
        self._refresh()
        if any(p is None for p, _ in self._pid_groups):
            raise ValueError("a pid package needs PidParams")

    def _filter_alpha(self, row: int) -> float:
        """alpha = exp(-T / tau) of the package's derivative filter (FilteredDifferentiator's)."""
        pid = self.pid_per_package[row]
        tc = pid.derivative_filter_s if self.configs[row].tracking == "pid" and pid is not None else self.fstc_per_package[row].derivative_filter_s
        return math.exp(-self.period_s / float(tc)) if float(tc) > 0 else 0.0

    def _refresh(self) -> None:
        """Derive the per-package arrays from the configs and the active mask."""
        self.kind = np.array([c.tracking if self.active[i] else "none" for i, c in enumerate(self.configs)])
        self.fica_on = np.array([c.fica for c in self.configs], dtype=bool) & self.active
        self._fstc_groups = _row_groups([(p, i) for i, p in enumerate(self.fstc_per_package) if self.kind[i] == "fstc"])
        self._pid_groups = _row_groups([(p, i) for i, p in enumerate(self.pid_per_package) if self.kind[i] == "pid"])

    def assign(self, b: int, i: int, config: ControllerConfig) -> None:
        """Member b's slot i takes a new package (one fed onto the floor): fresh derivative filter and integral."""
        row = b * self.n + i
        self.configs[row] = config
        self.size_xy[row] = config.size_xy
        self.active[row] = True
        self._alpha[row] = self._filter_alpha(row)
        self._fresh[row] = True
        self._derivative[row] = 0.0
        self._integral[row] = 0.0
        self._refresh()

    def release(self, b: int, i: int) -> None:
        """Member b's slot i has left the floor: it is no longer controlled nor avoided."""
        self.active[b * self.n + i] = False
        self._refresh()

    def member(self, b: int) -> MemberSlots:
        return MemberSlots(self, b)

    def _references(self, t_s: float, xy: np.ndarray) -> np.ndarray:
        """(B*n, 2) B(t): each distinct trajectory evaluated once; a package without one (or not on the floor): its measured position."""
        cache: dict = {}
        rows = []
        for i, c in enumerate(self.configs):
            if c.reference is None or not self.active[i]:
                rows.append(xy[i])
                continue
            key = reference_key(c.reference)
            if key not in cache:
                cache[key] = c.reference.position(t_s)
            rows.append(cache[key])
        return np.array(rows, dtype=float).reshape(-1, 2)

    def _rate(self, error: np.ndarray) -> np.ndarray:
        """FilteredDifferentiator.update, for every package at once."""
        raw = (error - self._previous) / self.period_s
        self._derivative = np.where(self._fresh[:, None], 0.0, self._alpha * self._derivative + (1.0 - self._alpha) * raw)
        self._previous = error.copy()
        self._fresh[:] = False
        return self._derivative

    def update(self, t_s: float, measured_xyyaw: np.ndarray) -> list[ControlOutput]:
        """(B, n, 3) measured poses -> B ControlOutputs."""
        b, n, w = self.b, self.n, self.footprints.n_wheels
        measured = np.asarray(measured_xyyaw, dtype=float).reshape(b * n, 3)
        xy = measured[:, :2]
        reference = self._references(t_s, xy)
        error = reference - xy
        rate = self._rate(error)
        sigma, command = self._tracking(t_s, error, rate)
        gain, deflection = self._fica(xy, reference)
        adjusted = fica_adjust(gain, deflection, command)
        sets = self.footprints.wheels_under(measured, self.size_xy) if n else np.zeros((0, 0), dtype=np.int64)
        sets = np.where((self.kind != "none")[:, None], sets, w)
        owner = self.footprints.owners(sets, xy, n) if n else np.full((b, w), -1, dtype=np.int64)
        voltages = allocate_wheel_voltages(adjusted.reshape(b, n, 2), owner, self.wheel_drive_xy, sets)
        wheel_sets = [row[row < w] for row in sets]
        owned = owned_rows(owning_mask(owner, sets), sets, w) if n else np.zeros((0, 0), dtype=np.int64)
        out = []
        for m in range(b):
            r = slice(m * n, (m + 1) * n)
            out.append(
                ControlOutput(voltages[m], owner[m], reference[r], error[r], sigma[r], command[r], adjusted[r], gain[r], deflection[r], wheel_sets[r], owned[r])
            )
        return out

    def _tracking(self, t_s: float, error: np.ndarray, error_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(sigma, u*) per package: FSTC or PID, plus the optional velocity feed-forward."""
        sigma = np.zeros_like(error)
        command = np.zeros_like(error)
        for params, rows in self._fstc_groups:  # one vectorised call per distinct parameter set
            sigma[rows] = sliding_surface(params, error[rows], error_rate[rows])
            command[rows] = fstc_output(params, sigma[rows])
        for params, rows in self._pid_groups:  # one vectorised call per distinct gain set
            command[rows], self._integral[rows] = pid_command(params, error[rows], error_rate[rows], self._integral[rows], self.period_s)
        for i, c in enumerate(self.configs):
            if c.feedforward and self.kind[i] != "none":
                assert c.reference is not None  # ControllerConfig: a tracked package has a trajectory
                command[i] += c.reference.velocity(t_s) / self.settings[i].rim_speed_per_volt_m_per_s
        return sigma, command

    def _fica(self, xy: np.ndarray, reference: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(g_sg, theta_da) per package against its nearest neighbour; (1, 0) where FICA is off."""
        b, n = self.b, self.n
        if not (np.any(self.fica_on) and n):
            return np.ones(b * n), np.zeros(b * n)
        # packages that are not on the floor are placed out of every neighbour's reach
        others_xy = np.concatenate([np.where(self.active[:, None], xy, FAR_AWAY_M).reshape(b, n, 2), self.obstacles_xy], axis=1)
        others_w = np.concatenate([self.size_xy[:, 1].reshape(b, n), self.obstacle_width_m], axis=1)
        d_cc, theta_cc, _ = nearest_neighbour_inputs(xy.reshape(b, n, 2), reference.reshape(b, n, 2), others_xy, others_w, exclude_self=True)
        g, th = fica_inference(self.fica, np.where(np.isfinite(d_cc), d_cc, FAR_AWAY_M).reshape(-1), theta_cc.reshape(-1))
        return np.where(self.fica_on, g, 1.0), np.where(self.fica_on, th, 0.0)


class MemberSlots:
    """Member b's package slots of a ConveyorController: what a continuous feed assigns and releases."""

    def __init__(self, controller: ConveyorController, b: int) -> None:
        self.controller, self.b = controller, b

    def assign(self, i: int, config: ControllerConfig) -> None:
        self.controller.assign(self.b, i, config)

    def release(self, i: int) -> None:
        self.controller.release(self.b, i)


def reference_key(reference: object) -> object:
    """A reference (trajectory) as a cache key: itself where it hashes (a frozen BezierTrajectory:
    equal curves, one key), else its identity. The controller's and the run loop's caches use it."""
    try:
        hash(reference)
    except TypeError:  # no __hash__, or a frozen dataclass of arrays whose __hash__ raises
        return id(reference)
    return reference


def _row_groups(pairs: list) -> list[tuple]:
    """[(value, row)] -> [(value, rows array)] in first-seen order of the values."""
    groups: dict = {}
    for value, row in pairs:
        groups.setdefault(value, []).append(row)
    return [(value, np.array(rows)) for value, rows in groups.items()]
