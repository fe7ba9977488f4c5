"""The whole floor's controller: tracking (FSTC or PID), FICA, then allocation (eq. 16).

One update per control step: (time, measured poses) -> one voltage per motor. It never sees
velocities, forces or MuJoCo; the footprint query is injected as a function.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from controllers.allocation import allocate_wheel_voltages
from controllers.differentiator import FilteredDifferentiator
from controllers.fica import FicaParams, fica_adjust, fica_inference, nearest_neighbour_inputs
from controllers.fstc import FstcParams, fstc_output, sliding_surface
from controllers.pid import PidParams

TRACKING_KINDS = ("fstc", "pid", "none")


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


@dataclass
class ControlOutput:
    wheel_voltages_v: np.ndarray  # (n_wheels,)
    wheel_owner: np.ndarray  # (n_wheels,), package index or -1
    reference_xy: np.ndarray  # (n, 2) B(t)
    error_xy: np.ndarray  # (n, 2) e = B(t) - measured
    sigma_xy: np.ndarray  # (n, 2) sliding surface (FSTC); zeros otherwise
    command_xy: np.ndarray  # (n, 2) u* from the tracking controller [V]
    adjusted_xy: np.ndarray  # (n, 2) u_c after FICA [V]
    fica_gain: np.ndarray  # (n,) g_sg
    fica_deflection_rad: np.ndarray  # (n,) theta_da
    wheel_sets: list[np.ndarray] = field(default_factory=list)


class ConveyorController:
    def __init__(
        self,
        packages: Sequence[ControllerConfig],
        control_period_s: float,
        wheels_under: Callable[[np.ndarray, np.ndarray], list[np.ndarray]],
        wheel_xy: np.ndarray,
        wheel_drive_xy: np.ndarray,
        speed_gain_m_per_s_per_v: float,
        fstc: FstcParams = FstcParams(),
        pid: PidParams | None = None,
        fica: FicaParams = FicaParams(),
        obstacles_xy: np.ndarray | None = None,
        obstacle_width_m: np.ndarray | None = None,
        max_voltage_v: float = 0.0,
        fstc_overrides: dict[int, FstcParams] | None = None,
    ) -> None:
        self.packages = list(packages)
        self.period_s = control_period_s
        self.wheels_under = wheels_under
        self.wheel_xy = wheel_xy
        self.wheel_drive_xy = wheel_drive_xy
        self.speed_gain = speed_gain_m_per_s_per_v
        self.fstc_per_package = [(fstc_overrides or {}).get(i, fstc) for i in range(len(self.packages))]
        self.pid = pid
        self.fica = fica
        self.obstacles_xy = np.zeros((0, 2)) if obstacles_xy is None else np.asarray(obstacles_xy, float)
        self.obstacle_width_m = np.zeros(0) if obstacle_width_m is None else np.asarray(obstacle_width_m, float)
        self.max_voltage_v = max_voltage_v
        n = len(self.packages)
        self.active = np.ones(n, dtype=bool)
        self.size_xy = np.array([p.size_xy for p in self.packages], dtype=float).reshape(n, 2)
        self._diffs = [self._differentiator(i) for i in range(n)]
        self._integral = np.zeros((n, 2))
        self._refresh()
        if np.any(self.kind == "pid") and pid is None:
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
        reference = np.array([p.reference.position(t_s) if p.reference is not None and self.active[i] else xy[i] for i, p in enumerate(self.packages)]).reshape(n, 2)
        error = reference - xy
        error_rate = np.stack([d.update(error[i]) for i, d in enumerate(self._diffs)]) if n else np.zeros((0, 2))
        sigma = np.zeros((n, 2))
        command = np.zeros((n, 2))
        for params, rows in self._fstc_groups:  # one vectorised call per distinct parameter set
            sigma[rows] = sliding_surface(params, error[rows], error_rate[rows])
            command[rows] = fstc_output(params, sigma[rows])
        pid_rows = self.kind == "pid"
        if np.any(pid_rows):
            p = self.pid
            raw = p.kp_v_per_m * error[pid_rows] + p.ki_v_per_m_s * self._integral[pid_rows] + p.kd_v_s_per_m * error_rate[pid_rows]
            saturated = np.abs(raw) >= p.output_limit_v
            self._integral[pid_rows] += np.where(saturated, 0.0, error[pid_rows] * self.period_s)
            command[pid_rows] = np.clip(raw, -p.output_limit_v, p.output_limit_v)
        if np.any(self.feedforward):
            for i in np.flatnonzero(self.feedforward & (self.kind != "none")):
                command[i] += self.packages[i].reference.velocity(t_s) / self.speed_gain
        gain = np.ones(n)
        deflection = np.zeros(n)
        if np.any(self.fica_on) and n:
            # packages that are not on the floor are placed out of every neighbour's reach
            others_xy = np.concatenate([np.where(self.active[:, None], xy, 1e9), self.obstacles_xy])
            others_w = np.concatenate([self.size_xy[:, 1], self.obstacle_width_m])
            d_cc, theta_cc, _ = nearest_neighbour_inputs(xy, reference, others_xy, others_w, exclude_self=True)
            g, th = fica_inference(self.fica, np.where(np.isfinite(d_cc), d_cc, 1e9), theta_cc)
            gain = np.where(self.fica_on, g, 1.0)
            deflection = np.where(self.fica_on, th, 0.0)
        adjusted = fica_adjust(gain, deflection, command)
        controlled = self.kind != "none"
        wheel_sets_all = self.wheels_under(measured_xyyaw, self.size_xy) if n else []
        wheel_sets = [w if controlled[i] else np.empty(0, dtype=np.int64) for i, w in enumerate(wheel_sets_all)]
        voltages, owner = allocate_wheel_voltages(adjusted, wheel_sets, self.wheel_drive_xy, self.wheel_xy, xy, self.max_voltage_v)
        return ControlOutput(voltages, owner, reference, error, sigma, command, adjusted, gain, deflection, wheel_sets)
