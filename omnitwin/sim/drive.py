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
    """Applies faults and one DriveLimits per member to the commanded voltages, once per control
    step, for B members (a member axis first; one member's (n_wheels,) array when B = 1). Every
    operation is elementwise, so a member's voltages do not depend on the others'."""

    def __init__(
        self,
        limits: DriveLimits,
        rim_speed_per_volt_m_per_s: float,
        control_period_s: float,
        n_wheels: int,
        faults: WheelFaults | None = None,
        members: int = 1,
    ) -> None:
        self.period_s, self.n_wheels = control_period_s, n_wheels
        self.cap_v, self.max_step_v = np.zeros(members), np.zeros(members)
        self.active = np.zeros(members, dtype=bool)
        self.previous = np.zeros((members, n_wheels))
        self.cut = np.zeros((members, n_wheels), dtype=bool)
        self.any_cut = np.zeros(members, dtype=bool)
        for b in range(members):
            self.set_member(b, limits, rim_speed_per_volt_m_per_s, faults)

    def set_member(self, b: int, limits: DriveLimits, rim_speed_per_volt_m_per_s: float, faults: WheelFaults | None = None) -> None:
        """Member b's limits and faults, its drive at rest (a run's start)."""
        k_v = rim_speed_per_volt_m_per_s
        self.cap_v[b] = voltage_cap_v(limits, k_v)
        self.max_step_v[b] = limits.max_rim_accel_m_per_s2 / k_v * self.period_s if limits.max_rim_accel_m_per_s2 > 0 else np.inf
        self.active[b] = limits.active
        self.previous[b] = 0.0
        self.cut[b] = False if faults is None or not faults.any else (faults.dead | faults.seized)
        self.any_cut[b] = bool(self.cut[b].any())

    def apply(self, commanded_v: np.ndarray, members: np.ndarray | None = None) -> np.ndarray:
        """(R, n_wheels) applied voltages [V] for the (R, n_wheels) commanded ones (never modified)
        of the given R members (default: all); (n_wheels,) in and out for one member."""
        single = np.ndim(commanded_v) == 1
        out = np.asarray(commanded_v)[None] if single else np.asarray(commanded_v)
        rows = np.arange(len(out)) if members is None else np.asarray(members, dtype=np.int64)
        cut = self.any_cut[rows]
        if cut.any():
            out = np.where(self.cut[rows], 0.0, out)
        active = self.active[rows]
        if active.any():
            limited = rows[active]
            cap = self.cap_v[limited][:, None]
            clipped = np.clip(out[active], -cap, cap)
            step = self.max_step_v[limited]
            slew = np.isfinite(step)
            if slew.any():
                previous = self.previous[limited[slew]]
                clipped[slew] = previous + np.clip(clipped[slew] - previous, -step[slew][:, None], step[slew][:, None])
            self.previous[limited] = clipped
            if active.all():
                out = clipped
            else:
                out = out.copy()
                out[active] = clipped
        return out[0] if single else out
