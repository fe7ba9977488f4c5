"""The MuJoCo digital twin: a :class:`omnitwin.engines.plant.Plant` with real roller contacts.

MuJoCo names and their indices come from :mod:`omnitwin.engines.mujoco.names` (its
:class:`ModelIndex` maps the generator's names to index arrays once); every per-step operation is
a vectorised numpy gather or scatter over those arrays. The slots (modules or wheels) are managed by
:mod:`omnitwin.engines.mujoco.window`, the compiled model comes from
:mod:`omnitwin.engines.mujoco.cache`, the recorded signals from
:mod:`omnitwin.engines.mujoco.diagnostics`, and the unloaded wheels are advanced by
:mod:`omnitwin.engines.freewheel`.

Two layouts of the same physics (``layout``):

* ``"full"``: every floor module is in the MuJoCo model (``build.build_floor_spec``). Simple, but
  MuJoCo 4.0.1 scales quadratically with the model size: the 10 m x 10 m floor (47k bodies)
  takes ~4 min to build cold and ~60 ms per physics step.
* ``"window"``: the model holds a pool of wheel *slots* (``build.build_window_spec``). Before each
  ``step`` every floor wheel a package can touch during the step gets a slot: the slot's hub is
  moved and turned there (``model.body_pos``, ``body_quat``) and takes the wheel's state (angle,
  speed, current), and its rollers' explicit package-roller pairs point at the packages near it.
  Wheels no package can reach give their slot back (never while a slot geom touches a package).
  Wheels outside the window carry no load, so they follow eq. 3-4 with F = 0, which is linear:
  they are advanced in numpy with MuJoCo's own one-step map (:mod:`omnitwin.engines.mujoco.unloaded`),
  so window and full layout agree. The rollers are axisymmetric, so their angles carry no state.
  ``"auto"`` picks ``"full"`` up to ``FULL_LAYOUT_MAX_MODULES`` modules, else ``"window"``.

Physics that is not plain MuJoCo:

* Motor (eq. 4, Kt != Kb): MuJoCo's ``dcmotor`` has one constant K = sqrt(Kt Kb) for torque and
  back-EMF. Feeding it V' = s V with s = sqrt(Kt / Kb) makes its current i' = s i and its torque
  K i' = Kt i, so eq. 4 holds exactly (see :func:`omnitwin.engines.mujoco.parts.motor_constants`). ``step`` takes
  the paper's voltages V as given (limits are the drive's job) and scales them;
  ``wheel_currents_a`` returns the paper's current i.
* Package viscous friction mu (eq. 1): the world-frame horizontal force -mu (vx, vy) at the
  package centre. A free joint's first three dofs are the world-frame linear velocity of the
  body origin, which is the box centre and centre of mass, so per-dof damping mu on the x and y
  dofs *is* that force. MuJoCo integrates it implicitly (``build.INTEGRATOR``, discrete) with no Python hook
  per physics step; it is set on the compiled model's ``dof_damping``.
* Faults (omnitwin/engines/faults.py): a dead motor is open-circuit, i.e. its actuator gear is 0 (no
  torque, no back-EMF, no current); a seized hub gets axle damping ``SEIZED_DAMPING_NM_S_PER_RAD``
  (implicit, so stable): a package's rim force turns it at 1e-4 rad/s per N m.
* Parked packages (off the floor, see omnitwin/sim/feed.py) get gravity compensation so they wait
  motionless instead of falling for ever.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import mujoco
import numpy as np

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.freewheel import FreeWheels
from omnitwin.engines.mujoco import build, diagnostics, names, parts
from omnitwin.engines.mujoco.cache import compile_cached
from omnitwin.engines.mujoco.unloaded import MatchedFreeWheels, one_step_map
from omnitwin.engines.mujoco.window import WINDOW_MARGIN_M, SlotPool, WheelState, check_window_margin, contact_reach_m, window_slots_needed
from omnitwin.engines.plant import BoxBody, whole_steps
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams

FULL_LAYOUT_MAX_MODULES = 100


def _quiet_mujoco_log() -> None:
    """MuJoCo writes its warnings to MUJOCO_LOG.TXT in the working directory and to the console
    by default. The twin counts them itself (``data.warning``, which stops a run), so neither is
    wanted: a run must write nothing outside --out."""
    log = mujoco.MjLogConfig.get()
    log.logto_file = False
    log.logto_console = False
    log.set()


_quiet_mujoco_log()
LAYOUTS = ("auto", "full", "window")


class MujocoPlant:
    """MuJoCo twin of the floor. Arrays are over packages (n) or floor wheels (n_wheels).

    floor, params: what to build; packages: free boxes resting on the rollers at their start
    poses; obstacles: static boxes; physics_dt_s: MuJoCo time step [s] (1 ms default; validated up to
    ``build.MAX_PHYSICS_STEP_S`` = 2 ms, see ``omnitwin validate``); faults: dead / seized
    wheels; layout: "full", "window" or "auto" (module docstring); n_slots: window pool size
    (default :func:`omnitwin.engines.mujoco.window.window_slots_needed` at window_margin_m);
    window_margin_m: the reach beyond a footprint the pool is sized for [m] (at most, and by
    default, ``window.WINDOW_MARGIN_M``; the run loop sizes it by the drive's top speed:
    ``window.window_margin_m``); mask_parked_slots: point
    parked slots' package-roller pairs at the sink geom; sleep_parked_slots: let parked window
    slots sleep (MuJoCo's sleeping islands; each fall-asleep re-solves the step, which moves the
    window off the full layout by ~0.4 mm in 2.6 s, so it is off; docs/validation.md);
    fixed_window: per package, the floor wheels the window holds for ever (bench's physical-limit
    model; the pool then never follows the packages); model: an already compiled model of exactly these inputs
    and layout (skips :func:`omnitwin.engines.mujoco.cache.compile_cached`); use_cache:
    read/write the .mjb cache.
    """

    def __init__(
        self,
        floor: Floor,
        params: ConveyorParams,
        packages: Sequence[BoxBody] = (),
        obstacles: Sequence[BoxBody] = (),
        physics_dt_s: float = build.DEFAULT_TIMESTEP_S,
        *,
        faults: WheelFaults | None = None,
        layout: str = "auto",
        n_slots: int | None = None,
        window_margin_m: float = WINDOW_MARGIN_M,
        mask_parked_slots: bool = True,
        sleep_parked_slots: bool = False,
        fixed_window: Sequence[np.ndarray] | None = None,
        model: mujoco.MjModel | None = None,
        use_cache: bool = True,
    ) -> None:
        if not (math.isfinite(physics_dt_s) and 0 < physics_dt_s <= build.MAX_PHYSICS_STEP_S):
            raise ValueError(f"physics_dt_s must be in (0, {build.MAX_PHYSICS_STEP_S}] s, got {physics_dt_s!r}")
        if layout not in LAYOUTS:
            raise ValueError(f"layout must be 'auto', 'full' or 'window', got {layout!r}")
        if layout == "auto":
            layout = "full" if floor.n_modules <= FULL_LAYOUT_MAX_MODULES else "window"
        self.layout, self.floor, self.params = layout, floor, params
        self.packages, self.obstacles, self.physics_dt_s = list(packages), list(obstacles), float(physics_dt_s)
        self.faults = faults or WheelFaults.none(floor.n_wheels)
        if self.faults.dead.shape != (floor.n_wheels,) or self.faults.seized.shape != (floor.n_wheels,):
            raise ValueError(f"faults must cover the floor's {floor.n_wheels} wheels")
        window = layout == "window"
        window_margin_m = check_window_margin(params, window_margin_m)
        if window:
            n_slots = window_slots_needed(floor, self.packages, window_margin_m) if n_slots is None else int(n_slots)
            prefixes = [names.slot_prefix(p) for p in range(n_slots)]
        else:
            prefixes = [names.module_prefix(k) for k in range(floor.n_modules)]
        if model is None:
            model = compile_cached(floor, params, self.packages, self.obstacles, n_slots=n_slots if window else None, use_cache=use_cache)
        self.model = m = model
        m.opt.timestep = self.physics_dt_s
        build.apply_contact_set(m, params.contact)
        if window and sleep_parked_slots:
            m.opt.enableflags |= int(mujoco.mjtEnableBit.mjENBL_SLEEP)
        self.index = names.ModelIndex(m, prefixes, self.packages, with_base=window)
        mu = params.friction.package_viscous_n_s_per_m
        for dof in self.index.pkg_dof:
            m.dof_damping[dof : dof + 2] = mu  # eq. 1 mu on world x, y (see module docstring)
        _, self._voltage_scale = parts.motor_constants(params)
        self.mj_step_wall_s = 0.0  # wall time inside mj_step [s], which releases the GIL (omnitwin bench --envs: the threads' bound)
        self.data = mujoco.MjData(m)
        self._wheels = WheelState.zeros(floor.n_wheels)  # authoritative for wheels without a slot
        self._free_wheels = FreeWheels(params)
        self._size_xy = np.array([p.size_xy for p in self.packages]).reshape(-1, 2)
        # the rollers: a slot's geoms that can touch a package (broad phase, or an explicit pair)
        can_touch = (m.geom_contype != 0) | np.isin(np.arange(m.ngeom), m.pair_geom2)
        self._roller_geoms = np.flatnonzero((self.index.geom_slot >= 0) & can_touch)
        self._height_m = np.array([p.height_m for p in self.packages])
        self._r_w = params.wheel.radius_m
        self._fixed_window = None if fixed_window is None else [np.asarray(w, dtype=np.int64) for w in fixed_window]
        self.slots = SlotPool(
            m,
            self.data,
            self.index,
            floor,
            self.faults,
            self._wheels,
            voltage_scale=self._voltage_scale,
            axle_damping=params.wheel.axle_damping_nm_s_per_rad,
            reach_m=contact_reach_m(params),
            window=window,
            mask_parked=mask_parked_slots,
            margin_m=window_margin_m,
        )
        self._update_parking()
        if window:
            self._free_wheels = self._matched_free_wheels()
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
        return self.slots.n_slots

    def step(self, wheel_voltages_v: np.ndarray, duration_s: float) -> None:
        """Hold the (n_wheels,) terminal voltages [V], as given, for duration_s [s] (a whole number of physics steps)."""
        v = np.asarray(wheel_voltages_v, dtype=np.float64)
        if v.shape != (self.n_wheels,):
            raise ValueError(f"wheel_voltages_v must have shape ({self.n_wheels},), got {v.shape}")
        v = np.where(self.faults.dead | self.faults.seized, 0.0, v)  # open circuit: no current either
        n = whole_steps(duration_s, self.physics_dt_s)
        k = self._steps_per_update(n, duration_s)
        if k == n:
            self._advance(v, n, duration_s)
            return
        while n > 0:  # a box too fast for one window update: updates of k whole physics steps, k re-measured before each
            self._advance(v, k, k * self.physics_dt_s)
            n -= k
            k = self._steps_per_update(n, n * self.physics_dt_s) if n else 0

    def _steps_per_update(self, n: int, duration_s: float) -> int:
        """How many of the next n physics steps one window update covers (all n unless a box is too fast for one)."""
        if self.layout != "window" or self._fixed_window is not None:
            return n
        velocities, spin = self._package_motion()
        return self.slots.steps_per_update(velocities, spin, self._size_xy, duration_s, n)

    def _advance(self, v: np.ndarray, n: int, duration_s: float) -> None:
        """n physics steps (duration_s [s]) at voltages v, after one window update for them."""
        if self.layout == "window":
            self._update_window(duration_s)
        active = self.slots.active()
        idx = self.index
        wheels = self.slots.slot_wheels(np.flatnonzero(active))  # (A, k) floor wheels of the active slots
        ctrl = self.data.ctrl
        ctrl[idx.motor.reshape(-1)] = 0.0
        ctrl[idx.motor[active].reshape(-1)] = self._voltage_scale * v[wheels.reshape(-1)]
        start = time.perf_counter()
        mujoco.mj_step(self.model, self.data, nstep=n)
        self.mj_step_wall_s += time.perf_counter() - start
        if self.layout == "window":
            free = np.ones(self.n_wheels, dtype=bool)
            free[wheels.reshape(-1)] = False
            w = self._wheels
            self._free_wheels.advance(w.theta_rad, w.omega_rad_s, w.current_a, v, duration_s, free, self.faults.dead, self.faults.seized)
            self.slots.pull(np.flatnonzero(active))

    def package_poses(self) -> np.ndarray:
        """(n, 3) x [m], y [m], yaw [rad] (yaw of the box's long axis, in (-pi, pi])."""
        qpos = self.data.qpos
        a = self.index.pkg_qpos
        w, x, y, z = (qpos[a + 3 + k] for k in range(4))
        yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        return np.column_stack([qpos[a], qpos[a + 1], yaw])

    def package_velocities(self) -> np.ndarray:
        """(n, 2) world-frame velocities of the package centres [m/s]."""
        qvel = self.data.qvel
        a = self.index.pkg_dof
        return np.stack([qvel[a], qvel[a + 1]], axis=1)

    def package_heights_m(self) -> np.ndarray:
        """(n,) z of the package centres [m] (rest height: parts.envelope_top_z_m + height / 2)."""
        return self.data.qpos[self.index.pkg_qpos + 2].copy()

    def package_yaw_rates_rad_s(self) -> np.ndarray:
        """(n,) world-frame yaw rates [rad/s]."""
        return self.data.cvel[self.index.pkg_body, 2].copy()  # cvel = [angular; linear], world frame

    def wheel_angles_rad(self) -> np.ndarray:
        """(n_wheels,) hub angles [rad] (which rollers face up)."""
        if self.layout == "full":
            return self.data.qpos[self.index.axle_qpos.reshape(-1)].copy()
        return self._wheels.theta_rad.copy()

    def wheel_speeds_rad_s(self) -> np.ndarray:
        """(n_wheels,) hub speeds [rad/s]; positive moves the top of the rim along d_j."""
        if self.layout == "full":
            return self.data.qvel[self.index.axle_dof.reshape(-1)].copy()
        return self._wheels.omega_rad_s.copy()

    def wheel_currents_a(self) -> np.ndarray:
        """(n_wheels,) the paper's armature current i = i' / s [A] (see module docstring)."""
        if self.layout == "full":
            return self.data.act[self.index.motor_act.reshape(-1)] / self._voltage_scale
        return self._wheels.current_a.copy()

    def place_package(self, i: int, xyyaw: tuple[float, float, float]) -> None:
        """Teleport package i to rest at pose xyyaw [m, m, rad] with zero velocity (feeds)."""
        x, y, yaw = (float(c) for c in xyyaw)
        a, dof = self.index.pkg_qpos[i], self.index.pkg_dof[i]
        self.data.qpos[a : a + 7] = [x, y, parts.envelope_top_z_m(self.params) + self._height_m[i] / 2, math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
        self.data.qvel[dof : dof + 6] = 0.0
        self._update_parking()
        if self.layout == "window":
            self._update_window(0.0)
        mujoco.mj_forward(self.model, self.data)

    def set_state(
        self,
        *,
        wheel_speeds_rad_s: np.ndarray | None = None,
        wheel_currents_a: np.ndarray | None = None,
        package_velocities: np.ndarray | None = None,
        wheel_angles_rad: np.ndarray | None = None,
    ) -> None:
        """Overwrite part of the state (initial conditions for tests and warm starts): (n_wheels,)
        hub speeds [rad/s], (n_wheels,) paper currents [A], (n, 2) package velocities [m/s],
        (n_wheels,) hub angles [rad]."""
        active = np.flatnonzero(self.slots.active())
        self.slots.pull(active)
        wheels = {"omega_rad_s": wheel_speeds_rad_s, "current_a": wheel_currents_a, "theta_rad": wheel_angles_rad}
        for name, value in wheels.items():
            if value is not None:
                getattr(self._wheels, name)[:] = np.broadcast_to(value, (self.n_wheels,))
        if any(value is not None for value in wheels.values()):
            self.slots.push(active, reset_rollers=False)
        if package_velocities is not None:
            v = np.broadcast_to(package_velocities, (len(self.packages), 2))
            self.data.qvel[self.index.pkg_dof] = v[:, 0]
            self.data.qvel[self.index.pkg_dof + 1] = v[:, 1]
        mujoco.mj_forward(self.model, self.data)

    def warnings(self) -> dict[str, int]:
        """MuJoCo warning counts since construction, by mjtWarning name (e.g. 'mjWARN_BADQACC')."""
        return diagnostics.warning_counts(self.data)

    def warning_count(self) -> int:
        """MuJoCo warnings since construction, all kinds."""
        return int(np.sum(self.data.warning.number))  # the array: iterating the stats costs ~0.1 ms a call

    def warning_message(self) -> str | None:
        """None, or which MuJoCo warnings fired (the run loop stops on it)."""
        return diagnostics.warning_message(self.data)

    def close(self) -> None:
        """Drop the MjData (its arena is GBs of address space on big floors); the plant is unusable afterwards."""
        self.slots.data = None
        self.data = None

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Per package (n,): contact_count, contact_normal_force_n, wheels_under_count,
        slip_m_per_s = |v - v_noslip| (:func:`omnitwin.engines.mujoco.diagnostics.slip_fit`),
        height_m; noslip_velocity_m_s (n, 2); warnings_total (1,); window_slots_used (1,)."""
        count, force = diagnostics.contact_loads(self.data, self.index.geom_package, len(self.packages))
        under, slip, noslip = diagnostics.slip_fit(
            self.floor, self.package_poses(), self.package_velocities(), self._size_xy, self._r_w * self.wheel_speeds_rad_s()
        )
        return {
            "contact_count": count,
            "contact_normal_force_n": force,
            "wheels_under_count": under,
            "slip_m_per_s": slip,
            "noslip_velocity_m_s": noslip,
            "height_m": self.package_heights_m(),
            "warnings_total": np.array([self.warning_count()]),
            "window_slots_used": np.array([int(np.count_nonzero(self.slots.active()))]),
        }

    def package_friction(self, i: int) -> dict[str, float]:
        """Contact forces, friction power and sliding friction of package i now
        (:func:`omnitwin.engines.mujoco.diagnostics.package_friction`; for validation)."""
        return diagnostics.package_friction(self.model, self.data, int(self.index.pkg_body[i]))

    def package_clearance_m(self, i: int) -> float:
        """Gap [m] between package i and the nearest roller (< 0: penetration; for validation,
        :func:`omnitwin.engines.mujoco.diagnostics.package_clearance_m`)."""
        return diagnostics.package_clearance_m(self.model, self.data, int(self.index.pkg_geom[i]), self._roller_geoms)

    # --- internals ----------------------------------------------------------------------------
    def _update_parking(self) -> None:
        """Gravity compensation for packages off the floor (parked), none for the others."""
        on_floor = self.floor.contains_xy(self.package_poses()[:, :2]) if self.packages else np.zeros(0, bool)
        self.model.body_gravcomp[self.index.pkg_body] = np.where(on_floor, 0.0, 1.0)
        parked = np.flatnonzero(~on_floor)
        for i in parked:  # hold them still
            self.data.qvel[self.index.pkg_dof[i] : self.index.pkg_dof[i] + 6] = 0.0

    def _matched_free_wheels(self) -> MatchedFreeWheels:
        """MuJoCo's one-step maps of slot 0's first hub, driven and open-circuit (gear 0), probed
        while every slot is still parked (so it touches nothing and has its unfaulted gear)."""
        m, idx = self.model, self.index
        motor, qpos, dof = int(idx.motor[0, 0]), int(idx.axle_qpos[0, 0]), int(idx.axle_dof[0, 0])
        live = one_step_map(m, motor, qpos, dof, self._voltage_scale)
        gear = m.actuator_gear[motor, 0]
        m.actuator_gear[motor, 0] = 0.0
        dead = one_step_map(m, motor, qpos, dof, self._voltage_scale)
        m.actuator_gear[motor, 0] = gear
        return MatchedFreeWheels(self.params, live, dead, self.physics_dt_s)

    def _update_window(self, duration_s: float) -> None:
        if self._fixed_window is not None:
            self.slots.assign(self._fixed_window, duration_s)
            return
        velocities, spin = self._package_motion()
        self.slots.update(self.package_poses(), velocities, spin, self._size_xy, duration_s)

    def _package_motion(self) -> tuple[np.ndarray, np.ndarray]:
        """(n, 2) planar velocities [m/s] and (n,) |world yaw rate| [rad/s] of the boxes: each free
        joint's local angular velocity turned by its orientation."""
        w_local = self.data.qvel[self.index.pkg_dof[:, None] + np.arange(3, 6)]
        spin = np.abs(np.einsum("nj,nj->n", self.data.xmat[self.index.pkg_body, 6:9], w_local))
        return self.package_velocities(), spin
