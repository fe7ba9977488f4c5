"""Traction and drive limits, the drives' model, and time-optimal lower bounds. Pure numpy.

Drives (:class:`WheelMotorModel`, eq. 3-4): for a rim speed u, rim acceleration a_r and contact
force f, omega = u / r_W, i = (zeta omega + I_W a_r / r_W + f r_W) / Kt and
V = Kb omega + R i + L di/dt with di/dt ~ zeta a_r / (r_W Kt) (the jerk terms, I_W and the
force's own rate, are dropped: below 5 % of the voltage at the accelerations used).

Traction: a package of mass m resting on n_w wheels puts N = m g / n_w on each (flat floor,
equal shares: the footprint query cannot see the load distribution). A wheel can push only along
its drive direction (its rollers are free along the axle), up to mu_c N. So a commanded
acceleration (a, alpha) is transmissible without slip iff the least-norm wheel forces
f = pinv(G^T) (m a, I alpha) satisfy |f_k| <= mu_c m g / n_w for every wheel.

Bounds (for reporting beside measured convergence times):
* :func:`time_optimal_bound_s`: earliest T at which a point mass starting at rest with
  |a| <= a_max and speed <= v_cap can be within `tolerance_m` of a moving reference B(T):
  reach(T) >= |B(T) - p0| - tolerance. Reach is bang(accelerate)-coast:
  a T^2 / 2 for T <= v_cap / a, else v_cap T - v_cap^2 / (2 a). Any controller's convergence
  time (error stays < tolerance from then on) is at least this. With drive directions given, the
  speed cap is direction-aware: a box moving along e has rim speeds |d_j . e| |v|, so the box can
  go rim_cap / max_j |d_j . e| along e (straight-line motion; the bound ignores curved paths).
* :func:`linear_reach_bound_s`: the same question for a linear, zero-order-hold system
  x[k+1] = Phi x[k] + Gamma u[k], |u_j| <= u_max_j (e.g. eq. 1-4 with the paper's +-10 V): the
  support function of the reachable set in the direction of the target is the largest distance
  reachable along it; the target is reachable only if that covers the distance (a necessary
  condition, so a valid lower bound).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

GRAVITY_M_PER_S2 = 9.81


def check_finite_fields(obj: DataclassInstance, positive: tuple[str, ...] = (), non_negative: tuple[str, ...] = (), fraction: tuple[str, ...] = ()) -> None:
    for f in fields(obj):
        v = getattr(obj, f.name)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            continue
        if not math.isfinite(v):
            raise ValueError(f"{type(obj).__name__}.{f.name} must be finite, got {v!r}")
    for name in positive:
        if not getattr(obj, name) > 0:
            raise ValueError(f"{type(obj).__name__}.{name} must be > 0, got {getattr(obj, name)!r}")
    for name in non_negative:
        if not getattr(obj, name) >= 0:
            raise ValueError(f"{type(obj).__name__}.{name} must be >= 0, got {getattr(obj, name)!r}")
    for name in fraction:
        if not 0 < getattr(obj, name) <= 1:
            raise ValueError(f"{type(obj).__name__}.{name} must be in (0, 1], got {getattr(obj, name)!r}")


@dataclass(frozen=True)
class WheelMotorModel:
    """What the controller knows of the drives: eq. 3-4 constants, traction, drive limits."""

    resistance_ohm: float
    inductance_h: float
    back_emf_v_s_per_rad: float
    torque_constant_nm_per_a: float
    wheel_radius_m: float
    wheel_inertia_kg_m2: float
    axle_damping_nm_s_per_rad: float
    contact_friction: float
    max_voltage_v: float = 0.0  # 0 = none
    max_rim_speed_m_per_s: float = 0.0  # 0 = none
    max_rim_accel_m_per_s2: float = 0.0  # 0 = none
    package_drag_n_s_per_m: float = 0.0  # viscous load at the package centre (mu of eq. 1), feed-forward only
    gravity_m_per_s2: float = GRAVITY_M_PER_S2

    def __post_init__(self) -> None:
        check_finite_fields(
            self,
            positive=(
                "resistance_ohm",
                "inductance_h",
                "back_emf_v_s_per_rad",
                "torque_constant_nm_per_a",
                "wheel_radius_m",
                "wheel_inertia_kg_m2",
                "contact_friction",
                "gravity_m_per_s2",
            ),
            non_negative=("axle_damping_nm_s_per_rad", "max_voltage_v", "max_rim_speed_m_per_s", "max_rim_accel_m_per_s2", "package_drag_n_s_per_m"),
        )

    @property
    def rim_speed_per_volt_m_per_s(self) -> float:
        """No-load steady state: V = (Kb + R zeta / Kt) omega."""
        return self.wheel_radius_m / (self.back_emf_v_s_per_rad + self.resistance_ohm * self.axle_damping_nm_s_per_rad / self.torque_constant_nm_per_a)

    @property
    def voltage_cap_v(self) -> float:
        caps = [c for c in (self.max_voltage_v, self.max_rim_speed_m_per_s / self.rim_speed_per_volt_m_per_s) if c > 0]
        return min(caps) if caps else math.inf

    def rim_speed_cap_m_per_s(self, default: float) -> float:
        caps = [c for c in (self.max_rim_speed_m_per_s, self.max_voltage_v * self.rim_speed_per_volt_m_per_s) if c > 0]
        return min(caps) if caps else default

    def voltage(self, rim_speed_m_per_s: np.ndarray, rim_accel_m_per_s2: np.ndarray, force_n: np.ndarray, inductance: bool = True) -> np.ndarray:
        """Terminal voltage [V] for rim speed, rim acceleration and contact force (module doc, step 7)."""
        r, kt = self.wheel_radius_m, self.torque_constant_nm_per_a
        omega = np.asarray(rim_speed_m_per_s) / r
        alpha = np.asarray(rim_accel_m_per_s2) / r
        current = (self.axle_damping_nm_s_per_rad * omega + self.wheel_inertia_kg_m2 * alpha + np.asarray(force_n) * r) / kt
        v = self.back_emf_v_s_per_rad * omega + self.resistance_ohm * current
        if inductance:
            v = v + self.inductance_h * self.axle_damping_nm_s_per_rad * alpha / kt
        return v

    def voltage_coefficients(self, inductance: bool = True) -> tuple[float, float, float]:
        """V = c_u u + c_a a + c_f f (linear in rim speed, rim acceleration, force)."""
        r, kt, rr = self.wheel_radius_m, self.torque_constant_nm_per_a, self.resistance_ohm
        c_u = (self.back_emf_v_s_per_rad + rr * self.axle_damping_nm_s_per_rad / kt) / r
        c_a = (rr * self.wheel_inertia_kg_m2 / kt + (self.inductance_h * self.axle_damping_nm_s_per_rad / kt if inductance else 0.0)) / r
        c_f = rr * r / kt
        return c_u, c_a, c_f


def wheel_force_share_n(mass_kg: float, n_wheels: int, contact_friction: float, gravity_m_per_s2: float = GRAVITY_M_PER_S2) -> float:
    """mu_c m g / n_w: the largest force one wheel can transmit along its drive direction [N]."""
    return contact_friction * mass_kg * gravity_m_per_s2 / max(n_wheels, 1)


def traction_scale(forces_n: np.ndarray, share_n: float) -> float:
    """Largest s in [0, 1] with |s f_k| <= share for every wheel."""
    peak = float(np.max(np.abs(forces_n))) if len(forces_n) else 0.0
    return 1.0 if peak <= share_n or peak == 0.0 else share_n / peak


def reach_distance_m(t_s: np.ndarray | float, accel_m_per_s2: float, speed_cap_m_per_s: float) -> np.ndarray:
    """Largest distance [m] covered from rest in time t under |a| <= a, |v| <= v_cap."""
    t = np.asarray(t_s, dtype=float)
    t_ramp = speed_cap_m_per_s / accel_m_per_s2
    return np.where(t <= t_ramp, 0.5 * accel_m_per_s2 * t**2, speed_cap_m_per_s * t - speed_cap_m_per_s**2 / (2 * accel_m_per_s2))


def direction_speed_cap(rim_cap_m_per_s: float, direction_xy: np.ndarray, drive_directions_xy: np.ndarray | None) -> float:
    """Box speed along a direction at which the fastest wheel reaches the rim cap."""
    if drive_directions_xy is None:
        return rim_cap_m_per_s
    e = np.asarray(direction_xy, dtype=float)
    norm = float(np.hypot(*e))
    if norm == 0.0:
        return rim_cap_m_per_s
    worst = float(np.max(np.abs(np.asarray(drive_directions_xy, dtype=float) @ (e / norm))))
    return rim_cap_m_per_s / worst


def time_optimal_bound_s(
    start_xy: np.ndarray,
    reference_xy: Callable[[float], np.ndarray],
    accel_limit_m_per_s2: float,
    speed_cap_m_per_s: float,
    tolerance_m: float = 0.1,
    horizon_s: float = 60.0,
    step_s: float = 1e-3,
    drive_directions_xy: np.ndarray | None = None,
) -> float | None:
    """Earliest time [s] a start at rest can be within tolerance of the reference (None: never
    within the horizon). speed_cap is a rim speed cap when drive_directions_xy is given (see module doc)."""
    if not (accel_limit_m_per_s2 > 0 and speed_cap_m_per_s > 0 and step_s > 0):
        raise ValueError("accel limit, speed cap and step must be > 0")
    p0 = np.asarray(start_xy, dtype=float)
    for t in np.arange(0.0, horizon_s + step_s / 2, step_s):
        gap = np.asarray(reference_xy(float(t)), dtype=float) - p0
        dist = float(np.hypot(*gap))
        if dist <= tolerance_m:
            return float(t)
        cap = direction_speed_cap(speed_cap_m_per_s, gap, drive_directions_xy)
        if float(reach_distance_m(t, accel_limit_m_per_s2, cap)) >= dist - tolerance_m:
            return float(t)
    return None


def linear_reach_bound_s(
    phi: np.ndarray,
    gamma: np.ndarray,
    x0: np.ndarray,
    position_rows: tuple[int, int],
    reference_xy: Callable[[float], np.ndarray],
    input_limits: np.ndarray,
    step_s: float,
    tolerance_m: float = 0.1,
    horizon_s: float = 5.0,
) -> float | None:
    """Lower bound [s] on reaching within tolerance of B(t) for x+ = Phi x + Gamma u, |u_j| <= lim_j.

    At step k the position is C Phi^k x0 + sum_i C Phi^(k-1-i) Gamma u_i; along a unit direction e
    its largest value is e.C Phi^k x0 + sum_i sum_j lim_j |e.C Phi^(k-1-i) Gamma_j|. The target is
    reachable at k only if that, taken along e = direction from the free response to the target,
    reaches the target's distance minus the tolerance.
    """
    c = np.zeros((2, phi.shape[0]))
    c[0, position_rows[0]] = 1.0
    c[1, position_rows[1]] = 1.0
    lim = np.asarray(input_limits, dtype=float)
    n_steps = round(horizon_s / step_s)
    # impulse responses M_i = C Phi^i Gamma (2 x m), accumulated as we go
    free = np.asarray(x0, dtype=float).copy()
    responses: list[np.ndarray] = []
    power_gamma = gamma.copy()
    for k in range(n_steps + 1):
        t = k * step_s
        target = np.asarray(reference_xy(t), dtype=float)
        p_free = c @ free
        gap = target - p_free
        dist = float(np.hypot(*gap))
        if dist <= tolerance_m:
            return t
        if responses:
            e = gap / dist
            stack = np.stack(responses)  # (k, 2, m)
            support = float(np.sum(np.abs(np.einsum("d,kdm->km", e, stack)) * lim))
            if support >= dist - tolerance_m:
                return t
        responses.append(c @ power_gamma)
        power_gamma = phi @ power_gamma
        free = phi @ free
    return None
