"""Faults and drive limits a real conveyor has, as scenario keys ([faults], [limits]).

* Dead motor: no torque and no current (open circuit); the wheel still turns passively.
* Seized wheel: the hub cannot turn.
* Camera dropout: no new frame for a while (omnitwin/sensing.py; policy "hold" or "predict").
* Drive limits, applied to each motor's terminal voltage after the controller (the motor
  drive's firmware, not the control law): voltage saturation; a rim speed limit, as a clamp at
  the no-load voltage of that rim speed; a rim acceleration limit, as a slew-rate limit on the
  voltage of a_max / k_v volts per second (k_v = no-load rim speed per volt).
"""

from __future__ import annotations

import numpy as np

from omnitwin.model.params import DriveLimits


def combine_limits(a: DriveLimits, b: DriveLimits) -> DriveLimits:
    """The tighter of two limit sets, field by field (0 = no limit)."""

    def tighter(x: float, y: float) -> float:
        return min(v for v in (x, y) if v > 0) if (x > 0 or y > 0) else 0.0

    return DriveLimits(*(tighter(getattr(a, f), getattr(b, f)) for f in ("max_voltage_v", "max_rim_speed_m_per_s", "max_rim_accel_m_per_s2")))


class Drive:
    """Applies DriveLimits to the controller's voltages once per control step."""

    def __init__(self, limits: DriveLimits, rim_speed_per_volt_m_per_s: float, control_period_s: float, n_wheels: int) -> None:
        self.limits = limits
        caps = [c for c in (limits.max_voltage_v, limits.max_rim_speed_m_per_s / rim_speed_per_volt_m_per_s if limits.max_rim_speed_m_per_s > 0 else 0.0) if c > 0]
        self.cap_v = min(caps) if caps else np.inf
        self.max_step_v = limits.max_rim_accel_m_per_s2 / rim_speed_per_volt_m_per_s * control_period_s if limits.max_rim_accel_m_per_s2 > 0 else np.inf
        self.previous = np.zeros(n_wheels)

    def apply(self, voltages: np.ndarray) -> np.ndarray:
        if not self.limits.active:
            return voltages
        out = np.clip(voltages, -self.cap_v, self.cap_v)
        if np.isfinite(self.max_step_v):
            out = self.previous + np.clip(out - self.previous, -self.max_step_v, self.max_step_v)
        self.previous = out
        return out


