"""The pool of slots of the MuJoCo twin: which floor wheels each slot simulates.

In the full layout a slot is a floor module (three wheels) and slot k is module k for ever. In
the window layout (see :mod:`omnitwin.engines.mujoco.plant`) a slot is one wheel (hub + rollers +
motor) and follows the packages: before each control step every floor wheel that a package can
touch during that step (its centre within the footprint grown by :func:`contact_reach_m`, the
package's motion over the step and ``WINDOW_SAFETY_M``) gets a slot, whose hub (a kinematic
tree's root) is moved and turned there (``model.body_pos``, ``body_quat``) and takes the wheel's state;
wheels no package can reach give their slot back (never while a slot geom touches a package).
The window model's rollers are out of the broad phase: package-roller contact goes through
explicit pairs, which the pool points at the packages near each slot's wheel (``pair_geom1``); a
parked slot's pairs point at a static sink geom far below the floor, so it touches nothing.

The pool also sets each slot's fault configuration (gear, axle damping) for the wheels it holds.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.mujoco.build import slot_parking_xyz
from omnitwin.engines.mujoco.names import ModelIndex
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams, DriveLimits, ModuleGeometry, combine_limits, voltage_cap_v

# Window reach beyond a package footprint that the pool is sized for [m], at most (the drive's top
# speed sets less: window_margin_m): a roller touches a package up to contact_reach_m (3.4 cm) from
# its wheel centre, and a package at 7 m/s moves 0.07 m in a 10 ms control step (a faster box gets
# several window updates in a step: steps_per_update).
WINDOW_MARGIN_M = 0.12
# The pool is sized for a box moving up to this times the drive's top rim speed: with three drive
# directions 60 deg apart, one of them has |d_k . v| >= cos 30 deg |v|, so a box the rollers carry
# without slip translates at most 1.155x the rim speed. The window's reach also counts spin (spin x
# half-diagonal: up to about 4x the rim speed for a spinning 0.8 x 0.4 m box) and a box pushed by
# another: such a box is still simulated exactly, the window then updates several times per
# control step (steps_per_update).
POOL_SPEED_FACTOR = 1.25
# The margin also leaves room for a box this fast over one physics step: faster than that, one
# physics step would carry it beyond the window, and the run stops (step_reach_m).
SPLIT_SPEED_M_S = 10.0
# Added to every step's reach [m]: a tilted box's footprint, and round-off at the edge.
WINDOW_SAFETY_M = 0.01
# The reach of a step is rounded up to this [m], so the footprint index keeps a few sizes only.
REACH_QUANTUM_M = 0.01
# A roller's pair points at a box only if it can reach it within the step (see SlotPool._rollers_close), with this to spare [m].
ROLLER_SAFETY_M = 0.002
# Pool sizing: most wheel centres in the grown footprint over POSE_SAMPLES^2 positions in one
# lattice cell x YAW_SAMPLES yaws, plus POOL_SPARE_FRACTION and POOL_SPARE_WHEELS for poses
# between the samples.
POSE_SAMPLES, YAW_SAMPLES = 8, 12
POOL_SPARE_FRACTION, POOL_SPARE_WHEELS = 0.1, 2
# Axle damping of a seized hub: a 10 N rim force turns it at 3e-4 rad/s (1e-5 m/s at the rim).
# Much more trips MuJoCo's "huge qacc" check (explicit qacc = -D w / I_W) for a wheel seized
# while turning.
SEIZED_DAMPING_NM_S_PER_RAD = 1e3


def contact_reach_m(params: ConveyorParams) -> float:
    """Farthest a roller's surface lies from its wheel centre in the floor plane [m]: r_W along the
    drive direction, a row's offset (width / 4) plus the roller radius along the axle."""
    w = params.wheel
    return math.hypot(w.radius_m, 0.25 * w.width_m + w.roller_radius_m)


def window_margin_m(params: ConveyorParams, limits: DriveLimits, control_period_s: float, physics_step_s: float) -> float:
    """The reach beyond a footprint that a pool is sized for [m]: the contact reach, the safety,
    and the larger of a control step's motion at POOL_SPEED_FACTOR x the drive's top rim speed (the
    parameter set's drive limits tightened by ``limits``) and a physics step's at SPLIT_SPEED_M_S,
    rounded up to REACH_QUANTUM_M; at most WINDOW_MARGIN_M, which is also the margin of a drive
    without a speed cap."""
    k_v = params.rim_speed_per_volt_m_per_s
    top_rim_speed = k_v * voltage_cap_v(combine_limits(limits, params.drive), k_v)
    motion = max(POOL_SPEED_FACTOR * top_rim_speed * control_period_s, SPLIT_SPEED_M_S * physics_step_s)
    if not math.isfinite(motion):
        return WINDOW_MARGIN_M
    reach = contact_reach_m(params) + WINDOW_SAFETY_M + motion
    return min(WINDOW_MARGIN_M, REACH_QUANTUM_M * math.ceil(reach / REACH_QUANTUM_M - 1e-9))


def check_window_margin(params: ConveyorParams, margin_m: float) -> float:
    """margin_m [m] if a pool can be sized for it: a whole number of REACH_QUANTUM_M (a step's
    rounded reach then never exceeds it), above the contact reach and safety, at most
    WINDOW_MARGIN_M; else a ValueError."""
    smallest = contact_reach_m(params) + WINDOW_SAFETY_M
    whole = math.isfinite(margin_m) and abs(margin_m / REACH_QUANTUM_M - round(margin_m / REACH_QUANTUM_M)) < 1e-9
    if not (whole and smallest < margin_m <= WINDOW_MARGIN_M + 1e-12):
        raise ValueError(f"window_margin_m must be a whole number of {REACH_QUANTUM_M:g} m in ({smallest:.3f}, {WINDOW_MARGIN_M:g}] m, got {margin_m!r}")
    return float(margin_m)


# Above this many wheels under one footprint no window fits the twin's body cap (17 bodies a slot,
# scenario/limits.py: MUJOCO_MAX_BODIES), so the pool is not sampled: the mean count, a lower bound
# on the most, already refuses the model, and sampling a 100 m box would take gigabytes.
SAMPLED_MAX_WHEELS = 3_000


@functools.cache
def _most_wheels_in(module: ModuleGeometry, length_m: float, width_m: float) -> int:
    """Most wheel centres inside a length x width rectangle over sampled poses (POSE_SAMPLES,
    YAW_SAMPLES) in the module lattice, away from a floor's edges; for a rectangle whose mean count
    (3 wheels per module area) exceeds SAMPLED_MAX_WHEELS, that mean."""
    mean = 3.0 * length_m * width_m / (math.sqrt(3.0) / 2.0 * module.width_m**2)
    if mean > SAMPLED_MAX_WHEELS:
        return math.ceil(mean)
    side = math.hypot(length_m, width_m) + 4 * module.width_m
    patch = Floor(side, side, module=module)
    pitch_x, pitch_y = module.width_m, module.width_m * math.sqrt(3.0)
    u = (np.arange(POSE_SAMPLES) + 0.5) / POSE_SAMPLES
    xs, ys, yaws = side / 2 + pitch_x * u, side / 2 + pitch_y * u, math.pi * np.arange(YAW_SAMPLES) / YAW_SAMPLES
    poses = np.array([(x, y, a) for x in xs for y in ys for a in yaws])
    sets = patch.wheels_under(poses, np.tile([length_m, width_m], (len(poses), 1)))
    return max(len(s) for s in sets)


def window_slots_needed(floor: Floor, packages: Sequence[BoxBody], margin_m: float = WINDOW_MARGIN_M) -> int:
    """Pool size in wheels: per package, the most wheels whose centre can lie inside its footprint
    grown by margin_m on every side (sampled, :func:`_most_wheels_in`) plus the spare, summed; at
    most the floor's wheels."""
    per = [_most_wheels_in(floor.module, p.length_m + 2 * margin_m, p.width_m + 2 * margin_m) for p in packages]
    total = sum(math.ceil((1 + POOL_SPARE_FRACTION) * n) + POOL_SPARE_WHEELS for n in per)
    return max(1, min(floor.n_wheels, total))


# Only parked slots may sleep (MuJoCo's sleeping islands, on in the window model): an active
# slot's motor would not wake its tree (actuation is computed after the position stage).
SLEEP_PARKED, SLEEP_ACTIVE = int(mujoco.mjtSleepPolicy.mjSLEEP_ALLOWED), int(mujoco.mjtSleepPolicy.mjSLEEP_NEVER)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n, 4) Hamilton products a b of (n, 4) quaternions (w, x, y, z)."""
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    w = aw * bw - ax * bx - ay * by - az * bz
    x = aw * bx + ax * bw + ay * bz - az * by
    y = aw * by - ax * bz + ay * bw + az * bx
    z = aw * bz + ax * by - ay * bx + az * bw
    return np.column_stack([w, x, y, z])


@dataclass
class WheelState:
    """The floor's wheel state, authoritative for wheels without a slot: (n_wheels,) each."""

    theta_rad: np.ndarray
    omega_rad_s: np.ndarray
    current_a: np.ndarray  # the paper's current i (MuJoCo's activation is voltage_scale * i)

    @classmethod
    def zeros(cls, n_wheels: int) -> WheelState:
        return cls(np.zeros(n_wheels), np.zeros(n_wheels), np.zeros(n_wheels))


class SlotPool:
    """Slot <-> unit assignment of one model and data (module docstring); a unit is a floor module
    (full layout, k = 3 wheels per slot) or a floor wheel (window, k = 1).

    idx: the model's index adapter; state: the floor wheel state the slots exchange with;
    voltage_scale: s of the dcmotor mapping (activation = s i); axle_damping: zeta [N m s/rad];
    reach_m: contact reach of a wheel [m] (:func:`contact_reach_m`); window: slots move (else
    slot k is module k); mask_parked: point parked slots' pairs at the sink (else they keep
    their last packages, which the bounding-sphere test rejects from 1 m below the floor).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        idx: ModelIndex,
        floor: Floor,
        faults: WheelFaults,
        state: WheelState,
        *,
        voltage_scale: float,
        axle_damping: float,
        reach_m: float,
        window: bool,
        mask_parked: bool,
        margin_m: float = WINDOW_MARGIN_M,
    ) -> None:
        self.model, self.data, self.idx, self.floor, self.faults, self.state = model, data, idx, floor, faults, state
        self.voltage_scale = voltage_scale
        self.window = window
        self.k = idx.wheels_per_slot
        n_slot, n_unit = len(idx.motor), floor.n_wheels // self.k
        self.slot_unit = np.arange(n_slot) if not window else np.full(n_slot, -1, dtype=np.int64)
        self.unit_slot = np.arange(n_unit) if not window else np.full(n_unit, -1, dtype=np.int64)
        self._gear = model.actuator_gear[:, 0].copy()
        self._axle_damping = axle_damping
        self._reach_m = reach_m
        self._margin_m = margin_m  # the reach the pool was sized for (window_slots_needed)
        self._mask_parked = mask_parked
        if window:
            # a hub's parked pose as compiled; on floor wheel w it is turned by w's axle angle th
            # about z (drive = (-sin th, cos th)) and moved to the wheel, the axle height kept
            self._park_pos, self._park_quat = model.body_pos[idx.base].copy(), model.body_quat[idx.base].copy()
            self._axle_z = self._park_pos[:, 2] - np.array([slot_parking_xyz(s)[2] for s in range(n_slot)])
            drive = floor.wheel_drive_xy
            th = np.arctan2(-drive[:, 0], drive[:, 1])
            self._wheel_quat = np.column_stack([np.cos(th / 2), np.zeros_like(th), np.zeros_like(th), np.sin(th / 2)])
            model.tree_sleep_policy[idx.slot_tree] = SLEEP_PARKED
        self._pair_body2 = model.geom_bodyid[model.pair_geom2] if model.npair else np.zeros(0, dtype=np.int64)
        self._roller_geoms = model.pair_geom2[idx.slot_pairs[:, 0, :]] if model.npair else np.zeros((n_slot, 0), dtype=np.int64)  # (P, R)
        self._orbit_m = float(np.max(np.linalg.norm(model.body_pos[model.geom_bodyid[self._roller_geoms[0]]], axis=1))) if model.npair else 0.0
        self._pairs_per_roller = idx.slot_pairs.shape[1] if window else 0
        for s in range(n_slot):
            if self.slot_unit[s] >= 0:
                self._configure_faults(s)

    @property
    def n_slots(self) -> int:
        return len(self.slot_unit)

    @property
    def slot_module(self) -> np.ndarray:
        """(P,) the floor module of each slot of the full layout (-1: parked)."""
        return self.slot_unit

    def active(self) -> np.ndarray:
        """(P,) bool: slots that hold a unit."""
        return self.slot_unit >= 0

    def slot_wheels(self, slots: np.ndarray) -> np.ndarray:
        """(len(slots), k) floor wheels of the given active slots."""
        return self.k * self.slot_unit[np.asarray(slots, dtype=np.int64), None] + np.arange(self.k)

    def _motion_m(self, velocities: np.ndarray, spin_rad_s: np.ndarray, size_xy: np.ndarray, duration_s: float) -> np.ndarray:
        """(n,) how far each package's footprint can move in duration_s [s]: speed + spin x half-diagonal.
        A non-finite velocity is a broken state that MuJoCo's own step reports (mjWARN_BADQVEL, which
        stops the run with its time and cause); the window keeps its finite footprints meanwhile."""
        with np.errstate(invalid="ignore"):
            motion = (np.linalg.norm(velocities, axis=1) + spin_rad_s * 0.5 * np.hypot(size_xy[:, 0], size_xy[:, 1])) * duration_s
        return np.where(np.isfinite(motion), motion, 0.0)

    def steps_per_update(self, velocities: np.ndarray, spin_rad_s: np.ndarray, size_xy: np.ndarray, duration_s: float, steps: int) -> int:
        """How many of the next ``steps`` physics steps (duration_s [s] in all) one window update may
        cover: all of them when no package moves more than the pool's margin allows in duration_s (at
        the largest margin, any box slower than about 7.6 m/s in a 10 ms step), else as many as keep every package within it, at
        least 1 (a box faster than that in one physics step stops the run at the update)."""
        motion = self._motion_m(velocities, spin_rad_s, size_xy, duration_s)
        allowed = self._margin_m - self._reach_m - WINDOW_SAFETY_M
        if not len(motion) or np.max(motion) <= allowed:
            return steps
        return int(max(1, min(steps, math.floor(allowed / (np.max(motion) / steps)))))

    def step_reach_m(self, velocities: np.ndarray, spin_rad_s: np.ndarray, size_xy: np.ndarray, duration_s: float) -> np.ndarray:
        """(n,) how far beyond its footprint each package can touch a wheel centre during the next
        duration_s [s]: contact reach + motion (speed + spin x half-diagonal) + safety, rounded up."""
        motion = self._motion_m(velocities, spin_rad_s, size_xy, duration_s)
        if len(motion) and np.max(motion) > self._margin_m - self._reach_m - WINDOW_SAFETY_M:
            raise RuntimeError(f"a package moves {np.max(motion):.3f} m in one step: more than the window margin allows")
        reach = self._reach_m + motion + WINDOW_SAFETY_M
        return REACH_QUANTUM_M * np.ceil(reach / REACH_QUANTUM_M - 1e-9)

    def update(self, poses: np.ndarray, velocities: np.ndarray, spin_rad_s: np.ndarray, size_xy: np.ndarray, duration_s: float) -> None:
        """Give slots to the wheels the (n, 3) package poses can reach in duration_s, take them from
        the others, and point the pairs of every slot at the packages near its wheel."""
        reach = self.step_reach_m(velocities, spin_rad_s, size_xy, duration_s)
        self.assign(self.floor.wheels_under(poses, size_xy + 2 * reach[:, None]) if len(poses) else [], duration_s)

    def assign(self, near: list[np.ndarray], duration_s: float) -> None:
        """Slots for exactly the wheels of ``near`` (per package, the floor wheels it can touch) and
        those touching a package; the others are parked. Pairs point at the packages near or touching,
        from the rollers that can reach them in the next duration_s [s] (0: every roller)."""
        needed = np.zeros(self.floor.n_wheels, dtype=bool)
        for wheels in near:
            needed[wheels] = True
        touching = self.touching()
        release = np.flatnonzero((self.slot_unit >= 0) & ~touching.any(axis=1))
        release = release[~needed[self.slot_unit[release]]]
        if len(release):
            self.pull(release)
            for s in release:
                self.unit_slot[self.slot_unit[s]] = -1
                self.slot_unit[s] = -1
                self._park(int(s))
        new_wheels = np.flatnonzero(needed & (self.unit_slot < 0))
        free = np.flatnonzero(self.slot_unit < 0)
        if len(new_wheels) > len(free):
            raise RuntimeError(f"window pool of {self.n_slots} wheel slots exhausted ({len(new_wheels) - len(free)} short): raise n_slots")
        slots = free[: len(new_wheels)]
        assert self.idx.base is not None  # update() runs in the window layout only, whose model has slot bases
        self.slot_unit[slots] = new_wheels
        self.unit_slot[new_wheels] = slots
        bodies = self.idx.base[slots]
        self.model.body_pos[bodies, :2] = self.floor.wheel_xy[new_wheels]
        self.model.body_pos[bodies, 2] = self._axle_z[slots]
        self.model.body_quat[bodies] = _quat_mul(self._wheel_quat[new_wheels], self._park_quat[slots])
        self.model.tree_sleep_policy[self.idx.slot_tree[slots]] = SLEEP_ACTIVE
        for s in slots:
            self._configure_faults(s)
        if len(new_wheels):
            self.push(slots)
        fresh = np.zeros(self.n_slots, dtype=bool)
        fresh[slots] = True
        self._point_pairs(near, touching, duration_s, fresh)

    def touching(self) -> np.ndarray:
        """(P, n) bool: slot s has a contact with package i now."""
        n = len(self.idx.pkg_geom)
        touching = np.zeros((self.n_slots, n), dtype=bool)
        d = self.data
        if d.ncon:
            g = d.contact.geom.reshape(-1, 2)
            s, p = self.idx.geom_slot[g], self.idx.geom_package[g]
            for a, b in ((0, 1), (1, 0)):
                hit = (s[:, a] >= 0) & (p[:, b] >= 0)
                touching[s[hit, a], p[hit, b]] = True
        return touching

    def _point_pairs(self, near: list[np.ndarray], touching: np.ndarray, duration_s: float, fresh: np.ndarray) -> None:
        """Targets of every slot's K pairs per roller: the packages near or touching its wheel whose
        box that roller can reach during the next duration_s (:meth:`_rollers_close`), else the sink."""
        if not self.window or self._pairs_per_roller == 0:
            return
        touch = touching.copy()
        for i, wheels in enumerate(near):
            touch[self.unit_slot[wheels], i] = True
        counts = touch.sum(axis=1)
        if np.any(counts > self._pairs_per_roller):
            raise RuntimeError(f"a wheel is near {int(np.max(counts))} packages; the window model has pairs for {self._pairs_per_roller}")
        m, pairs, sink = self.model, self.idx.slot_pairs, self.idx.sink_geom
        geom1 = np.full(pairs.shape, sink, dtype=np.int64)  # (P, K, R)
        if not self._mask_parked:
            parked = ~self.active()
            geom1[parked] = m.pair_geom1[pairs[parked]]
        slot, pkg = np.nonzero(touch)
        rank = np.arange(len(slot)) - np.searchsorted(slot, slot)  # k-th package of its slot
        close = self._rollers_close(slot, pkg, duration_s) | fresh[slot, None] | touching[slot, pkg][:, None]
        geom1[slot, rank] = np.where(close, self.idx.pkg_geom[pkg][:, None], sink)
        m.pair_geom1[pairs] = geom1
        # signature as MuJoCo's compiler writes it: (body1 << 16) + body2, body1 < body2
        m.pair_signature[pairs] = (m.geom_bodyid[geom1] << 16) + self._pair_body2[pairs]

    def _rollers_close(self, slot: np.ndarray, pkg: np.ndarray, duration_s: float) -> np.ndarray:
        """(C, R) bool: roller r of slot slot[c] can touch package pkg[c]'s box within duration_s plus
        one physics step (positions are the last step's kinematics): its centre within its bounding
        radius, the box's and the roller's motion over that time, and ROLLER_SAFETY_M of the box."""
        if duration_s <= 0 or len(slot) == 0:
            return np.ones((len(slot), self._roller_geoms.shape[1]), dtype=bool)
        d, m, idx = self.data, self.model, self.idx
        g = self._roller_geoms[slot]  # (C, R)
        body = idx.pkg_body[pkg]
        rot = d.xmat[body].reshape(-1, 3, 3)
        rel = np.einsum("cji,crj->cri", rot, d.geom_xpos[g] - d.xpos[body][:, None, :])  # box frame
        half = m.geom_size[idx.pkg_geom[pkg]][:, None, :]
        dist = np.linalg.norm(rel - np.clip(rel, -half, half), axis=2)
        dof = idx.pkg_dof[pkg][:, None]
        spin = np.linalg.norm(d.qvel[dof + np.arange(3, 6)], axis=1)
        box_speed = np.linalg.norm(d.qvel[dof + np.arange(3)], axis=1) + spin * np.linalg.norm(half[:, 0], axis=1)
        roller_speed = np.abs(d.qvel[idx.axle_dof[slot, 0]]) * self._orbit_m
        horizon = duration_s + m.opt.timestep
        return dist <= m.geom_rbound[g] + ((box_speed + roller_speed) * horizon + ROLLER_SAFETY_M)[:, None]

    def push(self, slots: np.ndarray, reset_rollers: bool = True) -> None:
        """Floor wheel state -> MuJoCo hubs of the given slots (and their rollers to rest)."""
        d, idx = self.data, self.idx
        for s in slots if reset_rollers else ():
            d.qpos[idx.slot_qpos[s]] = 0.0
            d.qvel[idx.slot_dofs[s]] = 0.0
            d.qacc_warmstart[idx.slot_dofs[s]] = 0.0
        slots = np.asarray(slots, dtype=np.int64)
        if len(slots) == 0:
            return
        k = self.slot_wheels(slots).reshape(-1)
        d.qpos[idx.axle_qpos[slots].reshape(-1)] = self.state.theta_rad[k]
        omega = self.state.omega_rad_s[k]
        d.qvel[idx.axle_dof[slots].reshape(-1)] = np.where(omega == 0.0, -0.0, omega)  # -0.0 wakes a sleeping tree, nothing else
        d.act[idx.motor_act[slots].reshape(-1)] = self.voltage_scale * self.state.current_a[k]

    def pull(self, slots: np.ndarray) -> None:
        """MuJoCo hubs of the given slots -> floor wheel state."""
        slots = np.asarray(slots, dtype=np.int64)
        if len(slots) == 0:
            return
        d, idx = self.data, self.idx
        k = self.slot_wheels(slots).reshape(-1)
        self.state.theta_rad[k] = d.qpos[idx.axle_qpos[slots].reshape(-1)]
        self.state.omega_rad_s[k] = d.qvel[idx.axle_dof[slots].reshape(-1)]
        self.state.current_a[k] = d.act[idx.motor_act[slots].reshape(-1)] / self.voltage_scale

    def _configure_faults(self, s: int) -> None:
        """Gear and axle damping of slot s's motors for the faults of the wheels it holds."""
        k = self.slot_wheels(np.array([s]))[0]
        dead_or_seized = self.faults.dead[k] | self.faults.seized[k]
        motors = self.idx.motor[s]
        self.model.actuator_gear[motors, 0] = np.where(dead_or_seized, 0.0, self._gear[motors])
        self.model.dof_damping[self.idx.axle_dof[s]] = np.where(self.faults.seized[k], SEIZED_DAMPING_NM_S_PER_RAD, self._axle_damping)

    def _park(self, s: int) -> None:
        assert self.idx.base is not None  # parking moves slots: window layout only, whose model has slot bases
        self.model.body_pos[self.idx.base[s]] = self._park_pos[s]
        self.model.body_quat[self.idx.base[s]] = self._park_quat[s]
        self.model.tree_sleep_policy[self.idx.slot_tree[s]] = SLEEP_PARKED
        d = self.data
        d.qpos[self.idx.slot_qpos[s]] = 0.0
        d.qvel[self.idx.slot_dofs[s]] = 0.0
        d.qacc_warmstart[self.idx.slot_dofs[s]] = 0.0
        d.act[self.idx.motor_act[s]] = 0.0
