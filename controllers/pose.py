"""Pose controller (issue 17): (x, y, yaw) tracking within traction and drive limits, with
avoidance against every neighbour and spacing on shared trajectories. Pure numpy.

Per control step, for each package (all vectors world frame):

1. Estimate. x_hat, yaw_hat: predicted with the velocity the controller itself commanded last
   step (the wheels are stiff speed sources and roll without slip inside the traction limit), then
   corrected toward the camera with a first-order gain 1 - exp(-T / observer_time_constant_s).
   Only camera measurements enter; no velocity is differentiated from noisy positions.
2. Reference time. tau = t for a package alone on its trajectory. Packages whose trajectories are
   equal form a lane, ordered once at their first step (further along the path first, then nearer
   to B(0)); each follower's reference time advances at most at rate 1 and never past the arc
   position (min of the leader's reference and the leader's projected progress) minus the
   spacing: the follower yields by time-scaling its reference instead of chasing the same point.
3. Desired velocity. v = B'(tau) tau' + f(|e|) e/|e| with e = B(tau) - x_hat and
   f(e) = sqrt(2 a e + (a/k)^2) - a/k: linear (gain k) near zero, the time-optimal
   sqrt(2 a e) law of a double integrator with deceleration a far away. Yaw likewise around
   the yaw reference (hold / tangent / fixed angle).
4. Avoidance (controllers/avoidance.py): velocity-obstacle deflection summed over every
   neighbour and obstacle in range, then a barrier filter with one constraint per neighbour.
5. Drive speed cap: the twist (v, omega) is scaled so that no rim speed under the footprint
   exceeds speed_fraction x the rim speed cap (allocation in 3 DOF, controllers/allocation3.py).
6. Acceleration. (a, alpha) = B'' tau'^2 + ((v, omega) - planned) / velocity_time_constant_s,
   scaled by the largest s <= 1 that keeps (i) every wheel's least-norm contact force within
   max_accel_fraction mu_c m g / n_w (controllers/traction.py), (ii) every rim acceleration within
   the drive's cap, (iii) every voltage within the drive's voltage cap. planned += (a, alpha) T.
7. Voltages through the motor model (eq. 3-4, :class:`controllers.traction.WheelMotorModel`).
   Wheels just outside the footprint (within prespin_margin_m) get the voltage of the rim
   speed they will meet, so they do not enter under the box at rest. The controller never
   clips: the drive (omnitwin/sim/drive.py) alone limits what reaches the motors; step 6 plans
   inside those limits.

Steps 5-7 run for every package at once (controllers/pose_drive.py: each package's wheels are one
padded row of a batch), the others package by package.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from controllers.avoidance import ArcTable, Avoidance, ObstacleBoxes, bodies
from controllers.conveyor import ControlOutput, FloorQuery
from controllers.pose_drive import StepLimits, WheelBlock, drive, halo_volts, twist_matrices, wheel_block
from controllers.traction import WheelMotorModel, check_finite_fields

YAW_MODES = ("hold", "tangent")
# least-norm wheel forces of a balanced kiwi wheel set: |f_k| = (2 / n_w) m |a| |d_k . a_hat|, at
# most (2 / n_w) m |a|; so a = 0.5 mu_c g is transmissible in every direction (planning value)
KIWI_TRACTION_FACTOR = 0.5


@dataclass(frozen=True)
class PoseParams:
    max_accel_fraction: float = 0.8  # of each wheel's traction share mu_c m g / n_w
    feedback_gain_per_s: float = 6.0  # k: linear zone of the position feedback
    feedback_decel_fraction: float = 0.9  # the sqrt law plans with this part of the planning acceleration
    velocity_time_constant_s: float = 0.03  # planned velocity -> desired velocity (then acceleration-limited)
    speed_fraction: float = 1.0  # of the drive's rim speed cap
    default_rim_speed_cap_m_per_s: float = 1.5  # when the drives have neither a rim speed nor a voltage cap
    yaw_gain_per_s: float = 3.0
    max_yaw_rate_rad_per_s: float = 1.5
    observer_time_constant_s: float = 0.05  # camera correction of the estimate (0: take the camera as is)
    avoid_radius_m: float = 1.0  # neighbours with capsule clearance below this are avoided
    min_clearance_m: float = 0.12  # barrier: approach speed reaches 0 at this clearance
    pass_margin_m: float = 0.15  # velocity obstacle: bounding circles pass this far apart (beyond min_clearance_m)
    barrier_gain_per_s: float = 2.0
    spacing_m: float = 0.0  # centre spacing along a shared path; 0 = bounding diameters + min_clearance + pass_margin
    prespin_margin_m: float = 0.3
    inductance_feedforward: bool = True

    def __post_init__(self) -> None:
        check_finite_fields(
            self,
            positive=(
                "feedback_gain_per_s",
                "velocity_time_constant_s",
                "default_rim_speed_cap_m_per_s",
                "yaw_gain_per_s",
                "max_yaw_rate_rad_per_s",
                "avoid_radius_m",
                "barrier_gain_per_s",
            ),
            non_negative=("observer_time_constant_s", "min_clearance_m", "pass_margin_m", "spacing_m", "prespin_margin_m"),
            fraction=("max_accel_fraction", "feedback_decel_fraction", "speed_fraction"),
        )
        if self.min_clearance_m >= self.avoid_radius_m:
            raise ValueError("PoseParams.min_clearance_m must be below avoid_radius_m")


@dataclass(frozen=True)
class PoseSettings:
    """What every pose package shares: the control period, the drives' model and the gains."""

    control_period_s: float
    motor: WheelMotorModel
    params: PoseParams = PoseParams()

    def __post_init__(self) -> None:
        if not (self.control_period_s > 0 and math.isfinite(self.control_period_s)):
            raise ValueError(f"control_period_s must be > 0, got {self.control_period_s!r}")


class Reference(Protocol):  # structural type: position(t), velocity(t), duration_s
    @property
    def duration_s(self) -> float: ...

    def position(self, t_s: float) -> np.ndarray: ...
    def velocity(self, t_s: float) -> np.ndarray: ...


@dataclass(frozen=True)
class PosePackage:
    """One package: its trajectory (None: uncontrolled, avoided by the others), footprint, mass, yaw mode."""

    reference: Reference | None
    size_xy: tuple[float, float]
    mass_kg: float
    yaw: str | float = "hold"  # "hold" (the start yaw), "tangent" (along the path) or a fixed angle [rad]
    start_s: float = 0.0  # controller time [s] at which the reference's t = 0 falls (a fed package's release)

    def __post_init__(self) -> None:
        if isinstance(self.yaw, str):
            if self.yaw not in YAW_MODES:
                raise ValueError(f"unknown yaw mode {self.yaw!r}; valid: hold, tangent or an angle in rad")
        elif isinstance(self.yaw, bool) or not isinstance(self.yaw, (int, float)) or not math.isfinite(self.yaw):
            raise ValueError(f"yaw must be 'hold', 'tangent' or a finite angle, got {self.yaw!r}")
        if not (self.mass_kg > 0 and math.isfinite(self.mass_kg)):
            raise ValueError(f"mass_kg must be > 0, got {self.mass_kg!r}")
        if len(self.size_xy) != 2 or not all(s > 0 for s in self.size_xy):
            raise ValueError(f"size_xy must be two lengths > 0, got {self.size_xy!r}")


@dataclass(frozen=True)
class PoseOutput(ControlOutput):
    """ControlOutput plus the pose controller's own signals. command_xy / adjusted_xy hold the
    desired velocity before / after avoidance expressed in no-load volts (v / k_v), so the
    recordings' "u*" and "u_c" plots keep their unit; fica_gain is |v after| / |v before|,
    fica_deflection_rad the angle between them."""

    reference_time_s: np.ndarray | None = None  # (n,) tau
    yaw_reference_rad: np.ndarray | None = None  # (n,)
    yaw_estimate_rad: np.ndarray | None = None  # (n,)
    planned_velocity_xy: np.ndarray | None = None  # (n, 2) [m/s]
    planned_yaw_rate_rad_s: np.ndarray | None = None  # (n,)
    accel_command_xy: np.ndarray | None = None  # (n, 2) [m/s^2] after the limits
    limit_scale: np.ndarray | None = None  # (n,) s of step 6 (1 = unlimited)
    neighbours_in_range: np.ndarray | None = None  # (n,)


def _feedback_speed(error: float, gain_per_s: float, decel: float) -> float:
    """f(e) = sqrt(2 a e + (a/k)^2) - a/k."""
    c = decel / gain_per_s
    return math.sqrt(2.0 * decel * error + c * c) - c


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def _acceleration(ref: Reference, tau: float, h: float = 1e-3) -> np.ndarray:
    """B''(tau) by a central difference of B' (zero past the end)."""
    lo, hi = max(tau - h, 0.0), min(tau + h, float(ref.duration_s))
    if hi <= lo or tau >= ref.duration_s:
        return np.zeros(2)
    return (np.asarray(ref.velocity(hi)) - np.asarray(ref.velocity(lo))) / (hi - lo)


@dataclass
class _Targets:
    """Step 2-3 results for one control step, (n, ...) each."""

    reference: np.ndarray
    velocity: np.ndarray
    accel: np.ndarray
    yaw_rate: np.ndarray


class PoseController:
    def __init__(self, packages: Sequence[PosePackage], floor: FloorQuery, settings: PoseSettings, obstacles: ObstacleBoxes | None = None) -> None:
        self.packages = list(packages)
        self.floor = floor
        self.settings = settings
        self.period_s = settings.control_period_s
        self.motor = settings.motor
        self.params = p = settings.params
        obstacles = obstacles or ObstacleBoxes.none()
        self.obstacles_xyyaw = np.asarray(obstacles.xyyaw, float).reshape(-1, 3)
        self.obstacle_size_xy = np.asarray(obstacles.size_xy, float).reshape(-1, 2)
        self.wheel_xy = np.asarray(floor.wheel_xy, dtype=float)
        self.wheel_drive_xy = np.asarray(floor.wheel_drive_xy, dtype=float)
        n = len(self.packages)
        self.active = np.ones(n, dtype=bool)
        self.rim_cap = self.motor.rim_speed_cap_m_per_s(p.default_rim_speed_cap_m_per_s) * p.speed_fraction
        self.plan_accel = p.max_accel_fraction * self.motor.contact_friction * self.motor.gravity_m_per_s2 * KIWI_TRACTION_FACTOR
        self._limits = StepLimits(self.motor, self.rim_cap, p.max_accel_fraction, self.period_s, p.velocity_time_constant_s, p.inductance_feedforward)
        self.avoid = Avoidance(p.avoid_radius_m, p.min_clearance_m, p.pass_margin_m, p.barrier_gain_per_s, self.plan_accel)
        self._lanes: dict[int, ArcTable] = {}
        self.x_hat = np.zeros((n, 2))
        self.yaw_hat = np.zeros(n)
        self.v_plan = np.zeros((n, 2))
        self.w_plan = np.zeros(n)
        self.tau = np.zeros(n)
        self.yaw_ref = np.zeros(n)
        self.started = np.zeros(n, dtype=bool)
        self._lane_order: dict[int, list[int]] | None = None

    # -- slots (continuous feed) -----------------------------------------------------------------
    def assign(self, i: int, package) -> None:
        """Slot i takes a new package: a PosePackage, or any config with reference and size_xy
        (the feed's ControllerConfig), which keeps the slot's mass and holds its start yaw."""
        if not isinstance(package, PosePackage):
            package = PosePackage(package.reference, tuple(package.size_xy), self.packages[i].mass_kg)
        self.packages[i] = package
        self.active[i] = True
        self.x_hat[i] = self.v_plan[i] = 0.0
        self.yaw_hat[i] = self.w_plan[i] = self.tau[i] = 0.0
        self.started[i] = False
        self._lane_order = None

    def release(self, i: int) -> None:
        self.active[i] = False
        self._lane_order = None

    # -- lanes -----------------------------------------------------------------------------------
    def _lane_key(self, i: int) -> int:
        ref = self.packages[i].reference
        for j in range(i):
            if self.packages[j].reference is not None and self.packages[j].reference == ref:
                return self._lane_key(j)
        return i

    def _lane(self, i: int) -> ArcTable:
        key = self._lane_key(i)
        if key not in self._lanes:
            self._lanes[key] = ArcTable(self.packages[i].reference)
        return self._lanes[key]

    def _order_lanes(self) -> dict[int, list[int]]:
        groups: dict[int, list[int]] = {}
        for i, pk in enumerate(self.packages):
            if pk.reference is not None and self.active[i]:
                groups.setdefault(self._lane_key(i), []).append(i)
        order = {}
        for key, members in groups.items():
            lane = self._lane(members[0])
            first = self.packages[members[0]].reference
            assert first is not None  # only packages with a reference join a lane
            start = np.asarray(first.position(0.0))
            order[key] = sorted(members, key=lambda i: (-lane.progress(self.x_hat[i]), float(np.hypot(*(self.x_hat[i] - start))), i))
        return order

    def spacing_m(self, i: int, j: int) -> float:
        if self.params.spacing_m > 0:
            return self.params.spacing_m
        rho = [0.5 * math.hypot(*self.packages[k].size_xy) for k in (i, j)]
        return rho[0] + rho[1] + self.params.min_clearance_m + self.params.pass_margin_m

    # -- the control step ------------------------------------------------------------------------
    def update(self, t_s: float, measured_xyyaw: np.ndarray) -> PoseOutput:
        """(time [s], (n, 3) measured poses) -> commanded voltages and the controller's signals."""
        n = len(self.packages)
        meas = np.asarray(measured_xyyaw, dtype=float).reshape(n, 3)
        controlled = np.array([self.active[i] and pk.reference is not None for i, pk in enumerate(self.packages)], dtype=bool)
        self._estimate(meas, controlled)
        if self._lane_order is None:
            self._lane_order = self._order_lanes()
        tau_rate = self._advance_reference_times(t_s)
        targets = self._targets(meas[:, :2], controlled, tau_rate)
        v_track, w_des = self._desired(controlled, targets)
        v_des, in_range = self._avoided(controlled, v_track)
        owner, halo_owner = self._wheel_sets(controlled)
        voltages, acc_cmd, scale = self._drive(controlled, owner, halo_owner, v_des, w_des, targets.accel)
        gain, deflection = _deflection(v_track, v_des, controlled)
        k_v = self.motor.rim_speed_per_volt_m_per_s
        return PoseOutput(
            wheel_voltages_v=voltages,
            wheel_owner=owner,
            reference_xy=targets.reference,
            error_xy=targets.reference - meas[:, :2],
            sigma_xy=np.zeros((n, 2)),
            command_xy=v_track / k_v,
            adjusted_xy=v_des / k_v,
            fica_gain=gain,
            fica_deflection_rad=deflection,
            wheel_sets=[np.flatnonzero(owner == i) for i in range(n)],
            reference_time_s=self.tau.copy(),
            yaw_reference_rad=self.yaw_ref.copy(),
            yaw_estimate_rad=self.yaw_hat.copy(),
            planned_velocity_xy=self.v_plan.copy(),
            planned_yaw_rate_rad_s=self.w_plan.copy(),
            accel_command_xy=acc_cmd,
            limit_scale=scale,
            neighbours_in_range=in_range,
        )

    def _estimate(self, meas: np.ndarray, controlled: np.ndarray) -> None:
        """Step 1: predict with the planned twist, correct toward the camera."""
        p, T = self.params, self.period_s
        gain = 1.0 - math.exp(-T / p.observer_time_constant_s) if p.observer_time_constant_s > 0 else 1.0
        for i in range(len(self.packages)):
            if not self.started[i] or not controlled[i]:
                self.x_hat[i] = meas[i, :2]
                self.yaw_hat[i] = meas[i, 2]
                if not self.started[i] and controlled[i]:
                    yaw = self.packages[i].yaw
                    self.yaw_ref[i] = meas[i, 2] if isinstance(yaw, str) else float(yaw)
                    self.started[i] = True
                    self._lane_order = None
                continue
            self.x_hat[i] += self.v_plan[i] * T
            self.yaw_hat[i] += self.w_plan[i] * T
            self.x_hat[i] += gain * (meas[i, :2] - self.x_hat[i])
            self.yaw_hat[i] += gain * _wrap(meas[i, 2] - self.yaw_hat[i])

    def _advance_reference_times(self, t_s: float) -> np.ndarray:
        """Step 2: tau per package (followers yield to their leader); returns tau' in [0, 1]."""
        T = self.period_s
        tau_prev = self.tau.copy()
        assert self._lane_order is not None  # update() orders the lanes before this step
        for members in self._lane_order.values():
            lane = self._lane(members[0])
            for rank, i in enumerate(members):
                if not self.started[i]:
                    continue
                if rank == 0:
                    ref = self.packages[i].reference
                    assert ref is not None  # only packages with a reference join a lane
                    self.tau[i] = max(self.tau[i], min(t_s - self.packages[i].start_s, float(ref.duration_s)))
                    continue
                lead = members[rank - 1]
                lead_arc = min(lane.arc_at(self.tau[lead]), lane.progress(self.x_hat[lead]))
                spacing = self.spacing_m(i, lead)
                room = lane.tau_at(lead_arc - spacing) if lead_arc > spacing else 0.0
                self.tau[i] = max(self.tau[i], min(t_s - self.packages[i].start_s, self.tau[i] + T, room))
        return np.clip((self.tau - tau_prev) / T, 0.0, 1.0)

    def _targets(self, meas_xy: np.ndarray, controlled: np.ndarray, tau_rate: np.ndarray) -> _Targets:
        """B(tau), B'(tau) tau', B''(tau) tau'^2 and the yaw reference's rate (tangent mode)."""
        n = len(self.packages)
        out = _Targets(meas_xy.copy(), np.zeros((n, 2)), np.zeros((n, 2)), np.zeros(n))
        for i in np.flatnonzero(controlled):
            ref = self.packages[i].reference
            assert ref is not None  # a controlled package has a reference
            out.reference[i] = ref.position(self.tau[i])
            d1 = np.asarray(ref.velocity(self.tau[i]), dtype=float)
            d2 = _acceleration(ref, self.tau[i])
            out.velocity[i] = d1 * tau_rate[i]
            out.accel[i] = d2 * tau_rate[i] ** 2
            speed2 = float(d1 @ d1)
            if self.packages[i].yaw == "tangent" and speed2 > 1e-6:
                heading = math.atan2(d1[1], d1[0])
                k = round((self.yaw_ref[i] - heading) / math.pi)  # a box is symmetric: nearest of heading + k pi
                self.yaw_ref[i] = heading + k * math.pi
                out.yaw_rate[i] = (d1[0] * d2[1] - d1[1] * d2[0]) / speed2 * tau_rate[i]
        return out

    def _desired(self, controlled: np.ndarray, targets: _Targets) -> tuple[np.ndarray, np.ndarray]:
        """Step 3: feed-forward plus sqrt/linear feedback, for position and yaw."""
        p = self.params
        decel = p.feedback_decel_fraction * self.plan_accel
        n = len(self.packages)
        v_track = np.zeros((n, 2))
        w_des = np.zeros(n)
        for i in np.flatnonzero(controlled):
            e = targets.reference[i] - self.x_hat[i]
            dist = float(np.hypot(*e))
            v_track[i] = targets.velocity[i] + (e / dist * _feedback_speed(dist, p.feedback_gain_per_s, decel) if dist > 1e-12 else 0.0)
            e_yaw = _wrap(self.yaw_ref[i] - self.yaw_hat[i])
            rho = 0.5 * math.hypot(*self.packages[i].size_xy)
            w_fb = math.copysign(_feedback_speed(abs(e_yaw), p.yaw_gain_per_s, decel / rho), e_yaw)
            w_des[i] = float(np.clip(targets.yaw_rate[i] + w_fb, -p.max_yaw_rate_rad_per_s, p.max_yaw_rate_rad_per_s))
        return v_track, w_des

    def _sizes(self) -> np.ndarray:
        return np.array([pk.size_xy for pk in self.packages], dtype=float).reshape(len(self.packages), 2)

    def _avoided(self, controlled: np.ndarray, v_track: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Step 4: every neighbour and obstacle in range."""
        n, n_obs = len(self.packages), len(self.obstacles_xyyaw)
        poses = np.concatenate([np.column_stack([self.x_hat, self.yaw_hat]), self.obstacles_xyyaw])
        sizes = np.concatenate([self._sizes(), self.obstacle_size_xy])
        velocities = np.concatenate([np.where(controlled[:, None], self.v_plan, 0.0), np.zeros((n_obs, 2))])
        masses = np.array([pk.mass_kg for pk in self.packages], dtype=float)
        present = np.concatenate([self.active, np.ones(n_obs, dtype=bool)])
        reactive = np.concatenate([controlled, np.zeros(n_obs, dtype=bool)])
        v_des = v_track.copy()
        in_range = np.zeros(n, dtype=np.int64)
        shapes = bodies(poses, sizes)
        for i in np.flatnonzero(controlled):
            share = np.ones(n + n_obs)
            share[:n] = np.where(controlled, masses / (masses[i] + masses), 1.0)
            v_des[i], in_range[i] = self.avoid.adjust(int(i), v_track[i], poses, shapes, velocities, share, reactive, present, self.rim_cap)
        return v_des, in_range

    def _wheel_sets(self, controlled: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Owners of the wheels under the estimated footprints, and of the pre-spin halo around them."""
        n, n_w = len(self.packages), len(self.wheel_xy)
        if n == 0:
            return np.full(n_w, -1), np.full(n_w, -1)
        pose, size = np.column_stack([self.x_hat, self.yaw_hat]), self._sizes()
        empty = np.empty(0, dtype=np.int64)
        margin = self.params.prespin_margin_m
        # one footprint query for the footprints and, if any, their halos (the sets are the same as two queries')
        if margin > 0:
            sets = self.floor.wheels_under(np.concatenate([pose, pose]), np.concatenate([size, size + 2.0 * margin]))
        else:
            sets = self.floor.wheels_under(pose, size)
        under = [w if controlled[i] else empty for i, w in enumerate(sets[:n])]
        owner = self.floor.wheel_owners(under, self.x_hat)
        if margin <= 0:
            return owner, np.full(n_w, -1)
        halo = [w[owner[w] < 0] if controlled[i] else empty for i, w in enumerate(sets[n:])]
        return owner, self.floor.wheel_owners(halo, self.x_hat)

    def _drive(
        self, controlled: np.ndarray, owner: np.ndarray, halo_owner: np.ndarray, v_des: np.ndarray, w_des: np.ndarray, ref_acc: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Steps 5-7 for every controlled package at once (controllers/pose_drive.py): (the floor's
        voltages, (n, 2) commanded accelerations, (n,) scales s)."""
        n = len(self.packages)
        voltages, acc_cmd, scale = np.zeros(len(self.wheel_xy)), np.zeros((n, 2)), np.ones(n)
        rows = np.flatnonzero(controlled)
        block = wheel_block(owner, rows)
        bare = rows[block.count == 0]  # no wheel under it: nothing to command, the plan is at rest
        self.v_plan[bare], self.w_plan[bare] = 0.0, 0.0
        keep = block.count > 0
        rows = rows[keep]
        if not len(rows):
            return voltages, acc_cmd, scale
        block = WheelBlock(block.ids[keep], block.valid[keep], block.count[keep])
        centre = self.x_hat[rows]
        g, lever = twist_matrices(block, self.wheel_xy, self.wheel_drive_xy, centre)
        q_des = np.column_stack([v_des[rows], w_des[rows]])
        q_plan = np.column_stack([self.v_plan[rows], self.w_plan[rows]])
        sizes = self._sizes()[rows]
        masses = np.array([self.packages[i].mass_kg for i in rows.tolist()], dtype=float)
        plan, yaw_ok = drive(self._limits, g, lever, block.count, q_des, q_plan, ref_acc[rows], masses, sizes)
        self.v_plan[rows], self.w_plan[rows] = plan.q_plan[:, :2], plan.q_plan[:, 2]
        voltages[block.ids[block.valid]] = plan.volts[block.valid]
        acc_cmd[rows], scale[rows] = plan.q_acc[:, :2], plan.scale
        halo = wheel_block(halo_owner, rows)
        if halo.valid.any():
            gh, _ = twist_matrices(halo, self.wheel_xy, self.wheel_drive_xy, centre)
            gh[~yaw_ok, :, 2] = 0.0
            voltages[halo.ids[halo.valid]] = halo_volts(self._limits, plan, gh)[halo.valid]
        return voltages, acc_cmd, scale


def _deflection(v_track: np.ndarray, v_des: np.ndarray, controlled: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """|v after| / |v before| and the signed angle between them (the FICA-like signals)."""
    n = len(v_track)
    gain, deflection = np.ones(n), np.zeros(n)
    for i in np.flatnonzero(controlled):
        a0, a1 = float(np.hypot(*v_track[i])), float(np.hypot(*v_des[i]))
        if a0 > 1e-9:
            gain[i] = a1 / a0
            if a1 > 1e-9:
                deflection[i] = math.atan2(v_track[i, 0] * v_des[i, 1] - v_track[i, 1] * v_des[i, 0], float(v_track[i] @ v_des[i]))
    return gain, deflection
