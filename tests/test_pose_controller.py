"""Issue 17's pose controller (controllers/pose.py): closed-loop tests on the real floor geometry
with an ideal kinematic plant (numpy only), the scenario glue, and one short twin run (slow).
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest

from controllers.allocation3 import force_map, full_rank, twist_from_rim_speeds, twist_matrix, wheel_forces
from controllers.avoidance import Avoidance, bodies, capsules, segment_closest_points
from controllers.pose import PoseController, PosePackage, PoseParams, PoseSettings
from controllers.pose_drive import StepLimits, drive, twist_matrices, wheel_block
from controllers.traction import WheelMotorModel, reach_distance_m, time_optimal_bound_s, traction_scale, wheel_force_share_n
from omnitwin.model.floor import Floor
from omnitwin.scenario.load import load_scenario, parse_scenario, with_controller
from omnitwin.scenario.schema import ScenarioError, SensingSpec
from omnitwin.sim.runner import run_scenario
from omnitwin.sim.sensing import Camera

from .conftest import ROOT

# Table 2 motors, physical set (mu_c = 0.8, rim speed cap 1.5 m/s)
MOTOR = WheelMotorModel(1e-3, 1e-3, 0.045, 0.07, 0.03, 4.5e-5, 0.3, 0.8, max_rim_speed_m_per_s=1.5)
SETTINGS = PoseSettings(0.01, MOTOR)


def make_floor(width: float, height: float) -> tuple[Floor, np.ndarray, np.ndarray]:
    floor = Floor(width, height, margin_m=0.5)
    return floor, floor.wheel_xy, floor.wheel_drive_xy


DRIVE = Floor(1.0, 1.0).module.drive_directions_xy


class Line:
    """Straight reference at constant speed."""

    def __init__(self, a, b, duration_s):
        self.a, self.b, self.duration_s = np.asarray(a, float), np.asarray(b, float), float(duration_s)

    def position(self, t):
        return self.a + (self.b - self.a) * min(max(t / self.duration_s, 0.0), 1.0)

    def velocity(self, t):
        return (self.b - self.a) / self.duration_s if t <= self.duration_s else np.zeros(2)

    def __eq__(self, other):
        return isinstance(other, Line) and np.array_equal(self.a, other.a) and np.array_equal(self.b, other.b) and self.duration_s == other.duration_s

    __hash__ = None


def kinematic_run(controller: PoseController, start: np.ndarray, steps: int, period: float = 0.01, hook=None):
    """Close the loop on an ideal kinematic plant: each package moves with the planned velocity
    (what no-slip wheels do when the voltages follow the motor model)."""
    pose = np.array(start, dtype=float)
    outs = []
    for k in range(steps):
        out = controller.update(k * period, pose)
        outs.append(out)
        if hook is not None:
            hook(k, out)
        pose[:, :2] += out.planned_velocity_xy * period
        pose[:, 2] += out.planned_yaw_rate_rad_s * period
    return pose, outs


def test_controllers_stay_numpy_only():
    for name in ("pose.py", "allocation3.py", "traction.py", "avoidance.py"):
        tree = ast.parse((ROOT / "controllers" / name).read_text())
        imported = {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        imported |= {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
        assert not imported & {"mujoco", "omnitwin", "scipy"}, (name, imported)


def test_least_squares_recovers_twist_exactly():
    rng = np.random.default_rng(3)
    floor, wheel_xy, drive = make_floor(3, 3)
    idx = floor.wheels_under(np.array([[1.5, 1.5, 0.4]]), np.array([[0.8, 0.4]]))[0]
    g = twist_matrix(wheel_xy[idx], drive[idx], np.array([1.5, 1.5]))
    assert full_rank(g) and len(idx) >= 6
    for _ in range(20):
        q = rng.normal(size=3)
        # exact up to floating point: lstsq of a consistent full-rank system (cond(G) ~ 10)
        np.testing.assert_allclose(twist_from_rim_speeds(g, g @ q), q, atol=1e-12)
    # lever arms: a pure rotation drives each wheel at omega (r x d)
    r = wheel_xy[idx] - (1.5, 1.5)
    np.testing.assert_allclose(g @ np.array([0, 0, 2.0]), 2.0 * (r[:, 0] * drive[idx, 1] - r[:, 1] * drive[idx, 0]))


def test_wheel_forces_produce_the_wrench():
    floor, wheel_xy, drive = make_floor(3, 3)
    idx = floor.wheels_under(np.array([[1.4, 1.6, 0.0]]), np.array([[0.8, 0.4]]))[0]
    g = twist_matrix(wheel_xy[idx], drive[idx], np.array([1.4, 1.6]))
    w = np.array([3.0, -1.0, 0.2])
    np.testing.assert_allclose(g.T @ wheel_forces(g, w), w, atol=1e-12)


@pytest.mark.parametrize("start", [(0.6, 3.0, 0.0), (4.0, 0.6, 0.5)])
def test_traction_limit_holds_on_every_wheel(start):
    """Every step, every wheel under the package: the least-norm contact force of the commanded
    acceleration stays within max_accel_fraction mu_c m g / n_w. Tolerance 1e-9 N relative: the
    scale is computed from the same forces, so only rounding separates them."""
    floor, wheel_xy, drive = make_floor(6, 6)
    params = PoseParams()
    mass = 3.0
    pk = PosePackage(Line((3, 3), (5.5, 5.0), 8.0), (0.8, 0.4), mass)
    c = PoseController([pk], floor, PoseSettings(0.01, MOTOR, params))
    peaks = []

    def check(k, out):
        idx = out.wheel_sets[0]
        g = twist_matrix(wheel_xy[idx], drive[idx], c.x_hat[0])
        acc = np.concatenate([out.accel_command_xy[0], [0.0]])
        f = wheel_forces(g, np.array([mass * acc[0], mass * acc[1], 0.0]))
        share = params.max_accel_fraction * wheel_force_share_n(mass, len(idx), MOTOR.contact_friction)
        peaks.append(np.max(np.abs(f)) / share)

    kinematic_run(c, np.array([start]), 400, hook=check)
    assert max(peaks) <= 1 + 1e-9
    assert max(peaks) > 0.99  # the limit is actually reached (catching up from 2-3 m away)


def test_rim_speed_and_voltage_caps_hold():
    floor, wheel_xy, drive = make_floor(6, 6)
    c = PoseController([PosePackage(Line((1, 1), (5, 5), 4.0), (0.8, 0.4), 2.0)], floor, SETTINGS)
    _, outs = kinematic_run(c, np.array([[0.6, 4.0, 0.0]]), 300)
    cap_v = 1.5 / MOTOR.rim_speed_per_volt_m_per_s
    for out in outs:
        idx = out.wheel_sets[0]
        g = twist_matrix(wheel_xy[idx], drive[idx], c.x_hat[0])
        assert np.max(np.abs(g[:, :2] @ out.planned_velocity_xy[0])) <= 1.5 + 1e-9
        # the controller plans inside the cap and never clips (the drive does): the centripetal
        # term and the pre-spun wheels outside the footprint are not part of the plan's budget,
        # measured 1.1e-5 relative (27 uV) here
        assert np.max(np.abs(out.wheel_voltages_v)) <= cap_v * (1 + 1e-4)


def test_motor_model_voltage():
    # steady state at rim speed u, no force: V = (Kb + R zeta / Kt) u / r_W = u / k_v
    assert MOTOR.voltage(0.609, 0.0, 0.0) == pytest.approx(0.609 / MOTOR.rim_speed_per_volt_m_per_s)
    assert MOTOR.rim_speed_per_volt_m_per_s == pytest.approx(0.6087, rel=1e-3)  # README: 1 V -> 0.609 m/s
    # force term: R i with i = F r_W / Kt
    assert MOTOR.voltage(0.0, 0.0, 2.0) == pytest.approx(1e-3 * 2.0 * 0.03 / 0.07)


def test_follower_yields_on_a_shared_trajectory():
    """Two packages on one straight lane: the leader tracks B(t); the follower's reference arc
    position stays the spacing behind the leader's (within one control step of travel, 1 cm at
    1 m/s, plus the arc table's interpolation)."""
    floor, _, _ = make_floor(9, 4)
    lane = Line((1.5, 2.0), (8.0, 2.0), 6.5)  # 1 m/s
    pk = [PosePackage(lane, (0.8, 0.4), 2.0), PosePackage(Line((1.5, 2.0), (8.0, 2.0), 6.5), (0.8, 0.4), 2.0)]
    c = PoseController(pk, floor, SETTINGS)
    start = np.array([[1.6, 2.0, 0.0], [0.5, 2.0, 0.0]])  # P1 nearer to B(0): it leads
    pose, outs = kinematic_run(c, start, 500)
    spacing = c.spacing_m(1, 0)
    assert spacing == pytest.approx(0.894 + 0.12 + 0.15, abs=1e-3)
    for k in range(300, 500):
        out = outs[k]
        lead_arc = out.reference_time_s[0] * 1.0  # lane speed 1 m/s: arc = tau
        follow_arc = out.reference_time_s[1] * 1.0
        assert out.reference_time_s[0] == pytest.approx(k * 0.01)  # the leader is not slowed
        assert lead_arc - follow_arc == pytest.approx(spacing, abs=0.02)
    # and the boxes themselves are about that far apart (no chasing of one point)
    assert pose[0, 0] - pose[1, 0] == pytest.approx(spacing, abs=0.05)


def test_package_between_two_others_keeps_clear_and_sums_neighbours():
    """A package whose reference passes between two stationary neighbours: it stays clear of both
    (capsule clearance >= min_clearance - 2 cm of one step's overshoot), and its command depends on
    both neighbours: moving either changes it."""
    floor, _, _ = make_floor(8, 5)
    mid = PosePackage(Line((1.0, 2.5), (7.0, 2.5), 6.0), (0.8, 0.4), 2.0)
    still = [PosePackage(None, (0.8, 0.4), 2.0), PosePackage(None, (0.8, 0.4), 2.0)]
    c = PoseController([mid, *still], floor, SETTINGS)
    start = np.array([[1.0, 2.5, 0.0], [4.0, 1.75, 0.0], [4.0, 3.3, 0.0]])
    clear = []

    def track(k, out):
        a, b, r = capsules(np.column_stack([c.x_hat, c.yaw_hat]), np.array([[0.8, 0.4]] * 3))
        for j in (1, 2):
            p, q = segment_closest_points(a[0], b[0], a[j], b[j])
            clear.append(np.hypot(*(p - q)) - r[0] - r[j])

    pose, _ = kinematic_run(c, start, 800, hook=track)
    assert min(clear) >= PoseParams().min_clearance_m - 0.02
    assert pose[0, 0] > 6.0  # and it got through

    def command(positions):
        ctl = PoseController([mid, *still], floor, SETTINGS)
        return ctl.update(3.5, positions).adjusted_xy[0]  # B(3.5) = (4.5, 2.5): ahead, between the two

    near = np.array([[3.2, 2.5, 0.0], [4.0, 1.85, 0.0], [4.0, 3.2, 0.0]])
    base = command(near)
    for j in (1, 2):
        moved = near.copy()
        moved[j, 1] += 0.3 if j == 2 else -0.3
        assert np.hypot(*(command(moved) - base)) > 1e-3, f"neighbour {j} does not enter the command"


def test_head_on_meeting_passes():
    floor, _, _ = make_floor(9, 5)
    pk = [PosePackage(Line((1.0, 2.5), (8.0, 2.5), 7.0), (0.8, 0.4), 2.0), PosePackage(Line((8.0, 2.5), (1.0, 2.5), 7.0), (0.8, 0.4), 2.0)]
    c = PoseController(pk, floor, SETTINGS)
    pose, _ = kinematic_run(c, np.array([[1.0, 2.5, 0.0], [8.0, 2.5, 0.0]]), 900)
    assert pose[0, 0] > 7.8 and pose[1, 0] < 1.2  # both delivered: no deadlock


def test_time_optimal_bound():
    # static target 3 m away, a = 2, v_cap = 1: ramp 0.5 s / 0.25 m, then 2.75 m at 1 m/s -> 3.25 s
    # minus the tolerance 0.1 m at 1 m/s -> 3.15 s (1 ms grid)
    t = time_optimal_bound_s(np.zeros(2), lambda _t: np.array([3.0, 0.0]), 2.0, 1.0, tolerance_m=0.1)
    assert t == pytest.approx(3.15, abs=1.5e-3)
    assert float(reach_distance_m(0.25, 2.0, 1.0)) == pytest.approx(0.0625)
    # direction-aware rim cap: along a wheel's drive direction the box is as fast as that rim
    t_dir = time_optimal_bound_s(np.zeros(2), lambda _t: 3.0 * DRIVE[1], 2.0, 1.0, tolerance_m=0.1, drive_directions_xy=DRIVE)
    assert t_dir == pytest.approx(3.15, abs=1.5e-3)
    # midway between two drive directions the fastest rim sees cos 30 deg of the box speed
    e = np.array([1.0, 0.0])
    t_mid = time_optimal_bound_s(np.zeros(2), lambda _t: 3.0 * e, 2.0, 1.0, tolerance_m=0.1, drive_directions_xy=DRIVE)
    assert t_mid < t_dir


def test_params_validated():
    with pytest.raises(ValueError):
        PoseParams(max_accel_fraction=1.5)
    with pytest.raises(ValueError):
        PoseParams(avoid_radius_m=0.1, min_clearance_m=0.2)
    with pytest.raises(ValueError):
        PosePackage(None, (0.8, 0.4), 2.0, yaw="sideways")


def test_yaw_is_held_against_a_disturbance_and_a_fixed_angle_is_reached():
    """Hold: a 0.3 rad kick mid-run is taken out (to 0.5 deg within 1.5 s: yaw gain 3/s, sqrt law
    far away). Fixed angle: reached from 0 rad while tracking."""
    floor, _, _ = make_floor(8, 4)
    pk = [PosePackage(Line((1.0, 1.5), (7.0, 1.5), 6.0), (0.8, 0.4), 2.0), PosePackage(Line((1.0, 2.8), (7.0, 2.8), 6.0), (0.8, 0.4), 2.0, yaw=0.5)]
    c = PoseController(pk, floor, SETTINGS)
    pose = np.array([[1.0, 1.5, 0.2], [1.0, 2.8, 0.0]])
    pose, _ = kinematic_run(c, pose, 200)
    pose[0, 2] += 0.3
    pose, outs = kinematic_run_from(c, pose, 200, 350)
    assert abs(pose[0, 2] - 0.2) < math.radians(0.5)
    assert abs(pose[1, 2] - 0.5) < math.radians(0.5)
    assert outs[-1].yaw_reference_rad[0] == pytest.approx(0.2)


def kinematic_run_from(controller: PoseController, pose: np.ndarray, first_step: int, steps: int, period: float = 0.01):
    pose = pose.copy()
    outs = []
    for k in range(first_step, first_step + steps):
        out = controller.update(k * period, pose)
        outs.append(out)
        pose[:, :2] += out.planned_velocity_xy * period
        pose[:, 2] += out.planned_yaw_rate_rad_s * period
    return pose, outs


def test_with_controller_switches_every_tracked_package():
    s = load_scenario(ROOT / "scenarios" / "paper" / "static_obstacle.toml")
    pose = with_controller(s, "pose")
    assert {p.controller for p in pose.packages if p.trajectory is not None} == {"pose"}
    assert [p.yaw for p in pose.packages] == ["hold"] * len(pose.packages)
    with pytest.raises(ValueError, match="unknown controller"):
        with_controller(s, "lqr")


TWIN_LINE = {
    "name": "pose_twin_line",
    "duration_s": 3.0,
    "parameter_set": "physical",
    "floor": {"width_m": 4.0, "height_m": 2.0, "margin_m": 0.4},
    "packages": [
        {
            "start": [0.8, 1.0, 0.3],
            "trajectory": [[0.8, 1.0], [1.6, 1.2], [2.4, 0.8], [3.2, 1.0]],
            "trajectory_duration_s": 3.0,
            "controller": "pose",
            "mass_kg": 3.0,
        }
    ],
}


@pytest.mark.slow
def test_twin_no_slip_and_yaw_held_in_steady_tracking():
    """On the twin (physical set): after the first second (start-up, wheels entering), no wheel
    slips by more than 0.05 m/s and the yaw stays within 3 deg of the start yaw; roller contact
    is never lost. An S-curve at 1 m/s: lateral and longitudinal accelerations both."""
    scenario = parse_scenario(TWIN_LINE, ROOT / "pose_twin_line.toml")
    result = run_scenario(scenario, "mujoco")
    m = result.metrics["packages"][0]
    steady = result.t_s >= 1.0
    slip = result.diagnostics["slip_m_per_s"][steady, 0]
    assert np.nanmax(slip) <= 0.05, np.nanmax(slip)
    assert m["yaw_error_max_deg"] <= 3.0
    assert m["contact_loss_fraction"] == 0.0
    assert result.metrics["collisions"] == 0


def test_camera_yaw_noise_is_drawn_after_xy_and_only_when_asked():
    """Member-0 bit-identity: without yaw noise the random stream is the one before issue 17;
    with it, the xy noise of the first frame is unchanged (yaw is drawn after it)."""
    true = np.array([[1.0, 2.0, 0.3], [3.0, 4.0, -0.2]])
    plain = Camera(SensingSpec(noise_std_m=0.1), 0.01, np.random.default_rng(7)).measure(0.0, true)
    reference = true.copy()
    reference[:, :2] += np.random.default_rng(7).normal(0.0, 0.1, size=(2, 2))
    np.testing.assert_array_equal(plain, reference)
    noisy = Camera(SensingSpec(noise_std_m=0.1, yaw_noise_std_deg=2.0), 0.01, np.random.default_rng(7)).measure(0.0, true)
    np.testing.assert_array_equal(noisy[:, :2], plain[:, :2])
    assert np.all(noisy[:, 2] != true[:, 2]) and np.all(np.abs(noisy[:, 2] - true[:, 2]) < np.radians(10.0))


@pytest.mark.parametrize(("yaw", "reason"), [("sideways", "unknown yaw mode"), (True, "expected a number"), (1e9, "must be")])
def test_bad_yaw_key_is_one_line_naming_the_key(yaw, reason):
    data = {**TWIN_LINE, "packages": [{**TWIN_LINE["packages"][0], "yaw": yaw}]}
    with pytest.raises(ScenarioError, match=rf"packages\[0\]\.yaw: .*{reason}"):
        parse_scenario(data, ROOT / "bad_yaw.toml")


def test_yaw_key_reaches_the_package():
    for yaw in ("tangent", 0.5, "hold"):
        data = {**TWIN_LINE, "packages": [{**TWIN_LINE["packages"][0], "yaw": yaw}]}
        assert parse_scenario(data, ROOT / "yaw.toml").packages[0].yaw == yaw


def test_pose_runs_the_continuous_feed_and_its_followers_keep_their_spacing():
    soak = load_scenario(ROOT / "scenarios" / "soak" / "continuous_feed.toml").with_overrides(duration_s=40.0)
    pose = with_controller(soak, "pose")
    assert pose.feed.controller == "pose"
    result = run_scenario(pose, "ideal")
    feed = result.metrics["feed"]
    assert feed["released"] >= 12 and feed["delivered"] >= 8 and feed["failed"] == 0  # 3 s releases, 14.7 s lanes at 0.6 m/s
    assert result.metrics["collisions"] == 0


def test_pose_cannot_share_a_floor_with_paper_controllers():
    data = {**TWIN_LINE, "packages": [TWIN_LINE["packages"][0], {**TWIN_LINE["packages"][0], "start": [2.4, 1.0, 0.0], "controller": "fstc"}]}
    with pytest.raises(ScenarioError, match=r"packages\[1\]\.controller.*all must be 'pose'"):
        parse_scenario(data, Path("mixed.toml"))


def test_avoidance_takes_shapes_once_per_step_and_refuses_sizes():
    """Avoidance.adjust takes the bodies' shapes (avoidance.bodies, built once per step); an
    (N, 2) size array, what it took before, would unpack as four rows: it is refused."""
    poses = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]])
    sizes = np.array([[0.4, 0.2], [0.4, 0.2]])
    avoid = Avoidance(1.0, 0.12, 0.15, 2.0, 1.0)
    args = (np.zeros((2, 2)), np.ones(2), np.ones(2, dtype=bool), np.ones(2, dtype=bool), 1.5)
    v, in_range = avoid.adjust(0, np.array([1.0, 0.0]), poses, bodies(poses, sizes), *args)
    assert in_range == 1 and v[0] < 1.0  # heading at its neighbour 0.1 m away: slowed
    with pytest.raises(TypeError, match="shapes"):
        avoid.adjust(0, np.array([1.0, 0.0]), poses, sizes, *args)


def _drive_one(motor: WheelMotorModel, g: np.ndarray, q_des: np.ndarray, q_plan: np.ndarray, ref_acc: np.ndarray, mass: float, size: tuple, lever: np.ndarray):
    """Steps 5-7 of one package with the per-package arithmetic of controllers/allocation3.py and traction.py (the reference)."""
    params, period, cap = PoseParams(), 0.01, motor.rim_speed_cap_m_per_s(1.5)
    g = g.copy()
    q_des = q_des.copy()
    if not full_rank(g):
        q_des[2], g[:, 2] = 0.0, 0.0
    peak = float(np.max(np.abs(g @ q_des)))
    if peak > cap:
        q_des *= cap / peak
    q_acc = np.array([ref_acc[0], ref_acc[1], 0.0]) + (q_des - q_plan) / max(params.velocity_time_constant_s, period)
    inertia = mass * (size[0] ** 2 + size[1] ** 2) / 12.0
    to_forces = force_map(g)
    forces = to_forces @ np.array([mass * q_acc[0], mass * q_acc[1], inertia * q_acc[2]])
    s = traction_scale(forces, params.max_accel_fraction * wheel_force_share_n(mass, len(g), motor.contact_friction, motor.gravity_m_per_s2))
    rim_acc = g @ q_acc
    if motor.max_rim_accel_m_per_s2 > 0 and np.max(np.abs(rim_acc)) > motor.max_rim_accel_m_per_s2:
        s = min(s, motor.max_rim_accel_m_per_s2 / float(np.max(np.abs(rim_acc))))
    drag = to_forces @ np.array([motor.package_drag_n_s_per_m * q_plan[0], motor.package_drag_n_s_per_m * q_plan[1], 0.0])
    c_u, c_a, c_f = motor.voltage_coefficients(True)
    base, slope = c_u * (g @ q_plan) + c_f * drag, c_u * rim_acc * period + c_a * rim_acc + c_f * forces
    growing = base * slope > 0
    if np.any(growing):
        s = min(s, float((np.maximum(motor.voltage_cap_v - np.abs(base[growing]), 0.0) / np.abs(slope[growing])).min()))
    s = max(0.0, min(1.0, s))
    q_acc = q_acc * s
    q_plan = q_plan + q_acc * period
    volts = c_u * (g @ q_plan) + c_a * (g @ q_acc - q_plan[2] ** 2 * lever) + c_f * (s * forces + drag)
    return q_plan, q_acc, s, volts


CAPPED_MOTOR = WheelMotorModel(1e-3, 1e-3, 0.045, 0.07, 0.03, 4.5e-5, 0.3, 0.8, max_voltage_v=10.0, max_rim_accel_m_per_s2=2.0, package_drag_n_s_per_m=4.0)


@pytest.mark.parametrize("motor", [MOTOR, CAPPED_MOTOR])
def test_batched_drive_step_equals_each_package_alone(motor: WheelMotorModel) -> None:
    """The batched steps 5-7 (controllers/pose_drive.py) give every package what its own wheels
    give it alone: padded rows add nothing, whatever the other packages' wheel counts, including
    packages whose wheels cannot turn them (one or two wheels, or one drive direction)."""
    _, wheel_xy, drive_xy = make_floor(3.0, 3.0)
    rng = np.random.default_rng(7)
    limits = StepLimits(motor, motor.rim_speed_cap_m_per_s(1.5), PoseParams().max_accel_fraction, 0.01, PoseParams().velocity_time_constant_s, True)
    same_direction = np.flatnonzero(np.all(np.isclose(drive_xy, drive_xy[0]), axis=1))
    for trial in range(20):
        n = 5
        owner = np.full(len(wheel_xy), -1)
        picks = rng.permutation(len(wheel_xy))
        counts = [1, 2, int(rng.integers(3, 14)), int(rng.integers(3, 30)), 4]
        start = 0
        for i, c in enumerate(counts[:4]):
            owner[picks[start : start + c]] = i
            start += c
        owner[np.setdiff1d(same_direction, np.flatnonzero(owner >= 0))[:4]] = 4  # rank 2: one drive direction
        rows = np.arange(n)
        block = wheel_block(owner, rows)
        assert [list(block.ids[i][block.valid[i]]) for i in range(n)] == [list(np.flatnonzero(owner == i)) for i in range(n)]
        centre = rng.uniform(0.5, 2.5, (n, 2))
        g, lever = twist_matrices(block, wheel_xy, drive_xy, centre)
        q_des, q_plan = rng.normal(0, 1.0, (n, 3)), rng.normal(0, 0.5, (n, 3))
        ref_acc, mass, size = rng.normal(0, 1.0, (n, 2)), rng.uniform(1, 10, n), rng.uniform(0.2, 0.8, (n, 2))
        plan, yaw_ok = drive(limits, g, lever, block.count, q_des, q_plan, ref_acc, mass, size)
        for i in range(n):
            idx = np.flatnonzero(owner == i)
            gi = twist_matrix(wheel_xy[idx], drive_xy[idx], centre[i])
            lever_i = np.sum((wheel_xy[idx] - centre[i]) * drive_xy[idx], axis=1)
            want = _drive_one(motor, gi, q_des[i], q_plan[i], ref_acc[i], mass[i], tuple(size[i]), lever_i)
            assert yaw_ok[i] == full_rank(gi), (trial, i)
            np.testing.assert_allclose(plan.q_plan[i], want[0], rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(plan.q_acc[i], want[1], rtol=1e-12, atol=1e-12)
            assert plan.scale[i] == pytest.approx(want[2], rel=1e-12, abs=1e-14)
            np.testing.assert_allclose(plan.volts[i][block.valid[i]], want[3], rtol=1e-12, atol=1e-10)
        assert not yaw_ok[0] and not yaw_ok[1] and not yaw_ok[4]


def test_owned_and_prespin_wheels_get_their_voltages_and_no_other_wheel_does() -> None:
    """The controller's wiring of the batched drive: two packages near each other and a third without
    a reference. Each controlled package's owned wheels are driven; its pre-spin halo (wheels within
    prespin_margin_m that nobody owns, split between the two by the owner rule) gets
    c_u G q_plan + c_a G q_acc of the twist it plans about its own centre (at the first step from
    rest q_acc = q_plan / T; the first package turns toward a fixed yaw); every other wheel gets
    0 V, and the third package owns nothing."""
    floor, wheel_xy, drive_xy = make_floor(4.0, 3.0)
    packages = [PosePackage(Line((1.0, 1.5), (2.0, 1.5), 2.0), (0.6, 0.4), 5.0, yaw=0.6), PosePackage(Line((1.7, 1.0), (1.7, 2.5), 2.0), (0.4, 0.4), 3.0)]
    packages.append(PosePackage(None, (0.4, 0.4), 3.0))
    start = np.array([[0.9, 1.4, 0.2], [1.7, 0.9, 0.0], [3.0, 0.48, 0.0]])
    out = PoseController(packages, floor, SETTINGS).update(0.0, start)
    assert out.planned_yaw_rate_rad_s[0] > 0.0 and out.planned_yaw_rate_rad_s[1] == 0.0
    c_u, c_a, _ = MOTOR.voltage_coefficients(True)
    sizes = np.array([p.size_xy for p in packages])
    grown = floor.wheels_under(start, sizes + 2 * PoseParams().prespin_margin_m)
    halo_sets = [grown[i][out.wheel_owner[grown[i]] < 0] for i in (0, 1)] + [np.empty(0, dtype=np.int64)]
    halo_owner = floor.wheel_owners(halo_sets, start[:, :2])
    assert np.all(np.isin(np.flatnonzero(halo_owner >= 0), np.concatenate(halo_sets[:2])))
    driven = np.zeros(len(wheel_xy), dtype=bool)
    for i in (0, 1):
        owned, halo = np.flatnonzero(out.wheel_owner == i), np.flatnonzero(halo_owner == i)
        assert len(owned) >= 3 and np.all(out.wheel_voltages_v[owned] != 0.0)
        g = twist_matrix(wheel_xy[halo], drive_xy[halo], start[i, :2])
        q_plan = np.array([*out.planned_velocity_xy[i], out.planned_yaw_rate_rad_s[i]])
        q_acc = q_plan / SETTINGS.control_period_s
        np.testing.assert_allclose(q_acc[:2], out.accel_command_xy[i], rtol=1e-12)
        assert len(halo) > 10
        np.testing.assert_allclose(out.wheel_voltages_v[halo], c_u * (g @ q_plan) + c_a * (g @ q_acc), rtol=1e-12, atol=1e-12)
        driven[owned] = driven[halo] = True
    assert not np.any(out.wheel_voltages_v[~driven]), "a wheel neither owned nor in a halo was driven"
    assert not np.any(out.wheel_owner[floor.wheels_under(start[2:3], sizes[2:3])[0]] >= 0)
