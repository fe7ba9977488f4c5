"""The flat-plane probe (omnitwin/engines/mujoco/flat_plane.py; finding in docs/validation.md):
the slip lift of a box on the rollers is MuJoCo's soft contact in sliding, not the rollers."""

from __future__ import annotations

import dataclasses

import pytest

from omnitwin.engines.mujoco.flat_plane import flat_plane_lift
from omnitwin.model.params import PAPER, PHYSICAL


@pytest.mark.parametrize("params", [PHYSICAL, PAPER], ids=["physical", "paper"])
def test_a_box_sliding_on_a_flat_plane_lifts_as_on_the_rollers(params):
    """At 2 m/s of slip the box's centre rises millimetres on a flat slab too (the rollers' probe:
    7.95 / 11.0 mm max); at mu = 0, or without slip, it does not rise (< 1 um: the rest sink).
    So the lift comes with friction in sliding. Bounds: a factor > 10 apart from the measured
    9.3 mm mean (both sets) and 2e-4 mm (mu = 0)."""
    sliding = flat_plane_lift(params, 2.0)
    assert sliding["lift_mean_mm"] > 1.0
    assert abs(sliding["box_speed_m_s"] - 0.2) < 0.02  # the box really is held back, the slab slides under it
    assert flat_plane_lift(params, 2.0, friction=0.0)["lift_max_mm"] < 1e-3
    assert flat_plane_lift(params, 0.0)["lift_max_mm"] < 1e-3
    assert sliding["warnings"] == 0


def test_the_low_damping_contact_set_takes_the_flat_plane_lift_away():
    """[twin] contact = "low_damping" (a direct solref, impratio 100): measured 0.17 mm max against
    16.6 mm with the default set, so at least 10x less."""
    default = flat_plane_lift(PHYSICAL, 2.0)
    low = flat_plane_lift(dataclasses.replace(PHYSICAL, contact="low_damping"), 2.0)
    assert low["lift_max_mm"] < default["lift_max_mm"] / 10
