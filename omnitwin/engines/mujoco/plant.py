"""The MuJoCo digital twin: a :class:`omnitwin.engines.plant.Plant` with real roller contacts.

All MuJoCo names and indices stay in this module: :class:`_SlotIndex` maps the names made by
:mod:`omnitwin.engines.mujoco.build` to index arrays once, and every per-step operation is a vectorised numpy
gather or scatter over those arrays.

Two layouts of the same physics (``layout``):

* ``"full"``: every floor module is in the MuJoCo model (``mjcf.build_floor_spec``). Simple, but
  MuJoCo 4.0.1 scales quadratically with the model size: the 10 m x 10 m floor (47k bodies)
  takes ~4 min to build cold and ~60 ms per physics step.
* ``"window"``: the model holds a pool of module *slots* (``mjcf.build_window_spec``). Before each
  ``step`` every module with a wheel within ``WINDOW_MARGIN_M`` of a package footprint gets a
  slot: the slot's static base body is moved there (``model.body_pos``) and its three hubs take
  the module's wheel state (angle, speed, current). Modules no package is near give their slot
  back (never while a slot geom touches a package). Wheels outside the window carry no load,
  so they follow eq. 3-4 with F = 0, which is linear: they are advanced exactly (zero-order-hold
  matrix exponential) in numpy. The rollers are axisymmetric, so their angles carry no state.
  ``"auto"`` picks ``"full"`` up to ``FULL_LAYOUT_MAX_MODULES`` modules, else ``"window"``.

Physics that is not plain MuJoCo:

* Motor (eq. 4, Kt != Kb): MuJoCo's ``dcmotor`` has one constant K = sqrt(Kt Kb) for torque and
  back-EMF. Feeding it V' = s V with s = sqrt(Kt / Kb) makes its current i' = s i and its torque
  K i' = Kt i, so eq. 4 holds exactly (see :func:`omnitwin.engines.mujoco.build.motor_constants`). ``step`` takes
  the paper's voltages V and scales them; ``wheel_currents_a`` returns the paper's current i.
* Package viscous friction mu (eq. 1): the world-frame horizontal force -mu (vx, vy) at the
  package centre. A free joint's first three dofs are the world-frame linear velocity of the
  body origin, which is the box centre and centre of mass, so per-dof damping mu on the x and y
  dofs *is* that force. MuJoCo integrates it implicitly (implicitfast) with no Python hook
  per physics step; it is set on the compiled model's ``dof_damping``.
* Faults (omnitwin/faults.py): a dead motor is open-circuit, i.e. its actuator gear is 0 (no
  torque, no back-EMF, no current); a seized hub gets axle damping ``SEIZED_DAMPING_NM_S_PER_RAD``
  (implicit, so stable): a package's rim force turns it at 1e-4 rad/s per N m.
* Parked packages (off the floor, see omnitwin/feed.py) get gravity compensation so they wait
  motionless instead of falling for ever.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np
from scipy.linalg import expm

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.mujoco import build as mjcf
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.kinematics import no_slip_twist
from omnitwin.model.params import ConveyorParams

FULL_LAYOUT_MAX_MODULES = 100
# Window reach beyond a package footprint [m]: a roller touches a package up to ~0.03 m from its
# wheel centre, and a package at 7 m/s moves 0.07 m in a 10 ms control step (faster is refused).
WINDOW_MARGIN_M = 0.12
# Axle damping of a seized hub: a 10 N rim force turns it at 3e-4 rad/s (1e-5 m/s at the rim).
# Much more trips MuJoCo's "huge qacc" check (explicit qacc = -D w / I_W) for a wheel seized
# while turning.
SEIZED_DAMPING_NM_S_PER_RAD = 1e3
MODULE_AREA_FACTOR = math.sqrt(3.0) / 2.0  # hexagon area = this * width^2


class _SlotIndex:
    """Index arrays of the model's module slots (in the full layout, slot k is module k)."""

    def __init__(self, model: mujoco.MjModel, prefixes: Sequence[str], packages: Sequence[BoxBody], with_base: bool) -> None:
        def wheel(p: str, j: int, what: str) -> str:
            return p + mjcf.wheel_local_name(j, what)

        self.motor = np.array([[model.actuator(wheel(p, j, "motor")).id for j in range(3)] for p in prefixes], dtype=np.int64)
        axle = np.array([[model.joint(wheel(p, j, "axle")).id for j in range(3)] for p in prefixes], dtype=np.int64)
        self.axle_dof = model.jnt_dofadr[axle].astype(np.int64)  # (P, 3)
        self.axle_qpos = model.jnt_qposadr[axle].astype(np.int64)
        self.motor_act = model.actuator_actadr[self.motor].astype(np.int64)
        if np.any(self.motor_act < 0):
            raise RuntimeError("every wheel motor must have an activation (dcmotor with inductance)")
        hubs = np.array([[model.body(wheel(p, j, "hub")).id for j in range(3)] for p in prefixes], dtype=np.int64)
        self.base = np.array([model.body(p + "base").id for p in prefixes], dtype=np.int64) if with_base else None
        # every dof / qpos / geom below a slot's hubs (hub + rollers), for resetting a slot
        parent = model.body_parentid
        slot_of_body = np.full(model.nbody, -1, dtype=np.int64)
        slot_of_body[hubs.reshape(-1)] = np.repeat(np.arange(len(prefixes)), 3)
        for b in range(model.nbody):  # bodies come after their parents
            if slot_of_body[b] < 0 and parent[b] != b and slot_of_body[parent[b]] >= 0:
                slot_of_body[b] = slot_of_body[parent[b]]
        self.slot_of_body = slot_of_body
        jnt_slot = slot_of_body[model.jnt_bodyid]
        self.slot_dofs = [model.jnt_dofadr[np.flatnonzero(jnt_slot == s)].astype(np.int64) for s in range(len(prefixes))]
        self.slot_qpos = [model.jnt_qposadr[np.flatnonzero(jnt_slot == s)].astype(np.int64) for s in range(len(prefixes))]
        self.geom_slot = slot_of_body[model.geom_bodyid]
        free = [model.joint(mjcf.package_joint_name(p.name)).id for p in packages]
        self.pkg_qpos = model.jnt_qposadr[free].astype(np.int64) if free else np.zeros(0, dtype=np.int64)
        self.pkg_dof = model.jnt_dofadr[free].astype(np.int64) if free else np.zeros(0, dtype=np.int64)
        self.pkg_body = np.array([model.body(mjcf.package_body_name(p.name)).id for p in packages], dtype=np.int64)
        self.geom_package = np.full(model.ngeom, -1, dtype=np.int64)
        for i, p in enumerate(packages):
            self.geom_package[model.geom(mjcf.package_geom_name(p.name)).id] = i


def window_slots_needed(floor: Floor, packages: Sequence[BoxBody], margin_m: float = WINDOW_MARGIN_M) -> int:
    """Pool size: per package, the modules with a wheel inside its footprint grown by margin_m,
    in any orientation (the grown box, grown again by a wheel's 0.12 m offset from its module
    centre, over the module area, x 1.25 + 4 for the ragged edge), summed; at most the floor's."""
    area = floor.module.width_m**2 * MODULE_AREA_FACTOR
    grow = 2 * margin_m + 2 * floor.module.wheel_radius_from_centre_m
    per = [math.ceil(1.25 * (p.length_m + grow) * (p.width_m + grow) / area) + 4 for p in packages]
    return max(1, min(floor.n_modules, sum(per)))


class MujocoPlant:
    """MuJoCo twin of the floor. Arrays are over packages (n) or floor wheels (n_wheels).

    floor, params: what to build; packages: free boxes resting on the rollers at their start
    poses; obstacles: static boxes; physics_dt_s: MuJoCo time step [s] (1 ms default; the contact
    time constant ``mjcf.CONTACT_SOLREF`` stays >= 2 steps up to 2 ms); faults: dead / seized
    wheels; layout: "full", "window" or "auto" (module docstring); n_slots: window pool size
    (default :func:`window_slots_needed`); model: an already compiled model of exactly these
    inputs and layout (skips :func:`mjcf.compile_cached`); use_cache: read/write the .mjb cache.
    """

    def __init__(
        self,
        floor: Floor,
        params: ConveyorParams,
        packages: Sequence[BoxBody] = (),
        obstacles: Sequence[BoxBody] = (),
        physics_dt_s: float = mjcf.DEFAULT_TIMESTEP_S,
        *,
        faults: WheelFaults | None = None,
        layout: str = "auto",
        n_slots: int | None = None,
        mask_parked_slots: bool = True,
        model: mujoco.MjModel | None = None,
        use_cache: bool = True,
    ) -> None:
        if not (math.isfinite(physics_dt_s) and 0 < physics_dt_s <= 0.5 * mjcf.CONTACT_SOLREF[0]):
            raise ValueError(f"physics_dt_s must be in (0, {0.5 * mjcf.CONTACT_SOLREF[0]}] s, got {physics_dt_s!r}")
        if layout not in ("auto", "full", "window"):
            raise ValueError(f"layout must be 'auto', 'full' or 'window', got {layout!r}")
        if layout == "auto":
            layout = "full" if floor.n_modules <= FULL_LAYOUT_MAX_MODULES else "window"
        self.layout = layout
        self.floor = floor
        self.params = params
        self.packages = list(packages)
        self.obstacles = list(obstacles)
        self.physics_dt_s = float(physics_dt_s)
        self.faults = faults or WheelFaults.none(floor.n_wheels)
        if self.faults.dead.shape != (floor.n_wheels,) or self.faults.seized.shape != (floor.n_wheels,):
            raise ValueError(f"faults must cover the floor's {floor.n_wheels} wheels")
        window = layout == "window"
        if window:
            n_slots = window_slots_needed(floor, self.packages) if n_slots is None else int(n_slots)
            prefixes = [mjcf.slot_prefix(p) for p in range(n_slots)]
        else:
            prefixes = [mjcf.module_prefix(k) for k in range(floor.n_modules)]
        self.model = (
            model
            if model is not None
            else mjcf.compile_cached(floor, params, self.packages, self.obstacles, n_slots=n_slots if window else None, use_cache=use_cache)
        )
        m = self.model
        m.opt.timestep = self.physics_dt_s
        self._idx = _SlotIndex(m, prefixes, self.packages, with_base=window)
        mu = params.friction.package_viscous_n_s_per_m
        for dof in self._idx.pkg_dof:
            m.dof_damping[dof : dof + 2] = mu  # eq. 1 mu on world x, y (see module docstring)
        self._gear = m.actuator_gear[:, 0].copy()
        self._axle_damping = params.wheel.axle_damping_nm_s_per_rad
        _, self._voltage_scale = mjcf.motor_constants(params)
        self.data = mujoco.MjData(m)
        # wheel state over the floor [rad, rad/s, A]; authoritative for wheels without a slot
        n_w = floor.n_wheels
        self._theta = np.zeros(n_w)
        self._omega = np.zeros(n_w)
        self._current = np.zeros(n_w)
        n_slot = len(prefixes)
        self._slot_module = np.arange(n_slot) if not window else np.full(n_slot, -1, dtype=np.int64)
        self._module_slot = np.arange(floor.n_modules) if not window else np.full(floor.n_modules, -1, dtype=np.int64)
        self._zoh_cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        self._size_xy = np.array([p.size_xy for p in self.packages]).reshape(-1, 2)
        self._height_m = np.array([p.height_m for p in self.packages])
        self._r_w = params.wheel.radius_m
        # Parked slots' bodies leave the broad phase (a sweep-and-prune over bodies that tests
        # contype/conaffinity only afterwards): zero their compiled per-body collision masks.
        self._mask_parked = window and mask_parked_slots
        self._body_contype = m.body_contype.copy()
        self._body_conaffinity = m.body_conaffinity.copy()
        self._slot_bodies = [np.flatnonzero(self._idx.slot_of_body == s_) for s_ in range(n_slot)]
        if self._mask_parked:
            for s_ in range(n_slot):
                self._set_slot_collisions(s_, False)
        for s in range(n_slot):
            if self._slot_module[s] >= 0:
                self._configure_slot_faults(s)
        self._update_parking()
        if window:
            self._update_window(0.0)
        mujoco.mj_forward(m, self.data)

    # --- Plant protocol -----------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return float(self.data.time)

    @property
    def n_wheels(self) -> int:
        return self.floor.n_wheels

    @property
    def n_slots(self) -> int:
        return len(self._slot_module)

    def step(self, wheel_voltages_v: np.ndarray, duration_s: float) -> None:
        """Hold the (n_wheels,) terminal voltages [V] for duration_s [s] (a whole number of physics steps)."""
        v = np.asarray(wheel_voltages_v, dtype=np.float64)
        if v.shape != (self.n_wheels,):
            raise ValueError(f"wheel_voltages_v must have shape ({self.n_wheels},), got {v.shape}")
        v = np.where(self.faults.dead | self.faults.seized, 0.0, v)  # open circuit: no current either
        n = round(duration_s / self.physics_dt_s)
        if n < 1 or abs(n * self.physics_dt_s - duration_s) > 1e-9 * max(1.0, duration_s):
            raise ValueError(f"duration_s {duration_s!r} must be a positive multiple of physics_dt_s {self.physics_dt_s}")
        if self.layout == "window":
            self._update_window(duration_s)
        active = self._slot_module >= 0
        idx = self._idx
        wheels = 3 * self._slot_module[active, None] + np.arange(3)  # (A, 3) floor wheels of the active slots
        ctrl = self.data.ctrl
        ctrl[idx.motor.reshape(-1)] = 0.0
        ctrl[idx.motor[active].reshape(-1)] = self._voltage_scale * v[wheels.reshape(-1)]
        mujoco.mj_step(self.model, self.data, nstep=n)
        if self.layout == "window":
            self._advance_free_wheels(v, duration_s, wheels.reshape(-1))
            self._pull_slots(np.flatnonzero(active))

    def package_poses(self) -> np.ndarray:
        """(n, 3) x [m], y [m], yaw [rad] (yaw of the box's long axis, in (-pi, pi])."""
        qpos = self.data.qpos
        a = self._idx.pkg_qpos
        w, x, y, z = (qpos[a + 3 + k] for k in range(4))
        yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        return np.column_stack([qpos[a], qpos[a + 1], yaw])

    def package_velocities(self) -> np.ndarray:
        """(n, 2) world-frame velocities of the package centres [m/s]."""
        qvel = self.data.qvel
        a = self._idx.pkg_dof
        return np.stack([qvel[a], qvel[a + 1]], axis=1)

    def package_heights_m(self) -> np.ndarray:
        """(n,) z of the package centres [m] (rest height: mjcf.envelope_top_z_m + height / 2)."""
        return self.data.qpos[self._idx.pkg_qpos + 2].copy()

    def package_yaw_rates_rad_s(self) -> np.ndarray:
        """(n,) world-frame yaw rates [rad/s]."""
        return self.data.cvel[self._idx.pkg_body, 2].copy()  # cvel = [angular; linear], world frame

    def wheel_speeds_rad_s(self) -> np.ndarray:
        """(n_wheels,) hub speeds [rad/s]; positive moves the top of the rim along d_j."""
        if self.layout == "full":
            return self.data.qvel[self._idx.axle_dof.reshape(-1)].copy()
        return self._omega.copy()

    def wheel_currents_a(self) -> np.ndarray:
        """(n_wheels,) the paper's armature current i = i' / s [A] (see module docstring)."""
        if self.layout == "full":
            return self.data.act[self._idx.motor_act.reshape(-1)] / self._voltage_scale
        return self._current.copy()

    def place_package(self, i: int, xyyaw: tuple[float, float, float]) -> None:
        """Teleport package i to rest at pose xyyaw [m, m, rad] with zero velocity (feeds)."""
        x, y, yaw = (float(c) for c in xyyaw)
        a, dof = self._idx.pkg_qpos[i], self._idx.pkg_dof[i]
        self.data.qpos[a : a + 7] = [x, y, mjcf.envelope_top_z_m(self.params) + self._height_m[i] / 2, math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
        self.data.qvel[dof : dof + 6] = 0.0
        self._update_parking()
        if self.layout == "window":
            self._update_window(0.0)
        mujoco.mj_forward(self.model, self.data)

    def set_state(
        self, *, wheel_speeds_rad_s: np.ndarray | None = None, wheel_currents_a: np.ndarray | None = None, package_velocities: np.ndarray | None = None
    ) -> None:
        """Overwrite part of the state (initial conditions for tests and warm starts): (n_wheels,)
        hub speeds [rad/s], (n_wheels,) paper currents [A], (n, 2) package velocities [m/s]."""
        active = np.flatnonzero(self._slot_module >= 0)
        self._pull_slots(active)
        if wheel_speeds_rad_s is not None:
            self._omega[:] = np.broadcast_to(wheel_speeds_rad_s, (self.n_wheels,))
        if wheel_currents_a is not None:
            self._current[:] = np.broadcast_to(wheel_currents_a, (self.n_wheels,))
        if wheel_speeds_rad_s is not None or wheel_currents_a is not None:
            self._push_slots(active, reset_rollers=False)
        if package_velocities is not None:
            v = np.broadcast_to(package_velocities, (len(self.packages), 2))
            self.data.qvel[self._idx.pkg_dof] = v[:, 0]
            self.data.qvel[self._idx.pkg_dof + 1] = v[:, 1]
        mujoco.mj_forward(self.model, self.data)

    def warnings(self) -> dict[str, int]:
        """MuJoCo warning counts since construction, by mjtWarning name (e.g. 'mjWARN_BADQACC')."""
        return {mujoco.mjtWarning(i).name: int(self.data.warning[i].number) for i in range(mujoco.mjtWarning.mjNWARNING.value)}

    def warning_count(self) -> int:
        return int(sum(w.number for w in self.data.warning))

    def warning_message(self) -> str | None:
        """None, or which MuJoCo warnings fired (the run loop stops on it)."""
        fired = {k: v for k, v in self.warnings().items() if v}
        return None if not fired else "MuJoCo warnings " + ", ".join(f"{k} x{v}" for k, v in fired.items())

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Per package (n,): contact_count, contact_normal_force_n, wheels_under_count,
        slip_m_per_s = |v - v_noslip| where v_noslip is the least-squares planar motion whose
        drive-direction velocity at each wheel under the package equals that wheel's rim speed
        (NaN with no wheel under it), height_m; noslip_velocity_m_s (n, 2); warnings_total (1,);
        window_slots_used (1,)."""
        n = len(self.packages)
        d = self.data
        count = np.zeros(n)
        force = np.zeros(n)
        if d.ncon:
            geom = d.contact.geom
            efc = d.contact.efc_address
            fn = np.where(efc >= 0, d.efc_force[np.maximum(efc, 0)], 0.0)  # first row: normal force
            for side in (0, 1):
                pk = self._idx.geom_package[geom[:, side]]
                ok = pk >= 0
                np.add.at(count, pk[ok], 1.0)
                np.add.at(force, pk[ok], fn[ok])
        poses = self.package_poses()
        vel = self.package_velocities()
        omega = self.wheel_speeds_rad_s()
        slip = np.full(n, np.nan)
        noslip = np.full((n, 2), np.nan)
        under = np.zeros(n)
        for i, wheels in enumerate(self.floor.wheels_under(poses, self._size_xy) if n else []):
            under[i] = len(wheels)
            if len(wheels) == 0:
                continue
            twist = no_slip_twist(self.floor.wheel_xy[wheels], self.floor.wheel_drive_xy[wheels], poses[i, :2], self._r_w * omega[wheels])
            noslip[i] = twist[:2]
            slip[i] = float(np.hypot(*(vel[i] - twist[:2])))
        return {
            "contact_count": count,
            "contact_normal_force_n": force,
            "wheels_under_count": under,
            "slip_m_per_s": slip,
            "noslip_velocity_m_s": noslip,
            "height_m": self.package_heights_m(),
            "warnings_total": np.array([self.warning_count()]),
            "window_slots_used": np.array([int(np.count_nonzero(self._slot_module >= 0))]),
        }

    # --- internals ----------------------------------------------------------------------------
    def _configure_slot_faults(self, s: int) -> None:
        """Gear and axle damping of slot s's three motors for the faults of its module's wheels."""
        k = 3 * self._slot_module[s] + np.arange(3)
        dead_or_seized = self.faults.dead[k] | self.faults.seized[k]
        motors = self._idx.motor[s]
        self.model.actuator_gear[motors, 0] = np.where(dead_or_seized, 0.0, self._gear[motors])
        self.model.dof_damping[self._idx.axle_dof[s]] = np.where(self.faults.seized[k], SEIZED_DAMPING_NM_S_PER_RAD, self._axle_damping)

    def _update_parking(self) -> None:
        """Gravity compensation for packages off the floor (parked), none for the others."""
        on_floor = self.floor.contains_xy(self.package_poses()[:, :2]) if self.packages else np.zeros(0, bool)
        self.model.body_gravcomp[self._idx.pkg_body] = np.where(on_floor, 0.0, 1.0)
        parked = np.flatnonzero(~on_floor)
        for i in parked:  # hold them still
            self.data.qvel[self._idx.pkg_dof[i] : self._idx.pkg_dof[i] + 6] = 0.0

    def _update_window(self, duration_s: float) -> None:
        poses = self.package_poses()
        speed = np.linalg.norm(self.package_velocities(), axis=1) if len(poses) else np.zeros(0)
        if len(poses) and np.max(speed) * duration_s > WINDOW_MARGIN_M - 0.05:
            raise RuntimeError(f"a package moves {np.max(speed) * duration_s:.3f} m in one step: more than the window margin allows")
        reach = self._size_xy + 2 * WINDOW_MARGIN_M
        needed = np.zeros(self.floor.n_modules, dtype=bool)
        for wheels in self.floor.wheels_under(poses, reach) if len(poses) else []:
            needed[wheels // 3] = True
        # slots touching a package stay where they are
        touching = np.zeros(self.n_slots, dtype=bool)
        d = self.data
        if d.ncon:
            g = d.contact.geom.reshape(-1)
            s = self._idx.geom_slot[g]
            touching[s[s >= 0]] = True
        release = np.flatnonzero((self._slot_module >= 0) & ~touching)
        release = release[~needed[self._slot_module[release]]]
        if len(release):
            self._pull_slots(release)
            for s in release:
                self._module_slot[self._slot_module[s]] = -1
                self._slot_module[s] = -1
                self._park_slot(s)
        new_modules = np.flatnonzero(needed & (self._module_slot < 0))
        free = np.flatnonzero(self._slot_module < 0)
        if len(new_modules) > len(free):
            raise RuntimeError(f"window pool of {self.n_slots} module slots exhausted ({len(new_modules) - len(free)} short): raise n_slots")
        for s, k in zip(free[: len(new_modules)], new_modules):
            self._slot_module[s] = k
            self._module_slot[k] = s
            x, y = self.floor.module_centres_xy[k]
            self.model.body_pos[self._idx.base[s]] = (x, y, 0.0)
            self._configure_slot_faults(s)
            if self._mask_parked:
                self._set_slot_collisions(s, True)
        if len(new_modules):
            self._push_slots(free[: len(new_modules)])

    def _set_slot_collisions(self, s: int, on: bool) -> None:
        bodies = self._slot_bodies[s]
        self.model.body_contype[bodies] = self._body_contype[bodies] if on else 0
        self.model.body_conaffinity[bodies] = self._body_conaffinity[bodies] if on else 0

    def _park_slot(self, s: int) -> None:
        if self._mask_parked:
            self._set_slot_collisions(s, False)
        self.model.body_pos[self._idx.base[s]] = mjcf.slot_parking_xyz(int(s))
        d = self.data
        d.qpos[self._idx.slot_qpos[s]] = 0.0
        d.qvel[self._idx.slot_dofs[s]] = 0.0
        d.qacc_warmstart[self._idx.slot_dofs[s]] = 0.0
        d.act[self._idx.motor_act[s]] = 0.0

    def _push_slots(self, slots: np.ndarray, reset_rollers: bool = True) -> None:
        """Floor wheel state -> MuJoCo hubs of the given slots (and their rollers to rest)."""
        d, idx = self.data, self._idx
        for s in slots if reset_rollers else ():
            d.qpos[idx.slot_qpos[s]] = 0.0
            d.qvel[idx.slot_dofs[s]] = 0.0
            d.qacc_warmstart[idx.slot_dofs[s]] = 0.0
        slots = np.asarray(slots, dtype=np.int64)
        if len(slots) == 0:
            return
        k = (3 * self._slot_module[slots, None] + np.arange(3)).reshape(-1)
        d.qpos[idx.axle_qpos[slots].reshape(-1)] = self._theta[k]
        d.qvel[idx.axle_dof[slots].reshape(-1)] = self._omega[k]
        d.act[idx.motor_act[slots].reshape(-1)] = self._voltage_scale * self._current[k]

    def _pull_slots(self, slots: np.ndarray) -> None:
        """MuJoCo hubs of the given slots -> floor wheel state."""
        slots = np.asarray(slots, dtype=np.int64)
        if len(slots) == 0:
            return
        d, idx = self.data, self._idx
        k = (3 * self._slot_module[slots, None] + np.arange(3)).reshape(-1)
        self._theta[k] = d.qpos[idx.axle_qpos[slots].reshape(-1)]
        self._omega[k] = d.qvel[idx.axle_dof[slots].reshape(-1)]
        self._current[k] = d.act[idx.motor_act[slots].reshape(-1)] / self._voltage_scale

    def _free_wheel_zoh(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        """Exact ZOH of the unloaded wheel, state (theta, omega, i), input V, over h seconds."""
        cached = self._zoh_cache.get(h)
        if cached is None:
            m, w = self.params.motor, self.params.wheel
            a = np.array(
                [
                    [0.0, 1.0, 0.0],
                    [0.0, -w.axle_damping_nm_s_per_rad / w.inertia_kg_m2, m.torque_constant_nm_per_a / w.inertia_kg_m2],
                    [0.0, -m.back_emf_v_s_per_rad / m.inductance_h, -m.resistance_ohm / m.inductance_h],
                ]
            )
            block = np.zeros((4, 4))
            block[:3, :3] = a
            block[2, 3] = 1.0 / m.inductance_h
            e = expm(block * h)
            cached = self._zoh_cache[h] = (e[:3, :3], e[:3, 3])
        return cached

    def _advance_free_wheels(self, v: np.ndarray, h: float, in_window: np.ndarray) -> None:
        free = np.ones(self.n_wheels, dtype=bool)
        free[in_window] = False
        dead, seized = free & self.faults.dead, free & self.faults.seized
        live = free & ~dead & ~seized
        phi, gamma = self._free_wheel_zoh(h)
        x = np.stack([self._theta[live], self._omega[live], self._current[live]])
        x = phi @ x + gamma[:, None] * v[live][None]
        self._theta[live], self._omega[live], self._current[live] = x
        # faults outside the window: dead = open circuit (i = 0, coasts under zeta), seized = still
        if np.any(dead):
            w = self.params.wheel
            rate = w.axle_damping_nm_s_per_rad / w.inertia_kg_m2
            decay = math.exp(-h * rate)
            self._theta[dead] += self._omega[dead] * (1 - decay) / rate
            self._omega[dead] *= decay
            self._current[dead] = 0.0
        self._omega[seized] = 0.0
        self._current[seized] = 0.0
