"""Steps 5-7 of the pose controller (controllers/pose.py) for every package at once. Pure numpy.

Each package's wheels form one row of a padded block ((P, W) wheel ids, ascending, and a mask), so
the twist matrices G (P, W, 3), their least-norm force maps pinv(G^T) and the limits of step 6 are
one batched array expression instead of one small-matrix loop per package. A padded row is zero in
G: it adds no rim speed, no force and no singular value, so each package's result is its own
wheels' (the same arithmetic as one package alone, up to the rounding of batched products). The
one-package forms (controllers/allocation3.py, controllers/traction.py) stay the reference: a test
checks the batch against them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.traction import WheelMotorModel

RANK_TOL = 1e-9  # singular values above this count toward G's rank (controllers.allocation3.full_rank)


@dataclass(frozen=True)
class WheelBlock:
    """Wheels of P packages as padded rows: ids (P, W) ascending floor wheel ids (0 where padded),
    valid (P, W) which entries are wheels, count (P,) wheels per row."""

    ids: np.ndarray
    valid: np.ndarray
    count: np.ndarray


def wheel_block(owner: np.ndarray, rows: np.ndarray) -> WheelBlock:
    """The wheels owner (n_wheels,) gives each package of rows (P,), one padded row per package."""
    wheels = np.flatnonzero(owner >= 0)
    where = np.full(int(owner.max(initial=-1)) + 1, -1, dtype=np.int64)
    where[rows[rows < len(where)]] = np.flatnonzero(rows < len(where))
    slot = where[owner[wheels]]
    wheels, slot = wheels[slot >= 0], slot[slot >= 0]
    order = np.argsort(slot, kind="stable")  # wheels ascending within each row
    wheels, slot = wheels[order], slot[order]
    count = np.bincount(slot, minlength=len(rows))
    col = np.arange(len(slot)) - np.repeat(np.cumsum(count) - count, count)
    width = int(count.max(initial=0))
    ids = np.zeros((len(rows), width), dtype=np.int64)
    valid = np.zeros((len(rows), width), dtype=bool)
    ids[slot, col], valid[slot, col] = wheels, True
    return WheelBlock(ids, valid, count)


def twist_matrices(block: WheelBlock, wheel_xy: np.ndarray, drive_xy: np.ndarray, centre_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(P, W, 3) G of each row's wheels about its package centre (P, 2) (allocation3.twist_matrix)
    and (P, W) each wheel's lever along its drive direction, r . d; both 0 where padded."""
    r = wheel_xy[block.ids] - centre_xy[:, None, :]
    d = drive_xy[block.ids]
    g = np.stack([d[..., 0], d[..., 1], r[..., 0] * d[..., 1] - r[..., 1] * d[..., 0]], axis=-1)
    lever = r[..., 0] * d[..., 0] + r[..., 1] * d[..., 1]
    return np.where(block.valid[..., None], g, 0.0), np.where(block.valid, lever, 0.0)


def _times(g: np.ndarray, q: np.ndarray) -> np.ndarray:
    """(P, W) rows of G (P, W, 3) times twists q (P, 3)."""
    return np.einsum("pwk,pk->pw", g, q)


@dataclass(frozen=True)
class StepLimits:
    """The drives' model, the rim speed cap [m/s], the part of each wheel's traction share that
    step 6 plans with, the control period [s], the velocity time constant [s] (planned -> desired)
    and whether the voltages feed the inductance forward."""

    motor: WheelMotorModel
    rim_cap_m_per_s: float
    accel_fraction: float
    period_s: float
    velocity_time_constant_s: float
    inductance_feedforward: bool


@dataclass
class DrivePlan:
    """Steps 5-7 of P packages: the planned twist after the step (P, 3), the commanded twist
    acceleration (P, 3), the scale s of step 6 (P,) and the voltages of their wheels (P, W)."""

    q_plan: np.ndarray
    q_acc: np.ndarray
    scale: np.ndarray
    volts: np.ndarray


def drive(
    limits: StepLimits,
    g: np.ndarray,
    lever: np.ndarray,
    count: np.ndarray,
    q_des: np.ndarray,
    q_plan: np.ndarray,
    ref_acc: np.ndarray,
    mass_kg: np.ndarray,
    size_xy: np.ndarray,
) -> tuple[DrivePlan, np.ndarray]:
    """Steps 5-7 for P packages with their twist matrices g (P, W, 3) and levers (P, W)
    (:func:`twist_matrices`; count wheels each, at least one), desired twists q_des (P, 3),
    planned twists q_plan (P, 3), reference accelerations (P, 2). Returns the plan and yaw_ok (P,): packages whose wheels cannot turn them get no yaw (g's third
    column zeroed in place)."""
    yaw_ok = (count >= 3) & (np.linalg.matrix_rank(g, RANK_TOL) == 3)
    g[~yaw_ok, :, 2] = 0.0
    q_des = q_des.copy()
    q_des[~yaw_ok, 2] = 0.0
    peak = np.max(np.abs(_times(g, q_des)), axis=1)
    cap = limits.rim_cap_m_per_s
    q_des *= np.where(peak > cap, cap / np.where(peak > cap, peak, 1.0), 1.0)[:, None]  # 5. rim speed cap
    ref = np.column_stack([ref_acc, np.zeros(len(ref_acc))])
    q_acc = ref + (q_des - q_plan) / max(limits.velocity_time_constant_s, limits.period_s)
    forces, drag, s = _limit(limits, g, count, q_plan, q_acc, mass_kg, size_xy)
    q_acc = q_acc * s[:, None]
    q_plan = q_plan + q_acc * limits.period_s
    c_u, c_a, c_f = limits.motor.voltage_coefficients(limits.inductance_feedforward)
    centripetal = -(q_plan[:, 2:3] ** 2) * lever  # the rim acceleration of the lever arms
    volts = c_u * _times(g, q_plan) + c_a * (_times(g, q_acc) + centripetal) + c_f * (s[:, None] * forces + drag)
    return DrivePlan(q_plan, q_acc, s, volts), yaw_ok


def halo_volts(limits: StepLimits, plan: DrivePlan, gh: np.ndarray) -> np.ndarray:
    """(P, H) pre-spin voltages of halo wheels with twist matrices gh (P, H, 3): the rim speed and acceleration they will meet."""
    c_u, c_a, _ = limits.motor.voltage_coefficients(limits.inductance_feedforward)
    return c_u * _times(gh, plan.q_plan) + c_a * _times(gh, plan.q_acc)


def _limit(
    limits: StepLimits, g: np.ndarray, count: np.ndarray, q_plan: np.ndarray, q_acc: np.ndarray, mass_kg: np.ndarray, size_xy: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Step 6: (forces of q_acc, drag forces of q_plan, the largest scale s <= 1 of q_acc within
    traction, rim acceleration and voltage caps), (P, W), (P, W), (P,)."""
    motor, period = limits.motor, limits.period_s
    inertia = mass_kg * (size_xy[:, 0] ** 2 + size_xy[:, 1] ** 2) / 12.0
    gt = np.swapaxes(g, 1, 2)
    to_forces = np.linalg.pinv(gt)  # (P, W, 3); the cutoff (1e-15 of the largest singular value) is each matrix's own
    forces = _times(to_forces, np.column_stack([mass_kg * q_acc[:, 0], mass_kg * q_acc[:, 1], inertia * q_acc[:, 2]]))
    share = limits.accel_fraction * motor.contact_friction * mass_kg * motor.gravity_m_per_s2 / np.maximum(count, 1)
    peak = np.max(np.abs(forces), axis=1)
    s = np.where((peak <= share) | (peak == 0.0), 1.0, share / np.where(peak > 0.0, peak, 1.0))
    rim_acc = _times(g, q_acc)
    peak_a = np.max(np.abs(rim_acc), axis=1)
    cap_a = motor.max_rim_accel_m_per_s2
    if cap_a > 0:
        s = np.where(peak_a > cap_a, np.minimum(s, cap_a / np.where(peak_a > 0.0, peak_a, 1.0)), s)
    drag_n = motor.package_drag_n_s_per_m
    drag = _times(to_forces, np.column_stack([drag_n * q_plan[:, 0], drag_n * q_plan[:, 1], np.zeros(len(q_plan))]))
    cap_v = motor.voltage_cap_v
    if math.isfinite(cap_v):
        c_u, c_a, c_f = motor.voltage_coefficients(limits.inductance_feedforward)
        base = c_u * _times(g, q_plan) + c_f * drag
        slope = c_u * rim_acc * period + c_a * rim_acc + c_f * forces
        growing = base * slope > 0
        room = np.where(growing, np.maximum(cap_v - np.abs(base), 0.0) / np.where(growing, np.abs(slope), 1.0), np.inf)
        s = np.minimum(s, room.min(axis=1))
    return forces, drag, np.clip(s, 0.0, 1.0)
