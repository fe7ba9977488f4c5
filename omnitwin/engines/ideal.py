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

Members: one :class:`IdealPlant` steps B runs of one floor together (a single run is B = 1), one
vectorised call per stage. Member b evolves as it would alone, bit for bit: every operation is
elementwise along the member axis, and the few reductions see each member's numbers in the same
order whatever B is:

* sums of currents and voltages per wheel type: one ``np.bincount`` over (package, type) keys,
  each key's wheels in ascending order (bincount adds sequentially);
* the 7-state ZOH update of every package: stacked ``matmul`` of its (7, 7) and (7, 5) matrices,
  one gemv per package;
* the rolling wheels' speeds ``D_rolling @ v``: gemv results depend on the row count, so packages
  are grouped by their number of rolling wheels and each group is one stacked call of that size;
* free wheels: the 2 x 2 ZOH written out elementwise, on the wheels not at rest, found from a kept
  set of wheels that may be awake and the voltages' support, without a pass over the (B, n_wheels)
  floor (with faults, one pass a step: a dead wheel coasts, a seized one is held).

tests/test_batch.py compares every logged array and the metrics of B members with == against the
same members run one at a time.
"""

from __future__ import annotations

import math

import numpy as np

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.freewheel import free_wheel_system, zero_order_hold
from omnitwin.engines.plant import BoxBody, whole_steps
from omnitwin.model.floor import Floor
from omnitwin.model.footprints import FootprintIndex
from omnitwin.model.params import ConveyorParams

GRAVITY_M_S2 = 9.81


class HeldVoltages:
    """The voltages held over a step, as B x n_wheels values without a (B, n_wheels) array: rows
    (R, n_wheels), the member of each row (members (R,), -1: ignored; None: row b is member b),
    and optionally a support (row, wheel) outside which every voltage is 0 V. A member of no row
    has 0 V. Its lookups cost what the wheels looked up cost, not the floor. Wheels are flat
    indices, member x n_wheels + wheel."""

    def __init__(
        self, rows: np.ndarray, n_members: int, n_wheels: int, members: np.ndarray | None = None, support: tuple[np.ndarray, np.ndarray] | None = None
    ) -> None:
        wrong = (
            rows.ndim != 2 or rows.shape[1] != n_wheels or (members is None and len(rows) != n_members) or (members is not None and len(members) != len(rows))
        )
        if wrong:
            raise ValueError(
                f"voltages of shape {rows.shape} for {n_members} members of {n_wheels} wheels" + ("" if members is None else f" in {len(members)} rows")
            )
        self.rows, self.support, self.width = np.ascontiguousarray(rows), support, rows.shape[1]
        self.members = None if members is None else np.asarray(members, dtype=np.int64)
        self.row_of = None
        if self.members is not None:
            self.row_of = np.full(n_members, -1, dtype=np.int64)
            given = self.members >= 0
            self.row_of[self.members[given]] = np.flatnonzero(given)

    def at(self, flat: np.ndarray) -> np.ndarray:
        """The voltages of the given flat wheel indices."""
        values = self.rows.reshape(-1)
        if self.row_of is None:
            return values[flat]
        row = self.row_of[flat // self.width]
        return np.where(row >= 0, values[np.maximum(row, 0) * self.width + flat % self.width], 0.0)

    def nonzero(self) -> np.ndarray:
        """The flat indices of every voltage that is not 0 V (NaN included), each once."""
        w = self.width
        if self.support is not None:
            row, wheel = self.support
            keep = self.rows[row, wheel] != 0.0
            row, wheel = row[keep], wheel[keep]
        else:
            row, wheel = np.divmod(np.flatnonzero(self.rows), w)
        if self.members is not None:
            member = self.members[row]
            given = member >= 0
            row, wheel = member[given], wheel[given]
        return row * w + wheel


class IdealModel:
    """One parameter set's discretised eq. 1-4 at step_s: the free wheels' 2 x 2 ZOH and, cached per
    (rolling, live, mass), the ZOH of a package with the wheels rolling on it."""

    def __init__(self, floor: Floor, params: ConveyorParams, step_s: float) -> None:
        self.floor, self.params, self.step_s = floor, params, step_s
        self.cache: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        m = params.motor
        self.free_phi, self.free_gamma = zero_order_hold(*free_wheel_system(params), step_s)
        self.deviation_decay = math.exp(-step_s * m.resistance_ohm / m.inductance_h)
        self.coast_decay = math.exp(-step_s * params.wheel.axle_damping_nm_s_per_rad / params.wheel.inertia_kg_m2)
        drive = floor.module.drive_directions_xy
        axle = floor.module.axle_directions_xy
        self._dd = np.einsum("ji,jk->jik", drive, drive)  # (3, 2, 2) d_j d_j^T
        self._aa = np.einsum("ji,jk->jik", axle, axle)

    # -- the linear system of one package and the wheels rolling on it --------------------------
    def package_system(self, rolling: tuple[int, ...], live: tuple[int, ...], mass_kg: float) -> tuple[np.ndarray, np.ndarray]:
        """ZOH of one package with `rolling` wheels per type rolling on it, `live` of them driven.

        State: x, y, vx, vy, S_0, S_1, S_2 (sums of live currents); input: U_0..U_2 (sums of live
        voltages), Fx, Fy (external force, e.g. friction from a seized hub).
        """
        key = (rolling, live, mass_kg)
        cached = self.cache.get(key)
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
        self.cache[key] = result
        return result


class IdealPlant:
    """B members x n packages of the ideal model on one floor; arrays are (B, n, ...) or (B, n_wheels)."""

    def __init__(
        self,
        floor: Floor,
        params: list[ConveyorParams],
        packages: list[list[BoxBody]],
        step_s: float,
        faults: list[WheelFaults] | None = None,
    ) -> None:
        b, n, w = len(packages), len(packages[0]) if packages else 0, floor.n_wheels
        if b < 1 or any(len(p) != n for p in packages) or len(params) != b:
            raise ValueError("every member needs the same number of packages and one parameter set")
        self.floor, self.step_s, self.time_s = floor, step_s, 0.0
        self.members, self.n = b, n
        faults = faults or [WheelFaults.none(w)] * b
        # one IdealModel per distinct parameter set: its ZOH matrices and caches, shared
        self._models: list[IdealModel] = []
        self.model_of = np.array([self._model_index(p) for p in params], dtype=np.int64)
        self.starts = [np.array([box.start_xyyaw for box in member], dtype=float).reshape(n, 3) for member in packages]
        flat = [box for member in packages for box in member]
        self.mass_kg = np.array([box.mass_kg for box in flat], dtype=float)
        self.size_xy = np.array([box.size_xy for box in flat], dtype=float).reshape(b * n, 2)
        self.pose = np.array([box.start_xyyaw for box in flat], dtype=float).reshape(b * n, 3)
        self.velocity = np.zeros((b * n, 2))
        self.omega = np.zeros((b, w))
        self.current = np.zeros((b, w))
        self.awake = np.zeros((b, w), dtype=bool)  # omega or current not exactly 0 (_wake)
        self._maybe_awake = np.zeros(0, dtype=np.int64)  # flat (member, wheel) indices, a superset of awake's (_free_wheels)
        self._mark = np.zeros((b, w), dtype=bool)  # scratch, all False between uses
        self._where = np.zeros((b, w), dtype=np.int64)  # scratch of _distinct (its values are only read where just written)
        self.dead = np.stack([f.dead for f in faults])
        self.seized = np.stack([f.seized for f in faults])
        self.live = ~(self.dead | self.seized)
        self.any_faults = any(f.any for f in faults)
        # the floor's own index (the controllers' queries use it too: one pose, one answer)
        self.footprints = floor.footprint_index(self.size_xy) if len(flat) else FootprintIndex(floor, 0.5)
        self.member_of = np.repeat(np.arange(b), n)
        self.wheels_under_count = np.zeros((b, n), dtype=np.int64)
        self._systems: dict[tuple, int] = {}
        self._phi = np.zeros((0, 7, 7))
        self._gamma = np.zeros((0, 7, 5))
        self._per_package()

    def _per_package(self) -> None:
        """Each package's motor and wheel constants, from its member's parameter set."""
        model = self.model_of[self.member_of]
        self._resistance = np.array([m.params.motor.resistance_ohm for m in self._models])[model]
        self._decay = np.array([m.deviation_decay for m in self._models])[model]
        self._radius = np.array([m.params.wheel.radius_m for m in self._models])[model]

    # -- helpers ------------------------------------------------------------------------------------
    def _model_index(self, params: ConveyorParams) -> int:
        """The IdealModel of params, built the first time a member uses it."""
        found = next((k for k, m in enumerate(self._models) if m.params == params), None)
        if found is None:
            found = len(self._models)
            self._models.append(IdealModel(self.floor, params, self.step_s))
        return found

    def _system_index(self, rolling: np.ndarray, live: np.ndarray) -> np.ndarray:
        """Index into the stacked ZOH matrices of each package's (rolling, live, mass, params)."""
        model = self.model_of[self.member_of]
        keys = np.column_stack([rolling, live, self.mass_kg.view(np.int64), model])
        unique, first, inverse = self._unique_keys(keys)
        index = np.empty(len(unique), dtype=np.int64)
        for u, row in enumerate(unique):
            key = tuple(int(v) for v in row)
            found = self._systems.get(key)
            if found is None:
                p = int(first[u])
                phi, gamma = self._models[key[7]].package_system(tuple(key[0:3]), tuple(key[3:6]), float(self.mass_kg[p]))
                found = self._systems[key] = len(self._phi)
                self._phi = np.concatenate([self._phi, phi[None]])
                self._gamma = np.concatenate([self._gamma, gamma[None]])
            index[u] = found
        return index[inverse]

    @staticmethod
    def _unique_keys(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The distinct rows of keys (P, 8): each package's six wheel counts, its mass's bits and
        its model; with the first row of each and every row's place among them (the order of the
        distinct rows does not matter to the caller). The counts and a dense id of (mass, model)
        are packed into one integer per row where they fit: a 1-D unique costs a tenth of
        np.unique(axis=0)."""
        _, mass_id = np.unique(keys[:, 6], return_inverse=True)
        models = int(keys[:, 7].max(initial=0)) + 1
        base, ids = int(keys[:, :6].max(initial=0)) + 1, (int(mass_id.max(initial=0)) + 1) * models
        if base**6 * ids >= 2**62:
            _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
            return keys[first], first, inverse.reshape(-1)
        packed = mass_id.reshape(-1) * models + keys[:, 7]
        for c in range(6):
            packed = packed + keys[:, c] * (ids * base**c)
        _, first, inverse = np.unique(packed, return_index=True, return_inverse=True)
        return keys[first], first, inverse.reshape(-1)

    def _free_wheels(self, under: np.ndarray, voltages: HeldVoltages) -> None:
        """The free, live wheels (not under: the flat indices of the wheels under a package) through
        the 2 x 2 ZOH, written out elementwise (so a wheel's numbers do not depend on which others
        are stepped with it, nor on their order). A wheel at rest (speed and current exactly 0:
        not ``awake``) under 0 V stays at rest, so only the others are stepped: a floor's wheels
        are almost all at rest, and they are found without a pass over the (B, n_wheels) floor:
        the candidates are the wheels that may be awake (``_maybe_awake``, a superset of the awake
        ones, kept up to date each step) and those with a voltage (HeldVoltages.nonzero)."""
        mark = self._mark.reshape(-1)
        mark[under] = True
        driven = voltages.nonzero()
        driven = driven[~mark[driven]]  # the free wheels with a voltage (an allocation drives only wheels under a box)
        if len(driven) or self.any_faults:  # after a faults' pass the kept set may hold repeats (harmless: the update is idempotent)
            candidates = self._distinct(np.concatenate([self._maybe_awake, driven]))
            volts_all = voltages.at(candidates)
        else:
            candidates, volts_all = self._maybe_awake, np.zeros(len(self._maybe_awake))
        stirred = (self.awake.reshape(-1)[candidates] | (volts_all != 0.0)) & self.live.reshape(-1)[candidates] & ~mark[candidates]  # NaN != 0
        mark[under] = False
        wheels, volts_all = candidates[stirred], volts_all[stirred]
        omega_all, current_all = self.omega.reshape(-1), self.current.reshape(-1)
        for k, model in enumerate(self._models):
            pick = slice(None) if len(self._models) == 1 else self.model_of[wheels // self.floor.n_wheels] == k
            f, volts = wheels[pick], volts_all[pick]
            omega, current = omega_all[f], current_all[f]
            phi, gamma = model.free_phi, model.free_gamma
            omega_all[f] = phi[0, 0] * omega + phi[0, 1] * current + gamma[0, 0] * volts
            current_all[f] = phi[1, 0] * omega + phi[1, 1] * current + gamma[1, 0] * volts
        self._wake(wheels)
        self._maybe_awake = wheels  # the wheels under a package join them at the step's end (_advance)
        if self.any_faults:
            coast = np.array([m.coast_decay for m in self._models])[self.model_of]
            dead_free = self.dead.copy()
            dead_free.reshape(-1)[under] = False
            self.omega[dead_free] *= np.broadcast_to(coast[:, None], dead_free.shape)[dead_free]
            self.omega[self.seized] = 0.0
            self.awake = np.logical_or(self.omega, self.current)
            self._maybe_awake = np.flatnonzero(self.awake)

    def _distinct(self, flat: np.ndarray) -> np.ndarray:
        """flat without repeats (the last of each kept), in linear time: a sort of the ~1e5
        candidates of 1,024 members costs more than their whole update."""
        if len(flat) < 2:
            return flat
        where = self._where.reshape(-1)
        where[flat] = np.arange(len(flat))
        return flat[where[flat] == np.arange(len(flat))]

    def _wake(self, flat: np.ndarray) -> None:
        """awake, (B, n_wheels) true where a wheel's speed or current is not exactly 0 (NaN too),
        brought up to date at the given flat wheel indices after their state changed."""
        self.awake.reshape(-1)[flat] = np.logical_or(self.omega.reshape(-1)[flat], self.current.reshape(-1)[flat])

    def _seized_force(self, owned: np.ndarray, sets: np.ndarray, seized: np.ndarray) -> np.ndarray:
        force = np.zeros((len(sets), 2))
        for p in np.flatnonzero(np.any(seized, axis=1)):
            model = self._models[self.model_of[self.member_of[p]]]
            wheels = sets[p][seized[p]]
            normal = self.mass_kg[p] * GRAVITY_M_S2 / int(np.count_nonzero(owned[p]))
            drive = self.floor.wheel_drive_xy[wheels]
            slip = drive @ self.velocity[p]
            force[p] = -model.params.friction.contact_friction * normal * (np.tanh(slip / 0.01) @ drive)
        return force

    def _rolling_speeds(self, sets: np.ndarray, rolling: np.ndarray) -> None:
        """omega = D_rolling v / r_W, one stacked gemv per rolling-wheel count (see module doc)."""
        w = self.floor.n_wheels
        packed = np.sort(np.where(rolling, sets, w), axis=1)
        counts = rolling.sum(axis=1)
        drive = np.concatenate([self.floor.wheel_drive_xy, np.zeros((1, 2))])
        for k in np.unique(counts):
            if k == 0:
                continue
            rows = np.flatnonzero(counts == k)
            wheels = packed[rows, :k]
            speeds = np.matmul(drive[wheels], self.velocity[rows][:, :, None])[..., 0] / self._radius[rows][:, None]
            flat = self.member_of[rows][:, None] * w + wheels
            self.omega.reshape(-1)[flat] = speeds
            self._wake(flat)

    # -- one physics step -------------------------------------------------------------------------
    def _advance(self, voltages: HeldVoltages) -> None:
        b, n, w = self.members, self.n, self.floor.n_wheels
        if n == 0:  # a floor without packages: every wheel is free
            self._free_wheels(np.zeros(0, dtype=np.int64), voltages)
            self.time_s += self.step_s
            return
        sets = self.footprints.wheels_under(self.pose, self.size_xy)
        owned = self.footprints.owning(sets, self.pose[:, :2], n)
        safe = np.minimum(sets, w - 1)
        flat = self.member_of[:, None] * w + safe  # (P, K) flat wheel indices (member x n_wheels + wheel)
        self.wheels_under_count = owned.sum(axis=1).reshape(b, n)
        under = flat[owned]
        self._free_wheels(under, voltages)
        seized = owned & self.seized.reshape(-1)[flat]
        rolling = owned & ~seized
        live = owned & self.live.reshape(-1)[flat]
        types = self.floor.wheel_type[safe]
        key = np.arange(b * n)[:, None] * 3 + types
        n_live = np.bincount(key[live], minlength=3 * b * n).reshape(-1, 3)
        n_roll = np.bincount(key[rolling], minlength=3 * b * n).reshape(-1, 3)
        system = self._system_index(n_roll, n_live)
        n_j = np.maximum(n_live, 1)
        wheel = flat[live]
        current, volts = self.current.reshape(-1)[wheel], voltages.at(wheel)
        s = np.bincount(key[live], weights=current, minlength=3 * b * n).reshape(-1, 3)
        u = np.bincount(key[live], weights=volts, minlength=3 * b * n).reshape(-1, 3)
        owner_of = np.broadcast_to(np.arange(b * n)[:, None], sets.shape)[live]
        t_live = types[live]
        deviation = current - (s / n_j)[owner_of, t_live]
        force = self._seized_force(owned, sets, seized) if self.any_faults else np.zeros((b * n, 2))
        x = np.concatenate([self.pose[:, :2], self.velocity, s], axis=1)
        drive_in = np.concatenate([u, force], axis=1)
        x = (np.matmul(self._phi[system], x[:, :, None]) + np.matmul(self._gamma[system], drive_in[:, :, None]))[..., 0]
        self.pose[:, :2], self.velocity = x[:, 0:2], x[:, 2:4].copy()
        target = (volts - (u / n_j)[owner_of, t_live]) / self._resistance[owner_of]
        decay = self._decay[owner_of]
        deviation = decay * deviation + (1.0 - decay) * target
        self.current.reshape(-1)[wheel] = (x[:, 4:7] / n_j)[owner_of, t_live] + deviation
        self._wake(wheel)
        self._rolling_speeds(sets, rolling)
        self._maybe_awake = np.concatenate(
            [self._maybe_awake, under[self.awake.reshape(-1)[under]]]
        )  # repeats (after the faults' pass) go at the next _distinct
        self.time_s += self.step_s

    # -- the plant, with a member axis --------------------------------------------------------------
    def step(
        self, wheel_voltages_v: np.ndarray, duration_s: float, members: np.ndarray | None = None, support: tuple[np.ndarray, np.ndarray] | None = None
    ) -> None:
        """Hold voltages [V] for duration_s [s]: (B, n_wheels), or with members (R,) the member of
        each of R rows (-1: a row that is ignored; a member of no row gets 0 V); support: (row,
        wheel) pairs outside which every voltage is 0 V, if known (HeldVoltages)."""
        voltages = HeldVoltages(np.asarray(wheel_voltages_v, dtype=float), self.members, self.floor.n_wheels, members, support)
        for _ in range(whole_steps(duration_s, self.step_s)):
            self._advance(voltages)

    def place_package(self, member: int, i: int, xyyaw: tuple[float, float, float]) -> None:
        self.pose[member * self.n + i] = xyyaw
        self.velocity[member * self.n + i] = 0.0

    def restart_member(self, member: int, params: ConveyorParams, packages: list[BoxBody], faults: WheelFaults) -> None:
        """Member `member` afresh, as if built with these arguments (an environment's next episode):
        its packages at rest at their starts, its wheels at rest, its parameter set and faults. The
        other members are untouched."""
        if len(packages) != self.n:
            raise ValueError(f"member {member}: {len(packages)} packages, the plant has {self.n} per member")
        half = max((0.5 * float(np.hypot(*box.size_xy)) for box in packages), default=0.0)
        if half > self.footprints.max_half_diagonal_m:
            raise ValueError(f"member {member}: a package of half diagonal {half:.3f} m exceeds the plant's {self.footprints.max_half_diagonal_m:.3f} m")
        rows = slice(member * self.n, (member + 1) * self.n)
        self.model_of[member] = self._model_index(params)
        self.starts[member] = np.array([box.start_xyyaw for box in packages], dtype=float).reshape(self.n, 3)
        self.mass_kg[rows] = [box.mass_kg for box in packages]
        self.size_xy[rows] = np.array([box.size_xy for box in packages], dtype=float).reshape(self.n, 2)
        self.reset_member(member, self.starts[member])
        self.dead[member], self.seized[member] = faults.dead, faults.seized
        self.live[member] = ~(faults.dead | faults.seized)
        self.any_faults = bool(np.any(self.dead) or np.any(self.seized))
        self.wheels_under_count[member] = 0
        self._per_package()

    def reset_member(self, member: int, poses: np.ndarray) -> None:
        """Park an aborted member out of harm's way: its numbers are no longer used."""
        rows = slice(member * self.n, (member + 1) * self.n)
        self.pose[rows], self.velocity[rows] = poses, 0.0
        self.omega[member], self.current[member], self.awake[member] = 0.0, 0.0, False

    def package_poses(self) -> np.ndarray:
        return self.pose.reshape(self.members, self.n, 3).copy()

    def package_velocities(self) -> np.ndarray:
        return self.velocity.reshape(self.members, self.n, 2).copy()

    def wheel_speeds_rad_s(self) -> np.ndarray:
        return self.omega.copy()

    def wheel_currents_a(self) -> np.ndarray:
        return self.current.copy()

    def diagnostics(self) -> dict[str, np.ndarray]:
        return {"wheels_under_count": self.wheels_under_count.copy()}

    def warning_count(self) -> int:
        return 0

    def close(self) -> None:
        for m in self._models:
            m.cache.clear()

    def member(self, b: int) -> IdealMember:
        """Member b as a one-member :class:`omnitwin.engines.plant.Plant` (the run loop's view)."""
        return IdealMember(self, b)


class IdealMember:
    """Member b of an :class:`IdealPlant` as a one-member Plant. A plant of B > 1 members steps
    them all at once (``IdealPlant.step``, the run loop's call); the member of a one-member plant
    steps it itself, so ``IdealPlant(floor, [params], [bodies], step_s).member(0)`` is a single run's plant."""

    def __init__(self, plant: IdealPlant, b: int) -> None:
        self.plant, self.b = plant, b
        self._rows = slice(b * plant.n, (b + 1) * plant.n)

    @property
    def time_s(self) -> float:
        return self.plant.time_s

    def step(self, wheel_voltages_v: np.ndarray, duration_s: float) -> None:
        if self.plant.members != 1:
            raise RuntimeError("a member of a plant of several is stepped with its whole IdealPlant (IdealPlant.step)")
        self.plant.step(np.asarray(wheel_voltages_v, dtype=float)[None], duration_s)

    @property
    def size_xy(self) -> np.ndarray:
        return self.plant.size_xy[self._rows]

    def place_package(self, i: int, xyyaw: tuple[float, float, float]) -> None:
        self.plant.place_package(self.b, i, xyyaw)

    def package_poses(self) -> np.ndarray:
        return self.plant.pose[self._rows].copy()

    def package_velocities(self) -> np.ndarray:
        return self.plant.velocity[self._rows].copy()

    def wheel_speeds_rad_s(self) -> np.ndarray:
        return self.plant.omega[self.b].copy()

    def wheel_currents_a(self) -> np.ndarray:
        return self.plant.current[self.b].copy()

    def diagnostics(self) -> dict[str, np.ndarray]:
        return {"wheels_under_count": self.plant.wheels_under_count[self.b].copy()}

    def warning_count(self) -> int:
        return 0  # exact discretisation: nothing to warn about

    def warning_message(self) -> str | None:
        return None

    def close(self) -> None:
        pass  # the plant is closed once, by its owner
