"""Eq. 2 / 16 matrices, module geometry, floor tiling and the footprint query."""

import math

import numpy as np
import pytest

from omnitwin.model.floor import Floor
from omnitwin.model.geometry import nearest_owner
from omnitwin.model.params import PAPER, PHYSICAL, ModuleGeometry, MotorParams

S3 = math.sqrt(3) / 2


def test_drive_matrix_is_eq16_and_its_transpose_is_eq2():
    d = ModuleGeometry().drive_directions_xy
    eq16 = np.array([[-S3, 0.5], [0.0, -1.0], [S3, 0.5]])
    eq2 = np.array([[-S3, 0.0, S3], [0.5, -1.0, 0.5]])
    np.testing.assert_allclose(d, eq16, atol=1e-15)
    np.testing.assert_allclose(d.T, eq2, atol=1e-15)


def test_drive_directions_are_tangential_to_the_wheel_positions():
    g = ModuleGeometry()
    np.testing.assert_allclose(np.sum(g.drive_directions_xy * g.wheel_offsets_xy, axis=1), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(g.drive_directions_xy, axis=1), 1.0)


def test_module_dimensions_from_section_ii():
    g = ModuleGeometry()
    assert g.hex_edge_m == pytest.approx(math.sqrt(3) * 0.12)
    assert g.width_m == pytest.approx(0.36)


def test_no_load_speed_per_volt_matches_reading():
    # READING.md: 1 V gives 20.29 rad/s, rim speed 0.609 m/s
    assert PAPER.no_load_speed_rad_s_per_v() == pytest.approx(20.29, abs=0.005)
    assert PAPER.no_load_speed_rad_s_per_v() * PAPER.wheel.radius_m == pytest.approx(0.609, abs=0.0005)


def test_parameter_sets_keep_table2_motor():
    assert PAPER.motor == MotorParams() and PHYSICAL.motor == PAPER.motor
    assert PAPER.friction.package_viscous_n_s_per_m == 98.0
    assert PHYSICAL.friction.package_viscous_n_s_per_m == 0.0


@pytest.mark.parametrize("field", ["resistance_ohm", "inductance_h", "back_emf_v_s_per_rad", "torque_constant_nm_per_a"])
@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_motor_params_are_validated(field, bad):
    with pytest.raises(ValueError, match=field):
        MotorParams(**{field: bad})


def test_floor_tiling_pitch_and_count():
    floor = Floor(10.0, 10.0)
    c = floor.module_centres_xy
    d = np.linalg.norm(c[:, None] - c[None], axis=-1)
    np.fill_diagonal(d, np.inf)
    np.testing.assert_allclose(d.min(axis=1), 0.36, atol=1e-12)  # every module touches a neighbour flat to flat
    assert floor.n_wheels == 3 * floor.n_modules
    assert 850 <= floor.n_modules <= 950  # "about 880 modules" on 10 x 10 m
    assert np.all(floor.contains_xy(c))


def _brute_force_under(floor, pose, size):
    x, y, yaw = pose
    d = floor.wheel_xy - (x, y)
    c, s = math.cos(yaw), math.sin(yaw)
    lx, ly = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
    return np.flatnonzero((np.abs(lx) <= size[0] / 2) & (np.abs(ly) <= size[1] / 2))


def test_wheels_under_matches_brute_force_on_random_poses():
    floor = Floor(4.0, 3.0)
    rng = np.random.default_rng(1)
    poses = np.column_stack([rng.uniform(-0.5, 4.5, 200), rng.uniform(-0.5, 3.5, 200), rng.uniform(-np.pi, np.pi, 200)])
    sizes = np.column_stack([rng.uniform(0.2, 1.5, 200), rng.uniform(0.1, 0.6, 200)])
    for got, pose, size in zip(floor.wheels_under(poses, sizes), poses, sizes, strict=False):
        expected = _brute_force_under(floor, pose, size)
        np.testing.assert_array_equal(got, expected)  # all 200 in one vectorised query
        np.testing.assert_array_equal(floor.wheels_under_one(tuple(pose), tuple(size)), expected)  # the per-package reference
        np.testing.assert_array_equal(floor.wheels_under(pose[None], size[None])[0], expected)  # alone, with its own index


def test_a_default_package_covers_several_modules():
    floor = Floor(10.0, 10.0)
    counts = [len(w) for w in floor.wheels_under(np.array([[5.0, 5.0, a] for a in np.linspace(0, np.pi, 7)]), np.array([[0.8, 0.4]] * 7))]
    assert min(counts) >= 5 and max(counts) <= 14


def _owner_loop(wheel_sets, wheel_xy, centres_xy, n_wheels):
    """The owner rule as a loop over packages (a later package takes a wheel only when nearer)."""
    owner, best = np.full(n_wheels, -1, dtype=np.int64), np.full(n_wheels, np.inf)
    for p, idx in enumerate(wheel_sets):
        dist = np.hypot(*(wheel_xy[idx] - centres_xy[p]).T)
        take = dist < best[idx]
        owner[idx[take]], best[idx[take]] = p, dist[take]
    return owner


def test_nearest_owner_is_the_loop_rule_ties_included():
    rng = np.random.default_rng(0)
    wheel_xy = rng.uniform(0, 3, (300, 2))
    for trial in range(500):
        n = int(rng.integers(1, 6))
        sets = [np.sort(rng.choice(300, int(rng.integers(0, 40)), replace=False)) for _ in range(n)]
        centres = rng.uniform(0, 3, (n, 2))
        if trial % 3 == 0:
            centres[-1] = centres[0]  # exact ties: the first package keeps the wheel
        np.testing.assert_array_equal(nearest_owner(sets, wheel_xy, centres, 300), _owner_loop(sets, wheel_xy, centres, 300))


def test_wheels_under_edge_cases_one_query():
    floor = Floor(4.0, 3.0)
    size = np.array([[0.8, 0.4]] * 4)
    poses = np.array([[2.0, 1.5, 0.3], [np.nan, 1.0, 0.0], [np.inf, 1.0, 0.0], [1e300, 1.0, 0.0]])
    sets = floor.wheels_under(poses, size)  # pytest turns a numpy warning into a failure here
    np.testing.assert_array_equal(sets[0], _brute_force_under(floor, poses[0], size[0]))
    assert [len(s) for s in sets[1:]] == [0, 0, 0]  # a diverged pose has no wheels under it
    assert floor.wheels_under(np.zeros((0, 3)), np.zeros((0, 2))) == []
    tiny = floor.wheels_under(np.array([[2.0, 1.5, 0.0]]), np.array([[1e-3, 1e-3]]))  # no grid of millions of cells
    np.testing.assert_array_equal(tiny[0], _brute_force_under(floor, (2.0, 1.5, 0.0), (1e-3, 1e-3)))
    with pytest.raises(ValueError, match="2 poses and 1 sizes"):
        floor.wheels_under(poses[:2], size[:1])


def test_nearest_owner_ignores_non_finite_distances():
    wheel_xy = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    sets = [np.array([0, 1]), np.array([1, 2]), np.array([2])]
    centres = np.array([[np.nan, 0.0], [np.inf, 0.0], [2.0, 0.0]])
    np.testing.assert_array_equal(nearest_owner(sets, wheel_xy, centres, 3), _owner_loop(sets, wheel_xy, centres, 3))
    np.testing.assert_array_equal(nearest_owner(sets, wheel_xy, centres, 3), [-1, -1, 2])


def test_a_repeated_footprint_query_answers_as_a_fresh_one():
    # FootprintIndex keeps its last query and owner pass and works out again only the footprints
    # (members) whose numbers changed. Against a fresh index each time: the same sets, width and
    # owners, bit for bit, through moves of a few rows, a yaw sign flip (-0.0), a NaN pose, a
    # footprint that leaves the floor (the widest row gone) and moves of most rows.
    from omnitwin.model.footprints import FootprintIndex  # noqa: PLC0415

    floor = Floor(4.0, 3.0)
    rng = np.random.default_rng(3)
    members, n = 40, 2
    pose = np.column_stack([rng.uniform(0.5, 3.5, members * n), rng.uniform(0.5, 2.5, members * n), rng.uniform(-1, 1, members * n)])
    pose[1::2, :2] = pose[0::2, :2] + rng.uniform(-0.3, 0.3, (members, 2))  # each member's two boxes overlap: they contest wheels
    size = np.tile([[0.8, 0.4], [0.6, 0.4]], (members, 1))
    kept = FootprintIndex(floor, 0.5)
    widths, contested = [], 0
    for step in range(12):
        if step == 3:
            pose[5, 2] = -0.0
        elif step == 4:
            pose[7] = np.nan
        elif step == 5:
            counts = (FootprintIndex(floor, 0.5).wheels_under(pose, size) < floor.n_wheels).sum(axis=1)
            pose[counts == counts.max(), :2] = (50.0, 50.0)  # the widest rows leave: the sets get narrower
        elif step == 9:
            pose[:, :2] += rng.normal(0, 0.05, (members * n, 2))  # most rows: a full query
        else:  # the first box of three members: its partner's owned wheels change with it
            pose[2 * rng.integers(0, members, 3), :2] += rng.normal(0, 0.1, (3, 2))
        fresh = FootprintIndex(floor, 0.5)
        expected = fresh.wheels_under(pose, size)
        got = kept.wheels_under(pose, size)
        assert got.shape == expected.shape
        np.testing.assert_array_equal(got, expected)
        owns = fresh.owning(expected, pose[:, :2], n)
        np.testing.assert_array_equal(kept.owning(got, pose[:, :2], n), owns)
        assert not got.flags.writeable
        widths.append(got.shape[1])
        contested += int(((expected < floor.n_wheels) & ~owns).sum())
    assert min(widths[5:9]) < max(widths[:5]) and contested > 0  # the cases happened
    mine = kept.wheels_under(pose, size).copy()  # a caller's own array, changed in place and asked again
    kept.owning(mine, pose[:, :2], n)
    mine[0] = floor.n_wheels
    np.testing.assert_array_equal(kept.owning(mine, pose[:, :2], n), FootprintIndex(floor, 0.5).owning(mine, pose[:, :2], n))
