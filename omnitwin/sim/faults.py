"""Fault expansion: the scenario's [faults] table as masks over the floor's wheels."""

from __future__ import annotations

import numpy as np

from omnitwin.engines.faults import WheelFaults
from omnitwin.model.trajectory import DRAW_POINTS, distance_to_polyline
from omnitwin.scenario.schema import Scenario


def modules_along(floor, polyline_xy: np.ndarray, half_width_m: float) -> np.ndarray:
    """Indices of the modules whose centre lies within half_width_m of a path."""

    return np.flatnonzero(distance_to_polyline(floor.module_centres_xy, polyline_xy) <= half_width_m)


def wheel_faults(scenario: Scenario) -> WheelFaults:
    """Fault masks over the floor's wheels. A dead wheel "per module along a path" is wheel
    j = module % 3 of every module whose centre lies within half the package diagonal of the path."""
    n = scenario.floor.n_wheels
    dead = np.zeros(n, dtype=bool)
    seized = np.zeros(n, dtype=bool)
    dead[list(scenario.faults.dead_wheels)] = True
    seized[list(scenario.faults.seized_wheels)] = True
    for pname in scenario.faults.dead_wheel_per_module_along:
        spec = next(p for p in scenario.packages if p.body.name == pname)
        assert spec.trajectory is not None  # the loader accepts only packages with a trajectory here
        modules = modules_along(scenario.floor, spec.trajectory.polyline(DRAW_POINTS), 0.5 * float(np.hypot(spec.body.length_m, spec.body.width_m)))
        dead[3 * modules + modules % 3] = True
    return WheelFaults(dead, seized)
