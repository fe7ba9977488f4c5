"""The ideal engine against eq. 1-4 solved independently (scipy solve_ivp)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from omnitwin.engines.faults import WheelFaults
from omnitwin.engines.ideal import IdealPlant
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import PAPER, PHYSICAL

M, W = PAPER.motor, PAPER.wheel


def _free_wheel_rhs(t, y, v):
    omega, i = y
    return [
        (M.torque_constant_nm_per_a * i - W.axle_damping_nm_s_per_rad * omega) / W.inertia_kg_m2,
        (v - M.resistance_ohm * i - M.back_emf_v_s_per_rad * omega) / M.inductance_h,
    ]


def test_free_wheel_step_matches_eq3_eq4():
    floor = Floor(1.0, 1.0)
    plant = IdealPlant(floor, [PAPER], [[]], step_s=0.001).member(0)
    ref = solve_ivp(_free_wheel_rhs, (0, 0.5), [0.0, 0.0], args=(1.0,), method="Radau", rtol=1e-10, atol=1e-12, dense_output=True)
    for t_end in (0.05, 0.2, 0.5):
        while plant.time_s < t_end - 1e-12:
            plant.step(np.ones(floor.n_wheels), 0.001)
        # exact discretisation: agreement to the ODE solver's own tolerance
        np.testing.assert_allclose(plant.wheel_speeds_rad_s(), ref.sol(t_end)[0], rtol=1e-7)
        np.testing.assert_allclose(plant.wheel_currents_a(), ref.sol(t_end)[1], rtol=1e-7)
    # READING.md figures: 8.86 rad/s at 50 ms, 18.26 at 200 ms, 20.23 at 500 ms
    assert ref.sol(0.05)[0] == pytest.approx(8.86, abs=0.005)
    assert ref.sol(0.2)[0] == pytest.approx(18.26, abs=0.005)
    assert ref.sol(0.5)[0] == pytest.approx(20.23, abs=0.005)


def _package_rhs(params, n_types, mass):
    """Eq. 1-4 with no slip, written per wheel (not aggregated), for an independent check."""
    m, w, f = params.motor, params.wheel, params.friction
    floor = Floor(1.0, 1.0)
    d = floor.module.drive_directions_xy
    a = floor.module.axle_directions_xy
    types = np.repeat(np.arange(3), n_types)

    def rhs(t, y, volts):
        v = y[2:4]
        i = y[4:]
        omega = d[types] @ v / w.radius_m
        # wheel eq. 3 with omega' = d . v' / r_W; solve jointly for v'
        mass_matrix = mass * np.eye(2) + w.inertia_kg_m2 / w.radius_m**2 * sum(np.outer(d[k], d[k]) for k in types)
        force = sum(d[k] * (m.torque_constant_nm_per_a * i[j] - w.axle_damping_nm_s_per_rad * omega[j]) / w.radius_m for j, k in enumerate(types))
        force = force - f.package_viscous_n_s_per_m * v - w.roller_drag_n_s_per_m * sum(np.outer(a[k], a[k]) for k in types) @ v
        dv = np.linalg.solve(mass_matrix, force)
        di = (volts - m.resistance_ohm * i - m.back_emf_v_s_per_rad * omega) / m.inductance_h
        return np.concatenate([v, dv, di])

    return rhs, types


@pytest.mark.parametrize("params", [PAPER, PHYSICAL], ids=["paper", "physical"])
def test_package_on_fixed_wheels_matches_per_wheel_ode(params):
    # a 2 x 2 m floor and a 0.8 x 0.4 package that stays on the same wheels for 0.1 s
    floor = Floor(2.0, 2.0)
    body = BoxBody("P1", 0.8, 0.4, 0.2, 2.0, (1.05, 1.1, 0.1))  # no wheel within 5 mm of the footprint edge
    plant = IdealPlant(floor, [params], [[body]], step_s=0.001).member(0)
    under = floor.wheels_under(np.array([body.start_xyyaw]), body.size_xy[None])[0]
    counts = np.bincount(floor.wheel_type[under], minlength=3)
    u = np.array([0.05, 0.02])  # slow: 0.1 s moves the package ~3 mm, no wheel enters or leaves
    volts = np.zeros(floor.n_wheels)
    volts[under] = floor.wheel_drive_xy[under] @ u
    for _ in range(100):
        plant.step(volts, 0.001)
    assert np.array_equal(floor.wheels_under(plant.package_poses(), body.size_xy[None])[0], under)
    rhs, _types = _package_rhs(params, counts, 2.0)
    order = np.argsort(floor.wheel_type[under], kind="stable")
    v_sorted = volts[under][order]
    ref = solve_ivp(rhs, (0, 0.1), np.concatenate([[1.05, 1.1, 0, 0], np.zeros(len(under))]), args=(v_sorted,), method="Radau", rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(plant.package_poses()[0, :2], ref.y[0:2, -1], rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(plant.package_velocities()[0], ref.y[2:4, -1], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(plant.wheel_currents_a()[under][order], ref.y[4:, -1], rtol=1e-6, atol=1e-8)


def _drive(floor, plant, u, steps, step_s):
    size = plant.size_xy
    for _ in range(steps):
        under = floor.wheels_under(plant.package_poses(), size)[0]
        volts = np.zeros(floor.n_wheels)
        volts[under] = floor.wheel_drive_xy[under] @ u
        plant.step(volts, step_s)
    return plant.package_velocities()[0]


def test_steady_no_slip_speed_on_fixed_wheels():
    # a 40 x 40 m box over a 2 x 2 m floor: every wheel stays under it for the whole run, so no hand-over.
    # steady state of eq. 3-4 with no slip and only roller drag (physical set):
    # per wheel V = R i + Kb w, Kt i = zeta w + r_W F, sum_j d_j F_j = c_r sum a_j a_j^T v
    floor = Floor(2.0, 2.0)
    plant = IdealPlant(floor, [PHYSICAL], [[BoxBody("P1", 40.0, 40.0, 0.2, 2.0, (1.0, 1.0, 0.0))]], step_s=0.01).member(0)
    u = np.array([0.5, -0.2])
    v = _drive(floor, plant, u, 1500, 0.01)  # 15 s = 15 electrical time constants
    m, w = PHYSICAL.motor, PHYSICAL.wheel
    # with S = sum_k d d^T = sum_k a a^T = 1.5 n I the module count cancels:
    # (Kt / (R r_W)) u = (Kt Kb / (R r_W^2) + zeta / r_W^2 + c_r) v
    kt, kb, r, rw = m.torque_constant_nm_per_a, m.back_emf_v_s_per_rad, m.resistance_ohm, w.radius_m
    expected = (kt / (r * rw)) * u / (kt * kb / (r * rw**2) + w.axle_damping_nm_s_per_rad / rw**2 + w.roller_drag_n_s_per_m)
    np.testing.assert_allclose(v, expected, rtol=1e-6)  # converged to 1e-6 after 15 time constants


def test_wheel_hand_over_costs_a_few_percent_of_speed():
    # a moving package keeps capturing wheels whose current must build up through L = 1 mH:
    # with L / R = 1 s this costs a few percent of the steady speed (a property of eq. 4's constants).
    floor = Floor(10.0, 3.0)
    plant = IdealPlant(floor, [PHYSICAL], [[BoxBody("P1", 0.8, 0.4, 0.2, 2.0, (1.0, 1.5, 0.0))]], step_s=0.01).member(0)
    v = _drive(floor, plant, np.array([0.5, 0.0]), 300, 0.01)
    no_slip = W.radius_m * PAPER.no_load_speed_rad_s_per_v() * 0.5
    assert 0.9 * no_slip < v[0] < no_slip
    assert abs(v[1]) < 0.02 * no_slip


def test_ideal_engine_is_deterministic():
    floor = Floor(3.0, 3.0)
    runs = []
    for _ in range(2):
        plant = IdealPlant(floor, [PAPER], [[BoxBody("P1", 0.8, 0.4, 0.2, 2.0, (1.0, 1.0, 0.3))]], step_s=0.01).member(0)
        rng = np.random.default_rng(5)
        for _ in range(50):
            plant.step(rng.uniform(-1, 1, floor.n_wheels), 0.01)
        runs.append((plant.package_poses(), plant.wheel_currents_a()))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])


def _crossing_plants(count: int, faulty: bool = False) -> list[IdealPlant]:
    floor = Floor(4.0, 3.0)
    boxes = [[BoxBody("P1", 0.8, 0.4, 0.2, 2.0, (0.8 + 0.3 * b, 1.0 + 0.2 * b, 0.2 * b)), BoxBody("P2", 0.6, 0.4, 0.2, 2.0, (3.0, 2.0, 0.0))] for b in range(3)]
    faults = None
    if faulty:  # every 17th motor dead, every 29th hub seized, on member 1 only
        dead, seized = np.arange(floor.n_wheels) % 17 == 3, np.arange(floor.n_wheels) % 29 == 5
        faults = [WheelFaults.none(floor.n_wheels), WheelFaults(dead, seized), WheelFaults.none(floor.n_wheels)]
    return [IdealPlant(floor, [PHYSICAL, PAPER, PHYSICAL], boxes, step_s=0.01, faults=faults) for _ in range(count)]


@pytest.mark.parametrize("faulty", [False, True])
def test_sparse_free_wheels_step_every_wheel_that_is_not_at_rest(faulty):
    # The free wheels stepped each step are found from a kept set of wheels that may be awake
    # and from the voltages' support, never from a pass over the floor. Reference: the same
    # plant made to step every free wheel (a wheel at rest under 0 V stays exactly 0, so this
    # changes no number if the kept set misses none). Three members cross the floor under
    # owned-wheel voltages, leave spinning wheels behind, and member 1 sits out some steps
    # (its rows given as -1, as the run loop does for a stopped member) and some steps give
    # every wheel a voltage with no support.
    sparse, reference = _crossing_plants(2, faulty)
    floor, w = sparse.floor, sparse.floor.n_wheels
    rng = np.random.default_rng(11)
    for step in range(120):
        sets = floor.wheels_under(sparse.pose, sparse.size_xy)
        volts = np.zeros((3, w))
        for p, wheels in enumerate(sets):
            volts[p // 2, wheels] = floor.wheel_drive_xy[wheels] @ np.array([3.0, 1.5]) * (1.0 if step < 80 else 0.0)
        support = np.nonzero(volts)
        members = np.array([0, -1 if 30 <= step < 60 else 1, 2])
        if step % 25 == 7 and step < 60:  # a dense step: stray voltages anywhere, no support
            volts[2, rng.integers(0, w, 40)] = rng.uniform(-2.0, 2.0, 40)
            support = None
        reference._maybe_awake = np.arange(3 * w)  # every wheel a candidate
        for plant in (sparse, reference):
            plant.step(volts, 0.01, members, support)
            if faulty and step == 65:  # member 1's faults cleared mid-run: the plant leaves its faults' pass
                plant.restart_member(
                    1, PAPER, [BoxBody("P1", 0.8, 0.4, 0.2, 2.0, (1.5, 1.5, 0.0)), BoxBody("P2", 0.6, 0.4, 0.2, 2.0, (3.0, 2.0, 0.0))], WheelFaults.none(w)
                )
    awake = np.logical_or(sparse.omega, sparse.current)
    assert awake.sum() > 50  # wheels left spinning behind the packages: the case being tested
    for a, b in ((sparse.omega, reference.omega), (sparse.current, reference.current), (sparse.pose, reference.pose)):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(sparse.awake, awake)
    assert len(np.unique(sparse._maybe_awake)) == len(sparse._maybe_awake)  # the kept set carries no repeats


def test_rows_of_some_members_step_as_the_whole_floor_with_zeros_for_the_others():
    rows, whole = _crossing_plants(2)
    floor, w = rows.floor, rows.floor.n_wheels
    for _ in range(60):
        sets = floor.wheels_under(rows.pose, rows.size_xy)
        volts = np.zeros((3, w))
        for p, wheels in enumerate(sets):
            volts[p // 2, wheels] = floor.wheel_drive_xy[wheels] @ np.array([2.0, -1.0])
        given = volts[[2, 0]]  # members 2 and 0, in that order; member 1 gets 0 V
        whole_volts = volts.copy()
        whole_volts[1] = 0.0
        rows.step(given, 0.01, np.array([2, 0]), np.nonzero(given))
        whole.step(whole_volts, 0.01)
    for a, b in ((rows.omega, whole.omega), (rows.current, whole.current), (rows.pose, whole.pose)):
        np.testing.assert_array_equal(a, b)
