"""FSTC (eq. 5-8), FICA (eq. 9-15, Table 1), allocation (eq. 16); skfuzzy as an independent oracle."""

import math

import numpy as np
import pytest
import skfuzzy

from controllers.allocation import allocate_wheel_voltages
from controllers.fica import TABLE1_GAIN, FicaParams, collision_candidate, fica_adjust, fica_inference
from controllers.fstc import FstcParams, fstc_output
from controllers.fuzzy import triangular_membership
from omnitwin.model.geometry import nearest_owner
from omnitwin.model.params import DriveLimits, ModuleGeometry
from omnitwin.sim.drive import Drive

PI = math.pi


def _skfuzzy_membership(x, sets):
    """Oracle: skfuzzy's trimf on a fine universe, read back with interp_membership."""
    universe = np.linspace(min(s[0] for s in sets) - 4, max(s[2] for s in sets) + 4, 400001)
    out = []
    for left, peak, right in sets:
        if left == peak:  # left shoulder
            mf = skfuzzy.trapmf(universe, [universe[0], universe[0], peak, right])
        elif right == peak:  # right shoulder
            mf = skfuzzy.trapmf(universe, [left, peak, universe[-1], universe[-1]])
        else:
            mf = skfuzzy.trimf(universe, [left, peak, right])
        out.append([skfuzzy.interp_membership(universe, mf, v) for v in x])
    return np.array(out).T


def test_membership_matches_skfuzzy_on_random_inputs():
    params = FstcParams()
    x = np.random.default_rng(0).uniform(-1.0, 1.0, 300)
    # tolerance: linear interpolation on a 1e-5 grid of piecewise-linear functions is exact up to rounding
    np.testing.assert_allclose(triangular_membership(x, np.array(params.input_sets)), _skfuzzy_membership(x, params.input_sets), atol=1e-9)


def test_fstc_matches_skfuzzy_centroid_of_singletons():
    params = FstcParams()
    rng = np.random.default_rng(1)
    sigma = rng.uniform(-4.0, 4.0, 200)
    ours = fstc_output(params, sigma[:, None])[:, 0]
    normalised = np.clip(sigma / params.sigma_scale, -1, 1)
    degrees = _skfuzzy_membership(normalised, params.input_sets)
    # eq. 8 over singletons is the firing-weighted mean of the singleton values; rule k maps set k to singleton k
    singletons = np.array(params.output_singletons_v)
    expected = degrees @ singletons / degrees.sum(axis=1)
    np.testing.assert_allclose(ours, expected, atol=1e-9)


def test_fica_gain_matches_skfuzzy_rule_base():
    params = FicaParams()
    rng = np.random.default_rng(2)
    d = rng.uniform(-0.5, 2.0, 200)
    th = rng.uniform(-PI, PI, 200)
    gain, _ = fica_inference(params, d, th)
    mu_d = _skfuzzy_membership(d, params.distance_sets_m)
    mu_t = _skfuzzy_membership(th, params.angle_sets_rad)
    for k in range(len(d)):
        firing = np.array([[np.fmin(mu_d[k, i], mu_t[k, j]) for j in range(4)] for i in range(3)])
        assert gain[k] == pytest.approx(float((firing * TABLE1_GAIN).sum() / firing.sum()), abs=1e-9)


def test_fstc_outputs_zero_inside_the_z_band():
    params = FstcParams()
    e = np.linspace(-0.0499, 0.0499, 101)
    sigma = params.surface_gain_a_per_s0 * e  # e_dot = 0
    np.testing.assert_array_equal(fstc_output(params, np.stack([sigma, -sigma], axis=1)), 0.0)
    assert fstc_output(params, np.array([[3 * 0.06, 0.0]]))[0, 0] > 0  # leaves the band just outside


@pytest.mark.parametrize("e", [1.0, 1.5, 5.0, -1.0, -3.0])
def test_fstc_saturates_at_pl_nl_beyond_one_metre(e):
    params = FstcParams()
    assert fstc_output(params, np.array([[params.surface_gain_a_per_s0 * e, 0.0]]))[0, 0] == pytest.approx(10.0 * np.sign(e))


def test_fstc_is_odd_and_monotonic():
    params = FstcParams()
    s = np.linspace(-4, 4, 801)
    u = fstc_output(params, s[:, None])[:, 0]
    np.testing.assert_allclose(u, -u[::-1], atol=1e-12)
    assert np.all(np.diff(u) >= -1e-12)


# Table 1 at the peak of each set: only one rule fires, so the outputs are that cell's singletons.
D_PEAK = {"N": 0.0, "M": 0.7, "F": 2.0}
TH_PEAK = {"BN": -5 * PI / 6, "N": -PI / 6, "P": PI / 6, "BP": 5 * PI / 6}
TABLE1 = {
    ("N", "BN"): (0.05, lambda t: PI + t),
    ("N", "N"): (0.05, lambda t: PI + t),
    ("N", "P"): (0.05, lambda t: t - PI),
    ("N", "BP"): (0.05, lambda t: t - PI),
    ("M", "BN"): (1.0, lambda t: 0.0),
    ("M", "N"): (0.2, lambda t: PI / 2 + t),
    ("M", "P"): (0.2, lambda t: PI / 2 + t),
    ("M", "BP"): (1.0, lambda t: 0.0),
    ("F", "BN"): (1.0, lambda t: 0.0),
    ("F", "N"): (1.0, lambda t: 0.0),
    ("F", "P"): (1.0, lambda t: 0.0),
    ("F", "BP"): (1.0, lambda t: 0.0),
}


@pytest.mark.parametrize("cell", sorted(TABLE1))
def test_every_cell_of_table1(cell):
    gain_expected, angle = TABLE1[cell]
    theta = TH_PEAK[cell[1]]
    gain, deflection = fica_inference(FicaParams(), np.array([D_PEAK[cell[0]]]), np.array([theta]))
    assert gain[0] == pytest.approx(gain_expected, abs=1e-12)
    # angles compared as directions (pi and -pi are the same deflection)
    assert math.cos(deflection[0] - angle(theta)) == pytest.approx(1.0, abs=1e-12)


def test_near_obstacle_ahead_pushes_the_package_straight_away_from_it():
    own, ref, other = np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]]), np.array([[0.5, 0.05]])
    d_cc, th = collision_candidate(own, ref, other, np.array([0.4]))
    g, defl = fica_inference(FicaParams(), d_cc, th)
    u = fica_adjust(g, defl, np.array([[1.0, 0.0]]))
    away = (own - other) / np.linalg.norm(own - other)
    assert float(u[0] @ away[0]) / np.linalg.norm(u[0]) == pytest.approx(1.0, abs=1e-9)


def test_medium_obstacle_ahead_turns_left():
    # section V: "turns left corresponding to the positive value of theta_da"
    d_cc, th = collision_candidate(np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]]), np.array([[1.1, -0.05]]), np.array([0.4]))
    g, defl = fica_inference(FicaParams(), d_cc, th)
    assert defl[0] > 0 and g[0] < 1.0
    assert fica_adjust(g, defl, np.array([[1.0, 0.0]]))[0, 1] > 0


def test_eq15_is_a_scaled_rotation():
    rng = np.random.default_rng(3)
    g, th, u = rng.uniform(0, 1, 50), rng.uniform(-PI, PI, 50), rng.normal(size=(50, 2))
    out = fica_adjust(g, th, u)
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), g * np.linalg.norm(u, axis=1))
    np.testing.assert_allclose(
        np.arctan2(out[:, 1], out[:, 0]), np.arctan2(np.sin(np.arctan2(u[:, 1], u[:, 0]) + th), np.cos(np.arctan2(u[:, 1], u[:, 0]) + th)), atol=1e-9
    )


def test_eq9_to_12_collision_candidate():
    d_cc, th = collision_candidate(np.array([[1.0, 1.0]]), np.array([[1.0, 2.0]]), np.array([[2.0, 1.0]]), np.array([0.4]))
    assert d_cc[0] == pytest.approx(1.0 - 0.4)
    assert th[0] == pytest.approx(-PI / 2)  # obstacle at 0 rad, reference at pi/2


def test_allocation_eq16_and_nearest_owner_rule():
    d = ModuleGeometry().drive_directions_xy
    wheel_drive = np.tile(d, (2, 1))
    wheel_xy = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [5, 0]], dtype=float)
    u = np.array([[1.0, 2.0], [-3.0, 0.5]])
    sets = [np.array([0, 1, 2, 3]), np.array([3, 4])]
    centres = np.array([[1.0, 0.0], [4.0, 0.0]])
    owner = nearest_owner(sets, wheel_xy, centres, len(wheel_xy))
    v = allocate_wheel_voltages(u[None], owner[None], wheel_drive)[0]  # one member
    np.testing.assert_array_equal(owner, [0, 0, 0, 1, 1, -1])  # wheel 3 is nearer package 1's centre
    np.testing.assert_allclose(v[:3], d @ u[0])
    np.testing.assert_allclose(v[3:5], d[[0, 1]] @ u[1])
    assert v[5] == 0.0
    # allocation never limits: only the drive does (omnitwin/sim/drive.py)
    v_big = allocate_wheel_voltages(u[None] * 100, owner[None], wheel_drive)[0]
    np.testing.assert_allclose(v_big, 100 * v)
    v_clip = Drive(DriveLimits(max_voltage_v=12.0), 0.609, 0.01, len(wheel_xy)).apply(v_big)
    assert np.max(np.abs(v_clip)) == pytest.approx(12.0)
