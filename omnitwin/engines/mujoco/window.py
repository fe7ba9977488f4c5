"""The pool of module slots of the MuJoCo twin: which floor module each slot simulates.

In the full layout slot k is floor module k for ever. In the window layout (see
:mod:`omnitwin.engines.mujoco.plant`) a slot follows the packages: before each step every module
with a wheel within ``WINDOW_MARGIN_M`` of a package footprint gets a slot, whose static base body
is moved there (``model.body_pos``) and whose three hubs take the module's wheel state; modules
no package is near give their slot back (never while a slot geom touches a package). A parked
slot also leaves the broad phase (its bodies' compiled collision masks are zeroed).

The pool also sets each slot's fault configuration (gear, axle damping) for the module it holds.
"""

from __future__ import annotations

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

# Window reach beyond a package footprint [m]: a roller touches a package up to ~0.03 m from its
# wheel centre, and a package at 7 m/s moves 0.07 m in a 10 ms control step (faster is refused).
WINDOW_MARGIN_M = 0.12
# Axle damping of a seized hub: a 10 N rim force turns it at 3e-4 rad/s (1e-5 m/s at the rim).
# Much more trips MuJoCo's "huge qacc" check (explicit qacc = -D w / I_W) for a wheel seized
# while turning.
SEIZED_DAMPING_NM_S_PER_RAD = 1e3
MODULE_AREA_FACTOR = math.sqrt(3.0) / 2.0  # hexagon area = this * width^2


def window_slots_needed(floor: Floor, packages: Sequence[BoxBody], margin_m: float = WINDOW_MARGIN_M) -> int:
    """Pool size: per package, the modules with a wheel inside its footprint grown by margin_m,
    in any orientation (the grown box, grown again by a wheel's 0.12 m offset from its module
    centre, over the module area, x 1.25 + 4 for the ragged edge), summed; at most the floor's."""
    area = floor.module.width_m**2 * MODULE_AREA_FACTOR
    grow = 2 * margin_m + 2 * floor.module.wheel_radius_from_centre_m
    per = [math.ceil(1.25 * (p.length_m + grow) * (p.width_m + grow) / area) + 4 for p in packages]
    return max(1, min(floor.n_modules, sum(per)))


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
    """Slot <-> module assignment of one model and data (module docstring).

    idx: the model's index adapter; state: the floor wheel state the slots exchange with;
    voltage_scale: s of the dcmotor mapping (activation = s i); axle_damping: zeta [N m s/rad];
    window: slots move (else slot k is module k); mask_parked: zero parked slots' collision masks.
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
        window: bool,
        mask_parked: bool,
    ) -> None:
        self.model, self.data, self.idx, self.floor, self.faults, self.state = model, data, idx, floor, faults, state
        self.voltage_scale = voltage_scale
        self.window = window
        n_slot = len(idx.motor)
        self.slot_module = np.arange(n_slot) if not window else np.full(n_slot, -1, dtype=np.int64)
        self.module_slot = np.arange(floor.n_modules) if not window else np.full(floor.n_modules, -1, dtype=np.int64)
        self._gear = model.actuator_gear[:, 0].copy()
        self._axle_damping = axle_damping
        # Parked slots' bodies leave the broad phase (a sweep-and-prune over bodies that tests
        # contype/conaffinity only afterwards): zero their compiled per-body collision masks.
        self._mask_parked = window and mask_parked
        self._body_contype = model.body_contype.copy()
        self._body_conaffinity = model.body_conaffinity.copy()
        self._slot_bodies = [np.flatnonzero(idx.slot_of_body == s) for s in range(n_slot)]
        if self._mask_parked:
            for s in range(n_slot):
                self._set_collisions(s, False)
        for s in range(n_slot):
            if self.slot_module[s] >= 0:
                self._configure_faults(s)

    @property
    def n_slots(self) -> int:
        return len(self.slot_module)

    def active(self) -> np.ndarray:
        """(P,) bool: slots that hold a module."""
        return self.slot_module >= 0

    def update(self, poses: np.ndarray, velocities: np.ndarray, size_xy: np.ndarray, duration_s: float) -> None:
        """Give slots to the modules near the (n, 3) package poses, take them from the others."""
        speed = np.linalg.norm(velocities, axis=1) if len(poses) else np.zeros(0)
        if len(poses) and np.max(speed) * duration_s > WINDOW_MARGIN_M - 0.05:
            raise RuntimeError(f"a package moves {np.max(speed) * duration_s:.3f} m in one step: more than the window margin allows")
        reach = size_xy + 2 * WINDOW_MARGIN_M
        needed = np.zeros(self.floor.n_modules, dtype=bool)
        for wheels in self.floor.wheels_under(poses, reach) if len(poses) else []:
            needed[wheels // 3] = True
        # slots touching a package stay where they are
        touching = np.zeros(self.n_slots, dtype=bool)
        d = self.data
        if d.ncon:
            g = d.contact.geom.reshape(-1)
            s = self.idx.geom_slot[g]
            touching[s[s >= 0]] = True
        release = np.flatnonzero((self.slot_module >= 0) & ~touching)
        release = release[~needed[self.slot_module[release]]]
        if len(release):
            self.pull(release)
            for s in release:
                self.module_slot[self.slot_module[s]] = -1
                self.slot_module[s] = -1
                self._park(int(s))
        new_modules = np.flatnonzero(needed & (self.module_slot < 0))
        free = np.flatnonzero(self.slot_module < 0)
        if len(new_modules) > len(free):
            raise RuntimeError(f"window pool of {self.n_slots} module slots exhausted ({len(new_modules) - len(free)} short): raise n_slots")
        assert self.idx.base is not None  # update() runs in the window layout only, whose model has slot bases
        for s, k in zip(free[: len(new_modules)], new_modules, strict=True):
            self.slot_module[s] = k
            self.module_slot[k] = s
            x, y = self.floor.module_centres_xy[k]
            self.model.body_pos[self.idx.base[s]] = (x, y, 0.0)
            self._configure_faults(s)
            if self._mask_parked:
                self._set_collisions(s, True)
        if len(new_modules):
            self.push(free[: len(new_modules)])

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
        k = (3 * self.slot_module[slots, None] + np.arange(3)).reshape(-1)
        d.qpos[idx.axle_qpos[slots].reshape(-1)] = self.state.theta_rad[k]
        d.qvel[idx.axle_dof[slots].reshape(-1)] = self.state.omega_rad_s[k]
        d.act[idx.motor_act[slots].reshape(-1)] = self.voltage_scale * self.state.current_a[k]

    def pull(self, slots: np.ndarray) -> None:
        """MuJoCo hubs of the given slots -> floor wheel state."""
        slots = np.asarray(slots, dtype=np.int64)
        if len(slots) == 0:
            return
        d, idx = self.data, self.idx
        k = (3 * self.slot_module[slots, None] + np.arange(3)).reshape(-1)
        self.state.theta_rad[k] = d.qpos[idx.axle_qpos[slots].reshape(-1)]
        self.state.omega_rad_s[k] = d.qvel[idx.axle_dof[slots].reshape(-1)]
        self.state.current_a[k] = d.act[idx.motor_act[slots].reshape(-1)] / self.voltage_scale

    def _configure_faults(self, s: int) -> None:
        """Gear and axle damping of slot s's three motors for the faults of its module's wheels."""
        k = 3 * self.slot_module[s] + np.arange(3)
        dead_or_seized = self.faults.dead[k] | self.faults.seized[k]
        motors = self.idx.motor[s]
        self.model.actuator_gear[motors, 0] = np.where(dead_or_seized, 0.0, self._gear[motors])
        self.model.dof_damping[self.idx.axle_dof[s]] = np.where(self.faults.seized[k], SEIZED_DAMPING_NM_S_PER_RAD, self._axle_damping)

    def _set_collisions(self, s: int, on: bool) -> None:
        bodies = self._slot_bodies[s]
        self.model.body_contype[bodies] = self._body_contype[bodies] if on else 0
        self.model.body_conaffinity[bodies] = self._body_conaffinity[bodies] if on else 0

    def _park(self, s: int) -> None:
        assert self.idx.base is not None  # parking moves slots: window layout only, whose model has slot bases
        if self._mask_parked:
            self._set_collisions(s, False)
        self.model.body_pos[self.idx.base[s]] = slot_parking_xyz(int(s))
        d = self.data
        d.qpos[self.idx.slot_qpos[s]] = 0.0
        d.qvel[self.idx.slot_dofs[s]] = 0.0
        d.qacc_warmstart[self.idx.slot_dofs[s]] = 0.0
        d.act[self.idx.motor_act[s]] = 0.0
