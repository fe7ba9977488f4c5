"""The whole floor's controller: tracking (FSTC or PID), FICA, then allocation (eq. 16).

One update per control step: (time, measured poses) -> one commanded voltage per motor. It
never sees velocities, forces or MuJoCo; the floor's footprint queries are injected
(:class:`FloorQuery`, which ``omnitwin.model.floor.Floor`` satisfies). What the motors actually
get is decided after it, by the drive (omnitwin/sim/drive.py).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from controllers.allocation import allocate_wheel_voltages
from controllers.differentiator import FilteredDifferentiator
from controllers.fica import FicaParams, collision_candidate, fica_adjust, fica_inference, nearest_neighbour_inputs
from controllers.fstc import FstcParams, fstc_output, sliding_surface
from controllers.pid import PidParams, pid_command

TRACKING_KINDS = ("fstc", "pid", "none")
# Where a package that is not on the floor is placed for FICA's neighbour search, and the
# distance FICA sees with no neighbour at all: out of every membership set's reach [m].
FAR_AWAY_M = 1e9


class Reference:  # structural type: anything with position(t) and velocity(t)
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


class FloorQuery(Protocol):
    """What the controller may ask of the floor (``omnitwin.model.floor.Floor`` is one)."""

    wheel_xy: np.ndarray  # (n_wheels, 2) wheel positions [m]
    wheel_drive_xy: np.ndarray  # (n_wheels, 2) rows of D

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


class ConveyorController:
    def __init__(self, packages: Sequence[ControllerConfig], floor: FloorQuery, settings: ControllerSettings, obstacles: Obstacles | None = None) -> None:
        self.packages = list(packages)
        self.floor = floor
        self.settings = settings
        self.period_s = settings.control_period_s
        self.fstc_per_package = [settings.fstc_overrides.get(i, settings.fstc) for i in range(len(self.packages))]
        self.pid = settings.pid
        self.pid_per_package = [settings.pid_overrides.get(i, settings.pid) for i in range(len(self.packages))]
        self.fica = settings.fica
        obstacles = obstacles or Obstacles.none()
        self.obstacles_xy = np.asarray(obstacles.centres_xy, float).reshape(-1, 2)
        self.obstacle_width_m = np.asarray(obstacles.width_m, float).reshape(-1)
        n = len(self.packages)
        self.active = np.ones(n, dtype=bool)
        self.size_xy = np.array([p.size_xy for p in self.packages], dtype=float).reshape(n, 2)
        self._diffs = [self._differentiator(i) for i in range(n)]
        self._integral = np.zeros((n, 2))
        self._refresh()
        if any(p.tracking == "pid" and self.pid_per_package[i] is None for i, p in enumerate(self.packages)):
            raise ValueError("a pid package needs PidParams")

    def _differentiator(self, i: int) -> FilteredDifferentiator:
        pid = self.pid_per_package[i]
        tc = pid.derivative_filter_s if self.packages[i].tracking == "pid" and pid is not None else self.fstc_per_package[i].derivative_filter_s
        return FilteredDifferentiator(self.period_s, float(tc))

    def _refresh(self) -> None:
        """Derive the per-package arrays from the configs and the active mask."""
        self.kind = np.array([p.tracking if self.active[i] else "none" for i, p in enumerate(self.packages)])
        self.fica_on = np.array([p.fica for p in self.packages], dtype=bool) & self.active
        self.feedforward = np.array([p.feedforward for p in self.packages], dtype=bool) & self.active
        self._fstc_groups = _row_groups([(params, i) for i, params in enumerate(self.fstc_per_package) if self.kind[i] == "fstc"])
        self._pid_groups = _row_groups([(params, i) for i, params in enumerate(self.pid_per_package) if self.kind[i] == "pid"])

    def assign(self, i: int, config: ControllerConfig) -> None:
        """Slot i takes a new package (one fed onto the floor): fresh derivative filter and integral."""
        self.packages[i] = config
        self.size_xy[i] = config.size_xy
        self.active[i] = True
        self._diffs[i] = self._differentiator(i)
        self._integral[i] = 0.0
        self._refresh()

    def release(self, i: int) -> None:
        """Slot i's package has left the floor: it is no longer controlled nor avoided."""
        self.active[i] = False
        self._refresh()

    def update(self, t_s: float, measured_xyyaw: np.ndarray) -> ControlOutput:
        n = len(self.packages)
        xy = measured_xyyaw[:, :2]
        reference = np.array([p.reference.position(t_s) if p.reference is not None and self.active[i] else xy[i] for i, p in enumerate(self.packages)]).reshape(
            n, 2
        )
        error = reference - xy
        error_rate = np.stack([d.update(error[i]) for i, d in enumerate(self._diffs)]) if n else np.zeros((0, 2))
        sigma, command = self._tracking(t_s, error, error_rate)
        gain, deflection = self._fica(xy, reference)
        adjusted = fica_adjust(gain, deflection, command)
        controlled = self.kind != "none"
        wheel_sets_all = self.floor.wheels_under(measured_xyyaw, self.size_xy) if n else []
        wheel_sets = [w if controlled[i] else np.empty(0, dtype=np.int64) for i, w in enumerate(wheel_sets_all)]
        owner = self.floor.wheel_owners(wheel_sets, xy)
        voltages = allocate_wheel_voltages(adjusted, owner, self.floor.wheel_drive_xy)
        return ControlOutput(voltages, owner, reference, error, sigma, command, adjusted, gain, deflection, wheel_sets)

    def _tracking(self, t_s: float, error: np.ndarray, error_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(sigma, u*) per package: FSTC or PID, plus the optional velocity feed-forward."""
        n = len(self.packages)
        sigma = np.zeros((n, 2))
        command = np.zeros((n, 2))
        for params, rows in self._fstc_groups:  # one vectorised call per distinct parameter set
            sigma[rows] = sliding_surface(params, error[rows], error_rate[rows])
            command[rows] = fstc_output(params, sigma[rows])
        for params, rows in self._pid_groups:  # one vectorised call per distinct gain set
            command[rows], self._integral[rows] = pid_command(params, error[rows], error_rate[rows], self._integral[rows], self.period_s)
        if np.any(self.feedforward):
            for i in np.flatnonzero(self.feedforward & (self.kind != "none")):
                command[i] += self.packages[i].reference.velocity(t_s) / self.settings.rim_speed_per_volt_m_per_s
        return sigma, command

    def _fica(self, xy: np.ndarray, reference: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(g_sg, theta_da) per package against its nearest neighbour; (1, 0) where FICA is off."""
        n = len(self.packages)
        if not (np.any(self.fica_on) and n):
            return np.ones(n), np.zeros(n)
        # packages that are not on the floor are placed out of every neighbour's reach
        others_xy = np.concatenate([np.where(self.active[:, None], xy, FAR_AWAY_M), self.obstacles_xy])
        others_w = np.concatenate([self.size_xy[:, 1], self.obstacle_width_m])
        d_cc, theta_cc, _ = nearest_neighbour_inputs(xy, reference, others_xy, others_w, exclude_self=True)
        g, th = fica_inference(self.fica, np.where(np.isfinite(d_cc), d_cc, FAR_AWAY_M), theta_cc)
        return np.where(self.fica_on, g, 1.0), np.where(self.fica_on, th, 0.0)


# -- many runs at once ------------------------------------------------------------------------------
class BatchFloorQuery(Protocol):
    """Footprint queries over P = B x n packages (``omnitwin.model.footprints.BatchFootprints``)."""

    n_wheels: int

    def wheels_under(self, pose_xyyaw: np.ndarray, size_xy: np.ndarray) -> np.ndarray: ...
    def owners(self, sets: np.ndarray, centres_xy: np.ndarray, packages_per_member: int) -> np.ndarray: ...


@dataclass(frozen=True)
class BatchControlOutput:
    """ControlOutput of B members: a leading batch axis on every array; wheel sets as counts."""

    wheel_voltages_v: np.ndarray  # (B, n_wheels)
    wheel_owner: np.ndarray  # (B, n_wheels)
    reference_xy: np.ndarray  # (B, n, 2)
    error_xy: np.ndarray
    sigma_xy: np.ndarray
    command_xy: np.ndarray
    adjusted_xy: np.ndarray
    fica_gain: np.ndarray  # (B, n)
    fica_deflection_rad: np.ndarray  # (B, n)
    wheel_set_sizes: np.ndarray  # (B, n) len of each package's wheel set (0 when uncontrolled)


class BatchConveyorController:
    """B independent ConveyorControllers (same package count, period and FICA sets) in one update.

    Member b's numbers equal ConveyorController's for it alone, bit for bit: every step is the
    same elementwise arithmetic on arrays with a leading batch axis; row-wise reductions (fuzzy
    centre of gravity, FICA's weights) see the same rows. No feed: every package is active.
    """

    def __init__(
        self,
        members: Sequence[Sequence[ControllerConfig]],
        floor: BatchFloorQuery,
        wheel_drive_xy: np.ndarray,
        settings: Sequence[ControllerSettings],
        obstacles: Sequence[Obstacles],
    ) -> None:
        self.b, self.n = len(members), len(members[0])
        self.configs = [c for m in members for c in m]
        self.floor, self.wheel_drive_xy = floor, wheel_drive_xy
        self.period_s = settings[0].control_period_s
        if any(s.control_period_s != self.period_s or s.fica != settings[0].fica for s in settings):
            raise ValueError("batched members need one control period and one FICA parameter set")
        self.fica = settings[0].fica
        self.settings = [settings[i // self.n] for i in range(len(self.configs))]
        self.kind = np.array([c.tracking for c in self.configs]).reshape(self.b, self.n)
        self.fica_on = np.array([c.fica for c in self.configs], dtype=bool).reshape(self.b, self.n)
        self.size_xy = np.array([c.size_xy for c in self.configs], dtype=float).reshape(-1, 2)
        self.obstacles_xy = np.stack([np.asarray(o.centres_xy, float).reshape(-1, 2) for o in obstacles])
        self.obstacle_width_m = np.stack([np.asarray(o.width_m, float).reshape(-1) for o in obstacles])
        fstc = [s.fstc_overrides.get(i % self.n, s.fstc) for i, s in enumerate(self.settings)]
        self._fstc_groups = _row_groups([(p, i) for i, p in enumerate(fstc) if self.configs[i].tracking == "fstc"])
        pid = [s.pid_overrides.get(i % self.n, s.pid) for i, s in enumerate(self.settings)]
        self._pid_groups = _row_groups([(p, i) for i, p in enumerate(pid) if self.configs[i].tracking == "pid"])
        if any(p is None for p, _ in self._pid_groups):
            raise ValueError("a pid package needs PidParams")
        tc = [
            float(p.derivative_filter_s) if c.tracking == "pid" and p is not None else float(f.derivative_filter_s)
            for c, p, f in zip(self.configs, pid, fstc, strict=True)
        ]
        self._alpha = np.array([math.exp(-self.period_s / t) if t > 0 else 0.0 for t in tc]).reshape(self.b, self.n, 1)
        self._previous: np.ndarray | None = None
        self._derivative = np.zeros((self.b, self.n, 2))
        self._integral = np.zeros((self.b * self.n, 2))

    def _references(self, t_s: float, xy: np.ndarray) -> np.ndarray:
        cache: dict = {}
        rows = []
        for i, c in enumerate(self.configs):
            if c.reference is None:
                rows.append(xy.reshape(-1, 2)[i])
                continue
            key = c.reference if getattr(c.reference, "__hash__", None) else id(c.reference)
            if key not in cache:
                cache[key] = c.reference.position(t_s)
            rows.append(cache[key])
        return np.array(rows).reshape(self.b, self.n, 2)

    def _rate(self, error: np.ndarray) -> np.ndarray:
        """FilteredDifferentiator.update, for every package at once."""
        if self._previous is None:
            self._derivative = np.zeros_like(error)
        else:
            raw = (error - self._previous) / self.period_s
            self._derivative = self._alpha * self._derivative + (1.0 - self._alpha) * raw
        self._previous = error.copy()
        return self._derivative

    def update(self, t_s: float, measured_xyyaw: np.ndarray) -> BatchControlOutput:
        b, n = self.b, self.n
        xy = measured_xyyaw[..., :2]
        reference = self._references(t_s, xy)
        error = reference - xy
        rate = self._rate(error)
        sigma, command = self._tracking(t_s, error.reshape(-1, 2), rate.reshape(-1, 2))
        gain, deflection = self._fica(xy, reference)
        adjusted = fica_adjust(gain, deflection, command).reshape(b, n, 2)
        w = self.floor.n_wheels
        sets = self.floor.wheels_under(measured_xyyaw.reshape(-1, 3), self.size_xy)
        sets = np.where((self.kind != "none").reshape(-1, 1), sets, w)
        owner = self.floor.owners(sets, xy.reshape(-1, 2), n)
        voltages = np.zeros((b, w))
        active = owner >= 0
        member, wheel = np.nonzero(active)
        voltages[active] = np.sum(self.wheel_drive_xy[wheel] * adjusted[member, owner[active]], axis=1)
        sizes = (sets < w).sum(axis=1).reshape(b, n)
        shape = (b, n, 2)
        return BatchControlOutput(
            voltages, owner, reference, error, sigma.reshape(shape), command.reshape(shape), adjusted, gain.reshape(b, n), deflection.reshape(b, n), sizes
        )

    def _tracking(self, t_s: float, error: np.ndarray, error_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        sigma = np.zeros_like(error)
        command = np.zeros_like(error)
        for params, rows in self._fstc_groups:
            sigma[rows] = sliding_surface(params, error[rows], error_rate[rows])
            command[rows] = fstc_output(params, sigma[rows])
        for params, rows in self._pid_groups:
            command[rows], self._integral[rows] = pid_command(params, error[rows], error_rate[rows], self._integral[rows], self.period_s)
        for i, c in enumerate(self.configs):
            if c.feedforward and c.tracking != "none":
                command[i] += c.reference.velocity(t_s) / self.settings[i].rim_speed_per_volt_m_per_s
        return sigma, command

    def _fica(self, xy: np.ndarray, reference: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """ConveyorController._fica per member (every package active: none is out of reach)."""
        b, n = self.b, self.n
        others_xy = np.concatenate([xy, self.obstacles_xy], axis=1)
        others_w = np.concatenate([self.size_xy[:, 1].reshape(b, n), self.obstacle_width_m], axis=1)
        m = others_xy.shape[1]
        if m == 0 or (m <= 1 and n <= 1):
            d_cc, theta_cc = np.full((b, n), np.inf), np.zeros((b, n))
        else:
            d_all, theta_all = collision_candidate(xy[:, :, None, :], reference[:, :, None, :], others_xy[:, None], others_w[:, None])
            d_all = d_all.copy()
            d_all[:, np.arange(n), np.arange(n)] = np.inf
            nearest = np.argmin(d_all, axis=2)[..., None]
            d_cc, theta_cc = np.take_along_axis(d_all, nearest, 2)[..., 0], np.take_along_axis(theta_all, nearest, 2)[..., 0]
        g, th = fica_inference(self.fica, np.where(np.isfinite(d_cc), d_cc, FAR_AWAY_M).reshape(-1), theta_cc.reshape(-1))
        on = self.fica_on.reshape(-1)
        return np.where(on, g, 1.0), np.where(on, th, 0.0)


def _row_groups(pairs: list) -> list[tuple]:
    """[(value, row)] -> [(value, rows array)] in first-seen order of the values."""
    groups: dict = {}
    for value, row in pairs:
        groups.setdefault(value, []).append(row)
    return [(value, np.array(rows)) for value, rows in groups.items()]
