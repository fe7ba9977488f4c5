"""The comparison's per-step recorder: what the wheels under each package's true footprint imply.

:class:`ContactCapture` follows the runner's recorder protocol (``begin``, ``log_step``, ``end``).
Per control step and package it records the no-slip velocity the rim speeds imply (by
:func:`omnitwin.model.kinematics.no_slip_twist`, the rule the MuJoCo plant's own slip diagnostic
uses), the contact force from the wheel side (eq. 3 solved for it) and the axle outer products
that give the passive rollers' drag.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from omnitwin.model.kinematics import no_slip_twist


@dataclass
class ContactCapture:
    """Recorder (runner protocol): per step and package, what the wheels under the true footprint imply.

    Fills, per control step, (n,) or (n, 2) rows of:
    ``noslip_velocity_xy``: the least-squares rigid motion of every wheel under the package that
    rolls without slip (:func:`~omnitwin.model.kinematics.no_slip_twist`) [m/s], NaN with no
    wheel under it;
    ``wheel_force_xy``: contact force from the wheel side, eq. 3 [N];
    ``axle_outer``: (n, 2, 2) sum of a_k a_k^T over the wheels under the package (roller drag);
    ``wheel_count``: wheels under the true footprint.
    """

    noslip_velocity_xy: list[np.ndarray] = field(default_factory=list)
    wheel_force_xy: list[np.ndarray] = field(default_factory=list)
    axle_outer: list[np.ndarray] = field(default_factory=list)
    wheel_count: list[np.ndarray] = field(default_factory=list)

    def begin(self, run: Any) -> None:
        s = run.scenario
        self._floor = s.floor
        self._params = run.params
        self._sizes = np.array([[p.body.length_m, p.body.width_m] for p in s.packages], dtype=float).reshape(-1, 2)
        self._prev: tuple[float, np.ndarray] | None = None

    def log_step(self, frame: Any) -> None:
        omega = np.asarray(frame.wheel_speeds_rad_s, dtype=float)
        current = np.asarray(frame.wheel_currents_a, dtype=float)
        if self._prev is not None and frame.t_s > self._prev[0]:
            omega_dot = (omega - self._prev[1]) / (frame.t_s - self._prev[0])
        else:
            omega_dot = np.zeros_like(omega)
        self._prev = (frame.t_s, omega.copy())
        poses = np.asarray(frame.true_xyyaw, dtype=float).reshape(-1, 3)
        if np.all(np.isfinite(poses)) and np.all(np.isfinite(omega)) and np.all(np.isfinite(current)):
            v_fit, force, outer, count = self._rows(poses, omega, current, omega_dot)
        else:  # the last step of a diverged run: nothing to fit, keep the rows aligned with the run's
            n = len(poses)
            v_fit, force, outer, count = np.full((n, 2), np.nan), np.full((n, 2), np.nan), np.zeros((n, 2, 2)), np.zeros(n, dtype=np.int64)
        self.noslip_velocity_xy.append(v_fit)
        self.wheel_force_xy.append(force)
        self.axle_outer.append(outer)
        self.wheel_count.append(count)

    def _rows(self, poses: np.ndarray, omega: np.ndarray, current: np.ndarray, omega_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """One step's rows from the wheels under each true footprint.

        poses: (n, 3) true x [m], y [m], yaw [rad]; omega, current, omega_dot: (W,) wheel speeds
        [rad/s], currents [A] and accelerations [rad/s^2]. Returns (v_fit, force, outer, count).
        """
        floor, p = self._floor, self._params
        r_w, kt, zeta, inertia = p.wheel.radius_m, p.motor.torque_constant_nm_per_a, p.wheel.axle_damping_nm_s_per_rad, p.wheel.inertia_kg_m2
        n = len(poses)
        v_fit = np.full((n, 2), np.nan)
        force = np.zeros((n, 2))
        outer = np.zeros((n, 2, 2))
        count = np.zeros(n, dtype=np.int64)
        for i, idx in enumerate(floor.wheels_under(poses, self._sizes) if n else []):
            count[i] = len(idx)
            if len(idx) == 0:
                continue
            d = floor.wheel_drive_xy[idx]
            a = floor.wheel_axle_xy[idx]
            outer[i] = a.T @ a
            force[i] = d.T @ ((kt * current[idx] - zeta * omega[idx] - inertia * omega_dot[idx]) / r_w)
            # every wheel under the footprint, as the MuJoCo plant's slip diagnostic: one estimator for both engines
            v_fit[i] = no_slip_twist(floor.wheel_xy[idx], d, poses[i, :2], r_w * omega[idx])[:2]
        return v_fit, force, outer, count

    def end(self, result: Any) -> None:
        pass

    def arrays(self) -> dict[str, np.ndarray]:
        """The recorded rows stacked: (T, n, 2), (T, n, 2), (T, n, 2, 2) and (T, n)."""
        return {
            "noslip_velocity_xy": np.asarray(self.noslip_velocity_xy, dtype=float),
            "wheel_force_xy": np.asarray(self.wheel_force_xy, dtype=float),
            "axle_outer": np.asarray(self.axle_outer, dtype=float),
            "wheel_count": np.asarray(self.wheel_count, dtype=np.int64),
        }
