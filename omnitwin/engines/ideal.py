"""The paper's ideal model: eq. 1-4 with wheels rolling on the package without slip.

Closure: a wheel whose contact point lies under a package's true footprint rolls on it, so its
rim speed equals the drive-direction component of the package velocity (omega_k = d_k . v / r_W);
eliminating the contact forces F_W of eq. 3 gives one linear system per package:

    M v' = (Kt / r_W) sum_j d_j S_j - (zeta / r_W^2) sum_j n_j d_j d_j^T v - mu v - c_r sum_j n_j a_j a_j^T v
    L S_j' = U_j - R S_j - n_j Kb d_j . v / r_W                 (j = the three wheel types)

with M = m I + (I_W / r_W^2) sum_j n_j d_j d_j^T, n_j the number of type-j wheels under the
package, S_j the sum of their currents, U_j the sum of their voltages, a_j the axle direction and
c_r the drag of one passive roller (physical set). Each wheel's own current is S_j / n_j plus a
deviation that decays with L / R independently of the motion. Wheels under no package spin
freely under eq. 3-4. Voltages are held over a step, so every subsystem is linear over the step
and is advanced with its exact zero-order-hold discretisation (matrix exponential), cached per
(n_0, n_1, n_2). Yaw is constant: eq. 1 has no rotational dynamics. Boxes do not collide here;
overlaps are only counted by the metrics.

Faults (omnitwin/faults.py): a dead motor gives no torque and carries no current (open circuit),
but its wheel still rolls with the package (inertia, zeta). A seized hub cannot turn, so no-slip
cannot hold there: the package slides over it and kinetic Coulomb friction mu_c N acts against the
slip along d_j, with N = m g / (wheels under the package) and the sign smoothed over 1 cm/s.
That force is evaluated at the start of each step and held (explicit), a documented approximation.
"""

from __future__ import annotations

import math

import numpy as np

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.freewheel import free_wheel_system, zero_order_hold
from omnitwin.engines.plant import BoxBody, whole_steps
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams


class IdealPlant:
    """Plant protocol implementation of the paper's ideal model (see module docstring)."""

    def __init__(self, floor: Floor, params: ConveyorParams, packages: list[BoxBody], step_s: float, faults: WheelFaults | None = None) -> None:
        self.floor = floor
        self.params = params
        self.step_s = step_s
        self.time_s = 0.0
        self.bodies = packages
        n = len(packages)
        self.mass_kg = np.array([p.mass_kg for p in packages], dtype=float)
        self.size_xy = np.array([p.size_xy for p in packages], dtype=float).reshape(n, 2)
        self.pose = np.array([p.start_xyyaw for p in packages], dtype=float).reshape(n, 3)
        self.velocity = np.zeros((n, 2))
        self.omega = np.zeros(floor.n_wheels)
        self.current = np.zeros(floor.n_wheels)
        self._package_cache: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        m = params.motor
        self._free_phi, self._free_gamma = zero_order_hold(*free_wheel_system(params), step_s)
        self._deviation_decay = math.exp(-step_s * m.resistance_ohm / m.inductance_h)
        drive = floor.module.drive_directions_xy
        axle = floor.module.axle_directions_xy
        self._dd = np.einsum("ji,jk->jik", drive, drive)  # (3, 2, 2) d_j d_j^T
        self._aa = np.einsum("ji,jk->jik", axle, axle)
        self.wheels_under_package: list[np.ndarray] = [np.empty(0, dtype=np.int64)] * n
        self.faults = faults or WheelFaults.none(floor.n_wheels)
        self._live = ~(self.faults.dead | self.faults.seized)
        self._coast_decay = math.exp(-step_s * params.wheel.axle_damping_nm_s_per_rad / params.wheel.inertia_kg_m2)

    # -- the linear system of one package and the wheels rolling on it --------------------------
    def _package_system(self, rolling: tuple[int, ...], live: tuple[int, ...], mass_kg: float) -> tuple[np.ndarray, np.ndarray]:
        """ZOH of one package with `rolling` wheels per type rolling on it, `live` of them driven.

        State: x, y, vx, vy, S_0, S_1, S_2 (sums of live currents); input: U_0..U_2 (sums of live
        voltages), Fx, Fy (external force, e.g. friction from a seized hub).
        """
        key = (rolling, live, mass_kg)
        cached = self._package_cache.get(key)
        if cached is not None:
            return cached
        m, w, f = self.params.motor, self.params.wheel, self.params.friction
        d = self.floor.module.drive_directions_xy
        n_roll = np.asarray(rolling, dtype=float)
        n_live = np.asarray(live, dtype=float)
        sum_dd = np.einsum("j,jik->ik", n_roll, self._dd)
        sum_aa = np.einsum("j,jik->ik", n_roll, self._aa)
        mass = mass_kg * np.eye(2) + (w.inertia_kg_m2 / w.radius_m**2) * sum_dd
        damping = (w.axle_damping_nm_s_per_rad / w.radius_m**2) * sum_dd + f.package_viscous_n_s_per_m * np.eye(2) + w.roller_drag_n_s_per_m * sum_aa
        inv_mass = np.linalg.inv(mass)
        a = np.zeros((7, 7))
        a[0:2, 2:4] = np.eye(2)
        a[2:4, 2:4] = -inv_mass @ damping
        a[2:4, 4:7] = inv_mass @ ((m.torque_constant_nm_per_a / w.radius_m) * d.T)
        a[4:7, 2:4] = -(m.back_emf_v_s_per_rad / (m.inductance_h * w.radius_m)) * n_live[:, None] * d
        a[4:7, 4:7] = -(m.resistance_ohm / m.inductance_h) * np.eye(3)
        b = np.zeros((7, 5))
        b[4:7, 0:3] = np.eye(3) / m.inductance_h
        b[2:4, 3:5] = inv_mass
        result = zero_order_hold(a, b, self.step_s)
        self._package_cache[key] = result
        return result

    def _assign_wheels(self) -> list[np.ndarray]:
        sets = self.floor.wheels_under(self.pose, self.size_xy)
        # a wheel under two overlapping footprints rolls with the package whose centre is nearer
        owner = self.floor.wheel_owners(sets, self.pose[:, :2])
        return [idx[owner[idx] == p] for p, idx in enumerate(sets)]

    def _advance(self, voltages: np.ndarray) -> None:
        m = self.params.motor
        sets = self._assign_wheels()
        under = np.zeros(self.floor.n_wheels, dtype=bool)
        for idx in sets:
            under[idx] = True
        # free, driven wheels: exact 2x2 update of eq. 3-4, vectorised
        free = ~under & self._live
        state = np.stack([self.omega[free], self.current[free]])
        new = self._free_phi @ state + self._free_gamma @ voltages[free][None]
        self.omega[free], self.current[free] = new[0], new[1]
        if self.faults.any:
            # open circuit: a dead free wheel coasts under zeta alone (exact); a seized hub stands
            dead_free = ~under & self.faults.dead
            self.omega[dead_free] *= self._coast_decay
            self.omega[self.faults.seized] = 0.0
        types = self.floor.wheel_type
        r_w = self.params.wheel.radius_m
        gravity = 9.81
        for p, idx in enumerate(sets):
            seized = idx[self.faults.seized[idx]]
            rolling = idx[~self.faults.seized[idx]]
            live = idx[self._live[idx]]
            t_live = types[live]
            n_live = np.bincount(t_live, minlength=3)
            counts_roll = tuple(int(c) for c in np.bincount(types[rolling], minlength=3))
            phi, gamma = self._package_system(counts_roll, tuple(int(c) for c in n_live), float(self.mass_kg[p]))
            n_j = np.maximum(n_live, 1)
            s = np.bincount(t_live, weights=self.current[live], minlength=3)
            u = np.bincount(t_live, weights=voltages[live], minlength=3)
            deviation = self.current[live] - (s / n_j)[t_live]
            force = np.zeros(2)
            if len(seized):
                normal = self.mass_kg[p] * gravity / len(idx)
                drive = self.floor.wheel_drive_xy[seized]
                slip = drive @ self.velocity[p]
                force = -self.params.friction.contact_friction * normal * (np.tanh(slip / 0.01) @ drive)
            x = np.concatenate([self.pose[p, :2], self.velocity[p], s])
            x = phi @ x + gamma @ np.concatenate([u, force])
            self.pose[p, :2], self.velocity[p] = x[0:2], x[2:4]
            target = (voltages[live] - (u / n_j)[t_live]) / m.resistance_ohm
            deviation = self._deviation_decay * deviation + (1.0 - self._deviation_decay) * target
            self.current[live] = (x[4:7] / n_j)[t_live] + deviation
            self.omega[rolling] = self.floor.wheel_drive_xy[rolling] @ self.velocity[p] / r_w
        self.wheels_under_package = sets
        self.time_s += self.step_s

    # -- Plant protocol ---------------------------------------------------------------------------
    def step(self, wheel_voltages_v: np.ndarray, duration_s: float) -> None:
        for _ in range(whole_steps(duration_s, self.step_s)):
            self._advance(wheel_voltages_v)

    def place_package(self, i: int, xyyaw: tuple[float, float, float]) -> None:
        self.pose[i] = xyyaw
        self.velocity[i] = 0.0

    def package_poses(self) -> np.ndarray:
        return self.pose.copy()

    def package_velocities(self) -> np.ndarray:
        return self.velocity.copy()

    def wheel_speeds_rad_s(self) -> np.ndarray:
        return self.omega.copy()

    def wheel_currents_a(self) -> np.ndarray:
        return self.current.copy()

    def diagnostics(self) -> dict[str, np.ndarray]:
        return {"wheels_under_count": np.array([len(s) for s in self.wheels_under_package])}

    def warning_count(self) -> int:
        return 0  # exact discretisation: nothing to warn about

    def warning_message(self) -> str | None:
        return None

    def close(self) -> None:
        self._package_cache.clear()
