"""B runs of the ideal engine on one floor, stepped together: one vectorised call per stage.

Member b of the batch evolves exactly as ``IdealPlant`` would alone, bit for bit: every operation
is elementwise along the batch, and the few reductions are arranged so each member's numbers
meet in the same order as in ``IdealPlant._advance``:

* sums of currents and voltages per wheel type: one ``np.bincount`` over (package, type) keys,
  each key's wheels in ascending order (bincount adds sequentially, as the per-package one does);
* the 7-state ZOH update of every package: stacked ``matmul`` of the same (7, 7) and (7, 5)
  matrices, which calls the same BLAS gemv per package as ``phi @ x``;
* the rolling wheels' speeds ``D_rolling @ v``: gemv results depend on the row count, so packages
  are grouped by their number of rolling wheels and each group is one stacked call of that size;
* free wheels: one (2, 2) @ (2, F) gemm per parameter set, whose columns do not depend on F.

tests/test_batch.py compares every logged array and the metrics with == against single runs.
Seized hubs (explicit Coulomb friction) are computed per package with IdealPlant's own lines.
"""

from __future__ import annotations

import numpy as np

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.plant import BoxBody, whole_steps
from omnitwin.model.floor import Floor
from omnitwin.model.footprints import BatchFootprints
from omnitwin.model.params import ConveyorParams

GRAVITY_M_S2 = 9.81  # as IdealPlant


class BatchIdealPlant:
    """B members x n packages; arrays are (B, n, ...) or (B, n_wheels)."""

    def __init__(
        self,
        floor: Floor,
        params: list[ConveyorParams],
        packages: list[list[BoxBody]],
        step_s: float,
        faults: list[WheelFaults] | None = None,
    ) -> None:
        b, n, w = len(packages), len(packages[0]), floor.n_wheels
        if any(len(p) != n for p in packages) or len(params) != b:
            raise ValueError("every member needs the same number of packages and one parameter set")
        self.floor, self.step_s, self.time_s = floor, step_s, 0.0
        self.members, self.n = b, n
        faults = faults or [WheelFaults.none(w)] * b
        # one IdealPlant per distinct parameter set: its ZOH matrices and caches, shared
        self._models: list[IdealPlant] = []
        self.model_of = np.zeros(b, dtype=np.int64)
        for i, p in enumerate(params):
            found = next((k for k, m in enumerate(self._models) if m.params == p), None)
            if found is None:
                found = len(self._models)
                self._models.append(IdealPlant(floor, p, [], step_s))
            self.model_of[i] = found
        flat = [box for member in packages for box in member]
        self.mass_kg = np.array([box.mass_kg for box in flat], dtype=float)
        self.size_xy = np.array([box.size_xy for box in flat], dtype=float).reshape(b * n, 2)
        self.pose = np.array([box.start_xyyaw for box in flat], dtype=float).reshape(b * n, 3)
        self.velocity = np.zeros((b * n, 2))
        self.omega = np.zeros((b, w))
        self.current = np.zeros((b, w))
        self.dead = np.stack([f.dead for f in faults])
        self.seized = np.stack([f.seized for f in faults])
        self.live = ~(self.dead | self.seized)
        self.any_faults = any(f.any for f in faults)
        half = max((0.5 * float(np.hypot(*box.size_xy)) for box in flat), default=0.5)
        self.footprints = BatchFootprints(floor, half)
        self.member_of = np.repeat(np.arange(b), n)
        self.wheels_under_count = np.zeros((b, n), dtype=np.int64)
        self._systems: dict[tuple, int] = {}
        self._phi = np.zeros((0, 7, 7))
        self._gamma = np.zeros((0, 7, 5))
        r = [m.params.motor.resistance_ohm for m in self._models]
        self._resistance = np.array(r)[self.model_of][self.member_of]
        self._decay = np.array([m._deviation_decay for m in self._models])[self.model_of][self.member_of]
        self._radius = np.array([m.params.wheel.radius_m for m in self._models])[self.model_of][self.member_of]

    # -- helpers ------------------------------------------------------------------------------------
    def _system_index(self, rolling: np.ndarray, live: np.ndarray) -> np.ndarray:
        """Index into the stacked ZOH matrices of each package's (rolling, live, mass, params)."""
        model = self.model_of[self.member_of]
        keys = np.column_stack([rolling, live, self.mass_kg.view(np.int64), model])
        unique, inverse = np.unique(keys, axis=0, return_inverse=True)
        index = np.empty(len(unique), dtype=np.int64)
        for u, row in enumerate(unique):
            key = tuple(int(v) for v in row)
            found = self._systems.get(key)
            if found is None:
                p = int(np.flatnonzero(inverse.reshape(-1) == u)[0])
                plant = self._models[key[7]]
                phi, gamma = plant._package_system(tuple(key[0:3]), tuple(key[3:6]), float(self.mass_kg[p]))
                found = self._systems[key] = len(self._phi)
                self._phi = np.concatenate([self._phi, phi[None]])
                self._gamma = np.concatenate([self._gamma, gamma[None]])
            index[u] = found
        return index[inverse.reshape(-1)]

    def _free_wheels(self, under: np.ndarray, voltages: np.ndarray) -> None:
        """Every wheel through the free 2 x 2 ZOH (gemm columns do not depend on the others),
        kept only where the wheel is free and driven."""
        free = ~under & self.live
        for k, model in enumerate(self._models):
            rows = slice(None) if len(self._models) == 1 else self.model_of == k
            state = np.stack([self.omega[rows].reshape(-1), self.current[rows].reshape(-1)])
            new = model._free_phi @ state + model._free_gamma @ voltages[rows].reshape(1, -1)
            shape = self.omega[rows].shape
            self.omega[rows] = np.where(free[rows], new[0].reshape(shape), self.omega[rows])
            self.current[rows] = np.where(free[rows], new[1].reshape(shape), self.current[rows])
        if self.any_faults:
            coast = np.array([m._coast_decay for m in self._models])[self.model_of]
            dead_free = ~under & self.dead
            self.omega[dead_free] *= np.broadcast_to(coast[:, None], dead_free.shape)[dead_free]
            self.omega[self.seized] = 0.0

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
            self.omega[self.member_of[rows][:, None], wheels] = speeds

    # -- one physics step -------------------------------------------------------------------------
    def _advance(self, voltages: np.ndarray) -> None:
        b, n, w = self.members, self.n, self.floor.n_wheels
        sets = self.footprints.wheels_under(self.pose, self.size_xy)
        owner = self.footprints.owners(sets, self.pose[:, :2], n)
        member = self.member_of[:, None]
        safe = np.minimum(sets, w - 1)
        owned = (sets < w) & (owner[member, safe] == (np.arange(b * n) % n)[:, None])
        self.wheels_under_count = owned.sum(axis=1).reshape(b, n)
        self._free_wheels(owner >= 0, voltages)
        seized = owned & self.seized[member, safe]
        rolling = owned & ~seized
        live = owned & self.live[member, safe]
        types = self.floor.wheel_type[safe]
        key = np.arange(b * n)[:, None] * 3 + types
        n_live = np.bincount(key[live], minlength=3 * b * n).reshape(-1, 3)
        n_roll = np.bincount(key[rolling], minlength=3 * b * n).reshape(-1, 3)
        system = self._system_index(n_roll, n_live)
        n_j = np.maximum(n_live, 1)
        wheel_member, wheel = np.broadcast_to(member, sets.shape)[live], sets[live]
        current, volts = self.current[wheel_member, wheel], voltages[wheel_member, wheel]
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
        self.current[wheel_member, wheel] = (x[:, 4:7] / n_j)[owner_of, t_live] + deviation
        self._rolling_speeds(sets, rolling)
        self.time_s += self.step_s

    # -- the Plant protocol, batched --------------------------------------------------------------
    def step(self, wheel_voltages_v: np.ndarray, duration_s: float) -> None:
        """Hold (B, n_wheels) voltages [V] for duration_s [s]."""
        for _ in range(whole_steps(duration_s, self.step_s)):
            self._advance(wheel_voltages_v)

    def place_package(self, member: int, i: int, xyyaw: tuple[float, float, float]) -> None:
        self.pose[member * self.n + i] = xyyaw
        self.velocity[member * self.n + i] = 0.0

    def reset_member(self, member: int, poses: np.ndarray) -> None:
        """Park an aborted member out of harm's way: its numbers are no longer used."""
        rows = slice(member * self.n, (member + 1) * self.n)
        self.pose[rows], self.velocity[rows] = poses, 0.0
        self.omega[member], self.current[member] = 0.0, 0.0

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
            m.close()
