import numpy as np
import pytest

from omnitwin.model.trajectory import PAPER_B1, PAPER_B2, BezierTrajectory, distance_to_polyline


def test_b1_endpoints_and_length():
    b1 = BezierTrajectory(PAPER_B1, 20.0)
    np.testing.assert_allclose(b1.position(0.0), [1.0, 1.0])
    np.testing.assert_allclose(b1.position(20.0), [10.0, 9.0])
    assert b1.length_m() == pytest.approx(13.387, abs=1e-3)  # READING.md
    assert b1.order == 4


def test_b2_endpoints_and_length():
    b2 = BezierTrajectory(PAPER_B2, 20.0)
    np.testing.assert_allclose(b2.position(0.0), [9.0, 1.0])
    np.testing.assert_allclose(b2.position(20.0), [1.0, 10.0])
    assert b2.length_m() == pytest.approx(12.236, abs=1e-3)


def test_power_form_matrix_of_eq17_equals_bernstein_form():
    m = np.array([[1, 0, 0, 0, 0], [-4, 4, 0, 0, 0], [6, -12, 6, 0, 0], [-4, 12, -12, 4, 0], [1, -4, 6, -4, 1]], dtype=float)
    b = BezierTrajectory(PAPER_B1, 20.0)
    for s in np.linspace(0, 1, 11):
        np.testing.assert_allclose(np.array([s**k for k in range(5)]) @ m @ np.asarray(PAPER_B1), b.at_s(s), atol=1e-12)


@pytest.mark.parametrize("order", [1, 2, 3, 5, 7])
def test_velocity_is_the_time_derivative_for_any_order(order):
    rng = np.random.default_rng(order)
    b = BezierTrajectory(tuple(map(tuple, rng.uniform(0, 10, (order + 1, 2)))), 12.0)
    t = np.linspace(0.1, 11.9, 37)
    h = 1e-5
    np.testing.assert_allclose(b.velocity(t), (b.position(t + h) - b.position(t - h)) / (2 * h), rtol=1e-6, atol=1e-8)


def test_reference_holds_at_the_end_point():
    b = BezierTrajectory(PAPER_B1, 20.0)
    np.testing.assert_allclose(b.position(25.0), [10.0, 9.0])
    np.testing.assert_allclose(b.velocity(25.0), [0.0, 0.0])


def test_distance_to_polyline():
    line = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    np.testing.assert_allclose(distance_to_polyline(np.array([[0.5, 0.3], [2.0, 0.5], [-1.0, 0.0]]), line), [0.3, 1.0, 1.0])


def test_fast_polyline_distance_equals_brute_force():
    b = BezierTrajectory(PAPER_B1, 20.0)
    line = b.polyline(2000)
    pts = np.random.default_rng(0).uniform(-1, 11, (500, 2))
    brute = np.array([np.min([_seg(p, line[i], line[i + 1]) for i in range(len(line) - 1)]) for p in pts[:60]])
    np.testing.assert_allclose(distance_to_polyline(pts[:60], line), brute, atol=1e-12)


def _seg(p, a, b):
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0, 1)
    return np.linalg.norm(p - (a + t * (b - a)))
