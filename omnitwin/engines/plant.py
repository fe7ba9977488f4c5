"""The interface every engine's plant offers the run loop, and the bodies it simulates.

The run loop (omnitwin/sim/runner.py) owns time, sensing, the controllers and recording; a plant only
integrates physics. Both the ideal engine and the MuJoCo twin implement :class:`Plant`, so the
same controller objects drive both through the same calls.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from omnitwin.model.geometry import BoxBody  # noqa: F401  (re-exported: the bodies a plant simulates)

# A step duration may differ from a whole number of physics steps by this much, relative.
STEP_REL_TOL = 1e-9


def whole_steps(duration_s: float, step_s: float) -> int:
    """How many steps of step_s [s] make duration_s [s]; ValueError unless a positive whole number
    (within ``STEP_REL_TOL`` of duration_s)."""
    n = round(duration_s / step_s) if math.isfinite(duration_s) else 0
    if n < 1 or abs(n * step_s - duration_s) > STEP_REL_TOL * duration_s:
        raise ValueError(f"duration_s {duration_s!r} must be a positive whole number of physics steps of {step_s!r} s")
    return int(n)


class Plant(Protocol):
    """Physics of the floor and its packages. Arrays are over packages (n) or floor wheels (n_wheels)."""

    @property
    def time_s(self) -> float: ...

    def step(self, wheel_voltages_v: np.ndarray, duration_s: float) -> None:
        """Hold the (n_wheels,) terminal voltages [V] for duration_s [s] and integrate.

        duration_s must be a whole number of the engine's physics steps (:func:`whole_steps`),
        else ValueError. The voltages are applied as given: limits are the drive's job.
        """

    def place_package(self, i: int, xyyaw: tuple[float, float, float]) -> None:
        """Put package i at rest at a planar pose (feeding it on, or parking it off the floor)."""

    def package_poses(self) -> np.ndarray:
        """(n, 3) true planar poses x [m], y [m], yaw [rad]."""

    def package_velocities(self) -> np.ndarray:
        """(n, 2) true planar velocities [m/s]: for metrics only, never for controllers."""

    def wheel_speeds_rad_s(self) -> np.ndarray:
        """(n_wheels,) wheel angular speeds [rad/s], positive drives along d_j."""

    def wheel_currents_a(self) -> np.ndarray:
        """(n_wheels,) armature currents [A]."""

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Engine-specific signals for recording and metrics (may be empty)."""

    def warning_count(self) -> int:
        """Numerical warnings since construction (0 for an engine that has none)."""

    def warning_message(self) -> str | None:
        """None, or one line saying which warnings fired (the run loop stops on it)."""

    def close(self) -> None:
        """Release the engine's resources; the plant is not used afterwards."""
