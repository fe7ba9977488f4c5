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
    ) -> "PidParams":
        delay = 0.5 * control_period_s
        kp = 1.0 / (speed_gain_m_per_s_per_v * (closed_loop_time_constant_s + delay))
        ti = 4.0 * (closed_loop_time_constant_s + delay)
        return cls(kp_v_per_m=kp, ki_v_per_m_s=kp / ti, kd_v_s_per_m=kp * lag_s)
