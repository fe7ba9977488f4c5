"""The interface every engine's plant offers the run loop, and the bodies it simulates.

The run loop (omnitwin/runner.py) owns time, sensing, the controllers and recording; a plant only
integrates physics. Both the ideal engine and the MuJoCo twin implement :class:`Plant`, so the
same controller objects drive both through the same calls.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from omnitwin.model.geometry import BoxBody  # noqa: F401  (re-exported: the bodies a plant simulates)


class Plant(Protocol):
    """Physics of the floor and its packages. Arrays are over packages (n) or floor wheels (n_wheels)."""

    time_s: float

    def step(self, wheel_voltages_v: np.ndarray, duration_s: float) -> None:
        """Hold the (n_wheels,) terminal voltages for duration_s [s] and integrate."""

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
