"""Validation of the MuJoCo twin against the no-slip linear model of eq. 3-4 (PHYSICAL params).

Set-up: a small cluster of modules (not a single module: a single module's three wheels form a
triangle 0.21 m across, so a package's centre of mass leaves it after ~0.1 s at 0.6 m/s and the
package tips). The package starts in the steady state of the no-slip model, because the motor's
electrical time constant L/R = 1 s would otherwise need metres of floor to reach steady state;
if the twin slips or judders it drifts away from that state, which is what the tests measure.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.mujoco import parts
from omnitwin.engines.mujoco.cache import compile_cached
from omnitwin.engines.mujoco.plant import MujocoPlant
from omnitwin.engines.mujoco.window import WINDOW_MARGIN_M, window_margin_m, window_slots_needed
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import PAPER, PHYSICAL, ConveyorParams, DriveLimits
from omnitwin.scenario.load import load_scenario
from omnitwin.sim.member import make_plant
from omnitwin.sim.runner import run_scenario

from .conftest import ROOT

CLUSTER = Floor(1.8, 1.6)  # 5 x 6 modules around (0.9, 0.78)
START = (0.9, 0.78, 0.0)
PACKAGE = BoxBody("box", 0.8, 0.4, 0.2, 2.0, START)
# The physics steps the scenarios may use: every validation test runs at each of them.
PHYSICS_STEPS_S = [1e-3, 2e-3]


def noslip_steady_state(params: ConveyorParams, floor: Floor, wheels: np.ndarray, voltages: np.ndarray) -> np.ndarray:
    """Steady package velocity (2,) [m/s] if the wheels under it roll without slip.

    Per wheel k: V_k = R i_k + Kb w_k, w_k = d_k . v / r_W, and eq. 3 at steady state
    Kt i_k = zeta w_k + r_W F_k. The package: sum_k F_k d_k = c sum_k (a_k . v) a_k + mu v, with c the
    lateral drag of one touching roller (its bearing damping / roller radius^2, one roller per wheel).
    Eliminating i_k and F_k gives a 2 x 2 linear system in v.
    """
    m, w = params.motor, params.wheel
    d = floor.wheel_drive_xy[wheels]
    a = floor.wheel_axle_xy[wheels]
    v_k = voltages[wheels]
    k_drive = (m.torque_constant_nm_per_a * m.back_emf_v_s_per_rad / m.resistance_ohm + w.axle_damping_nm_s_per_rad) / w.radius_m**2
    lhs = k_drive * d.T @ d + w.roller_drag_n_s_per_m * a.T @ a + params.friction.package_viscous_n_s_per_m * np.eye(2)
    rhs = (m.torque_constant_nm_per_a / (w.radius_m * m.resistance_ohm)) * d.T @ v_k
    return np.linalg.solve(lhs, rhs)


def start_in_steady_state(plant: MujocoPlant, voltages: np.ndarray, v_pkg: np.ndarray) -> None:
    p, floor = plant.params, plant.floor
    omega = floor.wheel_drive_xy @ v_pkg / p.wheel.radius_m  # every wheel turns as if a package rolled on it
    current = (voltages - p.motor.back_emf_v_s_per_rad * omega) / p.motor.resistance_ohm
    plant.set_state(wheel_speeds_rad_s=omega, wheel_currents_a=current, package_velocities=v_pkg[None])


@pytest.fixture(scope="module")
def cluster_model():
    return compile_cached(CLUSTER, PHYSICAL, [PACKAGE], [], use_cache=False)


def _settled_plant(model, dt: float, settle_s: float = 0.2) -> MujocoPlant:
    plant = MujocoPlant(CLUSTER, PHYSICAL, [PACKAGE], [], dt, model=model)
    plant.step(np.zeros(CLUSTER.n_wheels), settle_s)
    return plant


@pytest.mark.parametrize("dt", PHYSICS_STEPS_S)
@pytest.mark.parametrize("direction_deg", [0, 60, 120, 180, 240, 300])
def test_steady_speed_matches_noslip_model(cluster_model, direction_deg, dt):
    plant = _settled_plant(cluster_model, dt)
    u = np.array([math.cos(math.radians(direction_deg)), math.sin(math.radians(direction_deg))])  # [V]
    voltages = CLUSTER.wheel_drive_xy @ u
    wheels = CLUSTER.wheels_under(plant.package_poses(), PACKAGE.size_xy[None])[0]
    v_pred = noslip_steady_state(PHYSICAL, CLUSTER, wheels, voltages)
    start_in_steady_state(plant, voltages, v_pred)
    z0 = plant.package_heights_m()[0]
    speeds, heights, yaw_rates = [], [], []
    for _ in range(round(0.3 / dt)):  # 0.3 s, 0.18 m
        plant.step(voltages, dt)
        speeds.append(plant.package_velocities()[0])
        heights.append(plant.package_heights_m()[0])
        yaw_rates.append(plant.package_yaw_rates_rad_s()[0])
    v_mean = np.mean(speeds[len(speeds) // 3 :], axis=0)
    print(
        f"dir {direction_deg}: v {v_mean} pred {v_pred} ratio {np.linalg.norm(v_mean) / np.linalg.norm(v_pred):.4f} "
        f"ripple {1e3 * np.ptp(heights):.3f} mm max yaw rate {np.max(np.abs(yaw_rates)):.4f} rad/s"
    )
    assert np.linalg.norm(v_mean - v_pred) < 0.05 * np.linalg.norm(v_pred)
    assert np.max(np.abs(yaw_rates)) < 0.05
    assert np.ptp(heights) < 1e-3 and abs(z0 - heights[-1]) < 1e-3
    assert plant.warning_count() == 0


@pytest.mark.parametrize("dt", PHYSICS_STEPS_S)
def test_package_at_rest_does_not_drift_at_zero_volts(cluster_model, dt):
    plant = _settled_plant(cluster_model, dt)
    p0 = plant.package_poses()[0]
    plant.step(np.zeros(CLUSTER.n_wheels), 5.0)
    p1 = plant.package_poses()[0]
    print(f"drift in 5 s: {1e3 * np.hypot(*(p1[:2] - p0[:2])):.4f} mm, yaw {p1[2] - p0[2]:.2e} rad")
    assert np.hypot(*(p1[:2] - p0[:2])) < 1e-3
    assert plant.warning_count() == 0


@pytest.mark.slow
@pytest.mark.parametrize("dt", PHYSICS_STEPS_S)
def test_speed_kept_crossing_modules(dt):
    floor = Floor(3.0, 1.0)
    pkg = BoxBody("box", 0.8, 0.4, 0.2, 2.0, (0.6, 0.47, 0.0))
    plant = MujocoPlant(floor, PHYSICAL, [pkg], [], dt, use_cache=False)
    plant.step(np.zeros(floor.n_wheels), 0.2)
    voltages = floor.wheel_drive_xy @ np.array([1.0, 0.0])
    wheels = floor.wheels_under(plant.package_poses(), pkg.size_xy[None])[0]
    v_pred = noslip_steady_state(PHYSICAL, floor, wheels, voltages)
    start_in_steady_state(plant, voltages, v_pred)
    speeds = []
    for _ in range(round(2.5 / dt)):  # 2.5 s, 1.5 m: about four module pitches
        plant.step(voltages, dt)
        speeds.append(np.linalg.norm(plant.package_velocities()[0]))
    speeds = np.asarray(speeds)
    # 20 ms moving average: the speed the package keeps, not the judder of one roller hand-over
    window = round(0.02 / dt)
    smooth = np.convolve(speeds, np.ones(window) / window, mode="valid")
    x_end = plant.package_poses()[0, 0]
    print(f"crossing: x {x_end:.3f} m, speed min {smooth.min():.4f} max {smooth.max():.4f} pred {np.linalg.norm(v_pred):.4f}")
    assert x_end > 1.8
    assert np.all(np.abs(smooth / np.linalg.norm(v_pred) - 1) < 0.10)
    assert plant.warning_count() == 0


# --- window layout (big floors) ---------------------------------------------------------------
def _drive_across(layout: str, steps: int = 150, yaw: float = 0.0, volts: float = 1.0, **options):
    floor = Floor(3.0, 1.0)
    pkg = BoxBody("box", 0.8, 0.4, 0.2, 2.0, (0.6, 0.47, yaw))
    plant = MujocoPlant(floor, PHYSICAL, [pkg], [], 1e-3, layout=layout, use_cache=False, **options)
    plant.step(np.zeros(floor.n_wheels), 0.2)
    voltages = floor.wheel_drive_xy @ np.array([volts, 0.0])
    wheels = floor.wheels_under(plant.package_poses(), pkg.size_xy[None])[0]
    start_in_steady_state(plant, voltages, noslip_steady_state(PHYSICAL, floor, wheels, voltages))
    used = 0
    for _ in range(steps):  # 10 ms control steps
        plant.step(voltages, 0.01)
        used = max(used, int(plant.diagnostics()["window_slots_used"][0]))
    return plant, used


def test_window_layout_matches_the_full_floor():
    """Moving module slots under the package gives the same motion as simulating every module:
    wheels outside the window are unloaded, so eq. 3-4 with F = 0 is all they do, advanced with
    MuJoCo's own one-step map (engines/mujoco/unloaded.py; an exact ZOH differed by 3.7 um here
    under the discrete integrator). Tolerance: the hand-over copies hub states exactly, so only
    round-off differs (measured 2e-13 m)."""
    full, _ = _drive_across("full")
    window, used = _drive_across("window")
    assert window.n_slots < full.n_slots and used <= window.n_slots
    np.testing.assert_allclose(window.package_poses(), full.package_poses(), atol=1e-6)
    np.testing.assert_allclose(window.wheel_speeds_rad_s(), full.wheel_speeds_rad_s(), atol=1e-4)
    np.testing.assert_allclose(window.wheel_currents_a(), full.wheel_currents_a(), atol=1e-3)
    assert window.warning_count() == 0


def test_pointing_parked_slots_at_the_sink_never_misses_a_contact():
    """Parked slots' package-roller pairs point at the sink geom: the motion must be the same as
    with the pairs left on their last packages. Tolerance: round-off only."""
    masked, _ = _drive_across("window", steps=80)
    unmasked, _ = _drive_across("window", steps=80, mask_parked_slots=False)
    np.testing.assert_allclose(masked.package_poses(), unmasked.package_poses(), atol=1e-9)
    np.testing.assert_allclose(masked.wheel_speeds_rad_s(), unmasked.wheel_speeds_rad_s(), atol=1e-7)
    assert masked.data.ncon == unmasked.data.ncon


def test_window_contacts_come_from_active_slots_through_their_pairs():
    """Every package-roller contact of the window is an active slot's roller on a package its
    pairs point at; parked slots' pairs all point at the sink; rollers are out of the broad phase."""
    plant, _ = _drive_across("window", steps=40)
    m, d, idx, pool = plant.model, plant.data, plant.index, plant.slots
    rollers = idx.geom_slot >= 0
    assert not np.any(m.geom_contype[rollers] | m.geom_conaffinity[rollers])
    parked = ~pool.active()
    assert parked.any() and np.all(m.pair_geom1[idx.slot_pairs[parked]] == idx.sink_geom)
    assert d.ncon > 0
    for g in d.contact.geom:
        slot, pkg = idx.geom_slot[g].max(), idx.geom_package[g].max()
        assert slot >= 0 and pkg >= 0 and pool.active()[slot]
        assert idx.pkg_geom[pkg] in m.pair_geom1[idx.slot_pairs[slot]]


def test_the_pool_is_sized_by_the_drives_top_speed():
    """The run loop sizes the window's pool for POOL_SPEED_FACTOR x the drive's top rim speed over
    one control step: with a 1 ms physics step, the physical set's 1.5 m/s cap gives 3.4 cm contact
    reach + 1 cm safety + 1.9 cm motion, rounded up to 7 cm (without the speed term: 6 cm); without
    a cap (the paper set, or a cap too fast), the largest margin; room is kept for SPLIT_SPEED_M_S
    over a physics step (2 cm at 2 ms, which then decides)."""
    assert window_margin_m(PHYSICAL, DriveLimits(), 0.01, 0.001) == pytest.approx(0.07)
    assert window_margin_m(PAPER, DriveLimits(max_rim_speed_m_per_s=2.4), 0.01, 0.001) == pytest.approx(
        0.08
    )  # 3 cm of motion (limits only tighten a set's own)
    assert window_margin_m(PHYSICAL, DriveLimits(), 0.01, 0.002) == pytest.approx(0.07)
    assert window_margin_m(PHYSICAL, DriveLimits(max_rim_speed_m_per_s=1.0), 0.01, 0.002) == pytest.approx(0.07)  # 2 cm over a 2 ms physics step > 1.25 cm
    assert window_margin_m(PHYSICAL, DriveLimits(max_rim_speed_m_per_s=0.5), 0.01, 0.001) == pytest.approx(0.06)
    assert window_margin_m(PAPER, DriveLimits(), 0.01, 0.002) == WINDOW_MARGIN_M
    assert window_margin_m(PAPER, DriveLimits(max_voltage_v=100.0), 0.01, 0.002) == WINDOW_MARGIN_M
    assert window_margin_m(PHYSICAL, DriveLimits(), 0.002, 0.002) == pytest.approx(0.07)  # 2 cm at 10 m/s over 2 ms
    scenario = load_scenario(ROOT / "scenarios/paper/four_packages.toml")
    boxes = [p.body for p in scenario.packages]
    plant = make_plant(scenario, PHYSICAL, {"use_cache": False})
    try:
        assert plant.n_slots == window_slots_needed(scenario.floor, boxes, 0.07) < window_slots_needed(scenario.floor, boxes)
    finally:
        plant.close()
    for bad in (0.075, 0.04, 0.13, math.nan):
        with pytest.raises(ValueError, match="window_margin_m"):
            MujocoPlant(Floor(3.0, 1.0), PHYSICAL, [PACKAGE], [], layout="window", window_margin_m=bad, use_cache=False)


def test_a_box_faster_than_its_pool_was_sized_for_still_matches_the_full_floor():
    """A pool sized for 7 cm of reach (1.5 m/s: one update per 10 ms step up to 2.6 m/s) and a box
    at about 3 m/s: the window updates several times per control step, and the motion is the full
    floor's. Tolerance: round-off only, as in test_window_layout_matches_the_full_floor."""
    full, _ = _drive_across("full", steps=30, volts=5.0)
    window, used = _drive_across("window", steps=30, volts=5.0, window_margin_m=0.07)
    assert window.slots.steps_per_update(window.package_velocities(), np.zeros(1), np.array([[0.8, 0.4]]), 0.01, 10) < 10
    assert used <= window.n_slots == window_slots_needed(Floor(3.0, 1.0), [PACKAGE], 0.07)
    np.testing.assert_allclose(window.package_poses(), full.package_poses(), atol=1e-6)
    assert window.warning_count() == 0


def test_window_pool_size_covers_a_rotated_package():
    _, used = _drive_across("window", steps=60, yaw=math.pi / 4)

    assert used <= window_slots_needed(Floor(3.0, 1.0), [PACKAGE])


def test_window_pool_exhaustion_is_an_error():
    floor = Floor(3.0, 1.0)
    with pytest.raises(RuntimeError, match="exhausted"):
        MujocoPlant(floor, PHYSICAL, [BoxBody("box", 0.8, 0.4, 0.2, 2.0, (1.5, 0.47, 0.0))], [], layout="window", n_slots=2, use_cache=False)


def test_runs_are_deterministic():
    a, _ = _drive_across("window", steps=30)
    b, _ = _drive_across("window", steps=30)
    np.testing.assert_array_equal(a.package_poses(), b.package_poses())
    np.testing.assert_array_equal(a.wheel_currents_a(), b.wheel_currents_a())


# --- faults, feeds -------------------------------------------------------------------------------
@pytest.mark.parametrize("layout", ["full", "window"])
def test_dead_and_seized_wheels(layout):

    floor = Floor(1.8, 1.6)
    dead = np.zeros(floor.n_wheels, bool)
    seized = np.zeros(floor.n_wheels, bool)
    dead[[0, 4]] = True
    seized[[1, 5]] = True
    plant = MujocoPlant(floor, PHYSICAL, [], [], faults=WheelFaults(dead, seized), layout=layout, use_cache=False)
    plant.set_state(wheel_speeds_rad_s=np.full(floor.n_wheels, 10.0))
    plant.step(np.ones(floor.n_wheels), 0.05)
    i, w = plant.wheel_currents_a(), plant.wheel_speeds_rad_s()
    assert np.all(i[dead | seized] == 0.0)
    assert np.all(np.abs(w[seized]) < 1e-3)
    # a dead wheel coasts down under zeta alone: 10 exp(-t zeta / I_W) is ~0 after 50 ms
    assert np.all(np.abs(w[dead]) < 1e-3)
    live = ~(dead | seized)
    assert np.all(i[live] > 0) and np.all(w[live] > 5)


def test_place_package_parks_off_the_floor_and_returns():
    plant = MujocoPlant(CLUSTER, PHYSICAL, [PACKAGE], [], use_cache=False)
    plant.place_package(0, (-50.0, -50.0, 0.0))
    plant.step(np.zeros(CLUSTER.n_wheels), 0.5)
    pose = plant.package_poses()[0]
    np.testing.assert_allclose(pose, [-50.0, -50.0, 0.0], atol=1e-9)  # gravity-compensated, still
    plant.place_package(0, (0.9, 0.78, 0.3))
    plant.step(np.zeros(CLUSTER.n_wheels), 0.3)
    np.testing.assert_allclose(plant.package_poses()[0], [0.9, 0.78, 0.3], atol=1e-4)
    assert abs(plant.package_heights_m()[0] - (parts.envelope_top_z_m(PHYSICAL) + 0.1)) < 1e-4
    assert plant.warning_count() == 0 and plant.warning_message() is None


def test_a_box_too_fast_for_one_window_update_gets_several():
    """A 10 ms step moving a box more than the margin allows (about 7.6 m/s) is split into window updates."""
    plant = MujocoPlant(Floor(3.0, 1.0), PHYSICAL, [BoxBody("box", 0.8, 0.4, 0.2, 2.0, (1.5, 0.5, 0.0))], [], layout="window", use_cache=False)
    size = np.array([[0.8, 0.4]])

    def per_update(v, spin=0.0, steps=20):
        return plant.slots.steps_per_update(np.array([[v, 0.0]]), np.array([spin]), size, 0.01, steps)

    # 0.05 m in the step: one update; 0.1 m: 15 of 20 steps (0.075 <= 0.076 m); 0.05 + 30 x 0.447 x 0.01 = 0.184 m: 8;
    # 100 m in the step: 1 step each. 0.14 m over 5 steps: 2 (0.056 m), where an even split in two gave one of 3 steps (0.084 m)
    assert (per_update(5.0), per_update(10.0), per_update(5.0, 30.0), per_update(1e4), per_update(14.0, steps=5)) == (20, 15, 8, 1, 2)


def test_the_paper_set_twin_runs_past_the_window_margin():
    """fstc_case1 on the paper set slides and spins (centre speed up to 2.2 m/s, a spin of tens of rad/s at the corners):
    the twin stopped it at 4.15 s ("a package moves 0.079 m in one step: more than the window margin allows") before a
    fast box got several window updates per step."""
    scenario = load_scenario(ROOT / "scenarios/paper/fstc_case1.toml").with_overrides(duration_s=5.0)
    result = run_scenario(scenario, "mujoco")
    assert result.aborted is None and float(result.t_s[-1]) == pytest.approx(5.0)


def test_the_physical_limit_starts_where_the_window_is():
    """bench's limit plant (analysis/bench_twin.py) is built in the window's state at each block:
    the same package poses and velocities, and for the wheels it holds the same speeds. The
    carrying set adds to the wheels under the box those whose rollers touch it (a box's edge can
    rest on rollers of wheels just outside it)."""
    from omnitwin.analysis.bench_twin import _limit_plant, _touching_wheels  # noqa: PLC0415

    window, _ = _drive_across("window", steps=20)
    under = window.floor.wheels_under(window.package_poses(), np.array([window.packages[0].size_xy]))
    touching = _touching_wheels(window)
    assert len(touching[0]) > 0  # the box rests on rollers
    try:
        for wheels in (under, [np.union1d(u, t) for u, t in zip(under, touching, strict=True)]):
            limit = _limit_plant(window, PHYSICAL, wheels)
            try:
                assert np.array_equal(limit.package_poses(), window.package_poses())
                assert np.array_equal(limit.package_velocities(), window.package_velocities())
                held = wheels[0]
                for state in ("wheel_angles_rad", "wheel_speeds_rad_s", "wheel_currents_a"):
                    assert np.array_equal(getattr(limit, state)()[held], getattr(window, state)()[held]), state
                assert limit.n_slots == len(held)
            finally:
                limit.close()
    finally:
        window.close()
