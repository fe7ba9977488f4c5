"""PID baseline on each axis of the position error.

The paper gives no gains. Tuning rule: SIMC (Skogestad 2003) for an integrating plant with a lag,
G(s) = k_v / (s (tau s + 1)): with no slip the package speed follows the wheel voltage as
v = k_v u, k_v = r_W / (Kb + R zeta / Kt) = 0.609 m/s per V, and tau = m / mu = 20 ms (paper set).
With closed-loop time constant tau_c: Kp = 1 / (k_v (tau_c + theta)), Ti = 4 (tau_c + theta),
Td = tau, where theta is half the control period. tau_c = 0.25 s. The output saturates at the
FSTC's +-10 V so both controllers have the same authority; the integral is frozen while the
output is saturated (conditional integration, against wind-up).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PidParams:
    kp_v_per_m: float
    ki_v_per_m_s: float
    kd_v_s_per_m: float
    output_limit_v: float = 10.0
    derivative_filter_s: float = 0.05

    def __post_init__(self) -> None:
        for name in ("kp_v_per_m", "ki_v_per_m_s", "kd_v_s_per_m"):
            if getattr(self, name) < 0:
                raise ValueError(f"PidParams.{name} must be >= 0")
        if self.output_limit_v <= 0:
            raise ValueError("PidParams.output_limit_v must be > 0")

    @classmethod
    def simc(
        cls,
        speed_gain_m_per_s_per_v: float,
        lag_s: float,
        control_period_s: float,
        closed_loop_time_constant_s: float = 0.25,
    ) -> PidParams:
        delay = 0.5 * control_period_s
        kp = 1.0 / (speed_gain_m_per_s_per_v * (closed_loop_time_constant_s + delay))
        ti = 4.0 * (closed_loop_time_constant_s + delay)
        return cls(kp_v_per_m=kp, ki_v_per_m_s=kp / ti, kd_v_s_per_m=kp * lag_s)


def pid_command(params: PidParams, error_xy: np.ndarray, error_rate_xy: np.ndarray, integral_xy: np.ndarray, period_s: float) -> tuple[np.ndarray, np.ndarray]:
    """One PID update per axis: ((n, 2) command u* [V], (n, 2) new integral of e [m s]).

    The output saturates at +-output_limit_v; while it does, the integral is frozen
    (conditional integration)."""
    raw = params.kp_v_per_m * error_xy + params.ki_v_per_m_s * integral_xy + params.kd_v_s_per_m * error_rate_xy
    saturated = np.abs(raw) >= params.output_limit_v
    integral = integral_xy + np.where(saturated, 0.0, error_xy * period_s)
    return np.clip(raw, -params.output_limit_v, params.output_limit_v), integral
