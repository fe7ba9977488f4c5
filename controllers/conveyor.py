"""The whole floor's controller: tracking (FSTC or PID), FICA, then allocation (eq. 16).

One update per control step: (time, measured poses) -> one commanded voltage per motor. It
never sees velocities, forces or MuJoCo; the floor's footprint queries are injected
(:class:`FloorQuery`, which ``omnitwin.model.floor.Floor`` satisfies). What the motors actually
get is decided after it, by the drive (omnitwin/sim/drive.py).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from controllers.allocation import allocate_wheel_voltages
from controllers.differentiator import FilteredDifferentiator
from controllers.fica import FicaParams, fica_adjust, fica_inference, nearest_neighbour_inputs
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
        if np.any(self.kind == "pid") and self.pid is None:
            raise ValueError("a pid package needs PidParams")

    def _differentiator(self, i: int) -> FilteredDifferentiator:
        tc = self.pid.derivative_filter_s if self.packages[i].tracking == "pid" and self.pid is not None else self.fstc_per_package[i].derivative_filter_s
        return FilteredDifferentiator(self.period_s, float(tc))

    def _refresh(self) -> None:
        """Derive the per-package arrays from the configs and the active mask."""
        self.kind = np.array([p.tracking if self.active[i] else "none" for i, p in enumerate(self.packages)])
        self.fica_on = np.array([p.fica for p in self.packages], dtype=bool) & self.active
        self.feedforward = np.array([p.feedforward for p in self.packages], dtype=bool) & self.active
        groups: dict[FstcParams, list[int]] = {}
        for i, params in enumerate(self.fstc_per_package):
            if self.kind[i] == "fstc":
                groups.setdefault(params, []).append(i)
        self._fstc_groups = [(params, np.array(rows)) for params, rows in groups.items()]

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
        pid_rows = self.kind == "pid"
        if np.any(pid_rows):
            command[pid_rows], self._integral[pid_rows] = pid_command(self.pid, error[pid_rows], error_rate[pid_rows], self._integral[pid_rows], self.period_s)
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
