"""Allocation of eq. 16: the wheels under each package get V = D u_c in their module frame.

Wheels under no package get 0 V. A wheel under two measured footprints (possible only with
measurement noise, or boxes in contact) goes to the package whose measured centre is nearer.
"""

from __future__ import annotations

import numpy as np


def nearest_owner(wheel_sets: list[np.ndarray], wheel_xy: np.ndarray, centres_xy: np.ndarray, n_wheels: int) -> np.ndarray:
    """(n_wheels,) index of the package each wheel belongs to (-1: none); a wheel in two sets
    goes to the package whose centre is nearer."""
    owner = np.full(n_wheels, -1, dtype=np.int64)
    best = np.full(n_wheels, np.inf)
    for p, idx in enumerate(wheel_sets):
        if len(idx) == 0:
            continue
        dist = np.hypot(*(wheel_xy[idx] - centres_xy[p]).T)
        take = dist < best[idx]
        owner[idx[take]] = p
        best[idx[take]] = dist[take]
    return owner


def allocate_wheel_voltages(
    command_xy: np.ndarray,
    wheel_sets: list[np.ndarray],
    wheel_drive_xy: np.ndarray,
    wheel_xy: np.ndarray,
    centres_xy: np.ndarray,
    max_voltage_v: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Return (n_wheels,) voltages and (n_wheels,) owner index (-1 for none).

    command_xy (n, 2) u_c per package [V]; wheel_sets: n index arrays of the wheels under each
    measured footprint; wheel_drive_xy (n_wheels, 2) rows of D; max_voltage_v > 0 clips.
    """
    n_wheels = len(wheel_drive_xy)
    owner = nearest_owner(wheel_sets, wheel_xy, centres_xy, n_wheels)
    voltages = np.zeros(n_wheels)
    active = owner >= 0
    voltages[active] = np.sum(wheel_drive_xy[active] * command_xy[owner[active]], axis=1)
    if max_voltage_v > 0:
        np.clip(voltages, -max_voltage_v, max_voltage_v, out=voltages)
    return voltages, owner
