"""The motor drives: the one place where commanded voltages become applied voltages.

A real drive's firmware sits between the control law and the motor. Here it applies, once per
control step and in this order:

* faults: a dead or a seized motor gets 0 V (a dead motor is open-circuit: the plants also carry
  no current through it; a seized hub cannot turn);
* voltage saturation, ``max_voltage_v``;
* a rim speed limit, as a clamp at the no-load voltage of that rim speed (``max_rim_speed_m_per_s
  / k_v``, k_v = no-load rim speed per volt, ``ConveyorParams.rim_speed_per_volt_m_per_s``);
* a rim acceleration limit, as a slew-rate limit on the voltage of a_max / k_v volts per second.

The limits are one :class:`~omnitwin.model.params.DriveLimits`: the parameter set's own, tightened
by the scenario's ``[limits]`` table (:func:`combine_limits`). Controllers and plants never clip.
"""

from __future__ import annotations

import numpy as np

from omnitwin.engines.faults import WheelFaults
from omnitwin.model.params import DriveLimits, combine_limits, voltage_cap_v

__all__ = ["Drive", "combine_limits", "voltage_cap_v"]  # the limits' arithmetic lives with DriveLimits (model/params.py)


class Drive:
    """Applies faults and one DriveLimits to the commanded voltages, once per control step."""

    def __init__(
        self, limits: DriveLimits, rim_speed_per_volt_m_per_s: float, control_period_s: float, n_wheels: int, faults: WheelFaults | None = None
    ) -> None:
        self.limits = limits
        k_v = rim_speed_per_volt_m_per_s
        self.cap_v = voltage_cap_v(limits, k_v)
        self.max_step_v = limits.max_rim_accel_m_per_s2 / k_v * control_period_s if limits.max_rim_accel_m_per_s2 > 0 else np.inf
        self.previous = np.zeros(n_wheels)
        self.cut = None if faults is None or not faults.any else (faults.dead | faults.seized)

    def apply(self, commanded_v: np.ndarray) -> np.ndarray:
        """(n_wheels,) applied voltages [V] for the (n_wheels,) commanded ones (never modified)."""
        out = commanded_v if self.cut is None else np.where(self.cut, 0.0, commanded_v)
        if not self.limits.active:
            return out
        out = np.clip(out, -self.cap_v, self.cap_v)
        if np.isfinite(self.max_step_v):
            out = self.previous + np.clip(out - self.previous, -self.max_step_v, self.max_step_v)
        self.previous = out
        return out
