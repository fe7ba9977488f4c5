"""The comparison's per-step recorder: what the wheels under each package's true footprint imply.

:class:`ContactCapture` follows the runner's recorder protocol (``begin``, ``log_step``, ``end``).
Per control step and package it records the no-slip velocity the rim speeds imply, the contact
force from the wheel side (eq. 3 solved for it) and the axle outer products that give the
passive rollers' drag.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class ContactCapture:
    """Recorder (runner protocol): per step and package, what the wheels under the true footprint imply.

    Fills, per control step, (n,) or (n, 2) rows of:
    ``noslip_velocity_xy``: the rigid-motion fit of the rim speeds (see module docstring) [m/s],
    NaN when fewer than two wheels (or a rank-deficient set) lie under the package;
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
        self._prev_pose: np.ndarray | None = None

    def log_step(self, frame: Any) -> None:
        floor, p = self._floor, self._params
        r_w, kt, zeta, inertia = p.wheel.radius_m, p.motor.torque_constant_nm_per_a, p.wheel.axle_damping_nm_s_per_rad, p.wheel.inertia_kg_m2
        omega = np.asarray(frame.wheel_speeds_rad_s, dtype=float)
        current = np.asarray(frame.wheel_currents_a, dtype=float)
        if self._prev is not None and frame.t_s > self._prev[0]:
            omega_dot = (omega - self._prev[1]) / (frame.t_s - self._prev[0])
        else:
            omega_dot = np.zeros_like(omega)
        self._prev = (frame.t_s, omega.copy())
        poses = np.asarray(frame.true_xyyaw, dtype=float).reshape(-1, 3)
        if not (np.all(np.isfinite(poses)) and np.all(np.isfinite(omega)) and np.all(np.isfinite(current))):
            # the last step of a diverged run: nothing to fit, keep the rows aligned with the run's
            n = len(poses)
            self.noslip_velocity_xy.append(np.full((n, 2), np.nan))
            self.wheel_force_xy.append(np.full((n, 2), np.nan))
            self.axle_outer.append(np.zeros((n, 2, 2)))
            self.wheel_count.append(np.zeros(n, dtype=np.int64))
            return
        sets = floor.wheels_under(poses, self._sizes) if len(poses) else []
        # The rim-speed fit uses only wheels well inside the footprint: a wheel at the edge may
        # have come under it during the last step (still spinning freely), or touch only partly.
        moved_m = np.zeros(len(poses))
        if self._prev_pose is not None and len(self._prev_pose) == len(poses):
            moved_m = np.hypot(*(poses[:, :2] - self._prev_pose[:, :2]).T)
        self._prev_pose = poses.copy()
        margin = r_w + moved_m
        inner = floor.wheels_under(poses, np.maximum(self._sizes - 2 * margin[:, None], 0.0)) if len(poses) else []
        n = len(poses)
        v_fit = np.full((n, 2), np.nan)
        force = np.zeros((n, 2))
        outer = np.zeros((n, 2, 2))
        count = np.zeros(n, dtype=np.int64)
        for i, idx in enumerate(sets):
            count[i] = len(idx)
            if len(idx) == 0:
                continue
            d = floor.wheel_drive_xy[idx]
            a = floor.wheel_axle_xy[idx]
            outer[i] = a.T @ a
            force[i] = d.T @ ((kt * current[idx] - zeta * omega[idx] - inertia * omega_dot[idx]) / r_w)
            fit = inner[i] if len(inner[i]) >= 3 else idx
            d_fit = floor.wheel_drive_xy[fit]
            rel = floor.wheel_xy[fit] - poses[i, :2]
            rows = np.column_stack([d_fit, d_fit[:, 0] * -rel[:, 1] + d_fit[:, 1] * rel[:, 0]])
            rim = r_w * omega[fit]
            if len(fit) >= 3 and np.linalg.matrix_rank(rows) == 3:
                v_fit[i] = np.linalg.lstsq(rows, rim, rcond=None)[0][:2]
            elif len(fit) >= 2 and np.linalg.matrix_rank(d_fit) == 2:
                v_fit[i] = np.linalg.lstsq(d_fit, rim, rcond=None)[0]
        self.noslip_velocity_xy.append(v_fit)
        self.wheel_force_xy.append(force)
        self.axle_outer.append(outer)
        self.wheel_count.append(count)

    def end(self, result: Any) -> None:
        pass

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "noslip_velocity_xy": np.asarray(self.noslip_velocity_xy, dtype=float),
            "wheel_force_xy": np.asarray(self.wheel_force_xy, dtype=float),
            "axle_outer": np.asarray(self.axle_outer, dtype=float),
            "wheel_count": np.asarray(self.wheel_count, dtype=np.int64),
        }
