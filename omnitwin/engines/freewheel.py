"""Unloaded wheels (eq. 3-4 with no rim force): linear, so advanced exactly by zero-order hold.

Both engines use this module: the ideal engine for every wheel under no package, the MuJoCo twin
for the wheels outside its window. A voltage held over a step makes x' = A x + B u exact to
discretise with one matrix exponential.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

from omnitwin.model.params import ConveyorParams


def zero_order_hold(a: np.ndarray, b: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretisation of x' = A x + B u with u held for h [s]: (Phi (n, n), Gamma (n, m))."""
    n, m = b.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n] = a
    block[:n, n:] = b
    e = expm(block * h)
    return e[:n, :n], e[:n, n:]


def free_wheel_system(params: ConveyorParams, *, with_angle: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of one unloaded wheel, input the terminal voltage V [V].

    State (omega [rad/s], i [A]), or (theta [rad], omega, i) with ``with_angle``.
    """
    m, w = params.motor, params.wheel
    if not with_angle:
        a = np.array(
            [
                [-w.axle_damping_nm_s_per_rad / w.inertia_kg_m2, m.torque_constant_nm_per_a / w.inertia_kg_m2],
                [-m.back_emf_v_s_per_rad / m.inductance_h, -m.resistance_ohm / m.inductance_h],
            ]
        )
        return a, np.array([[0.0], [1.0 / m.inductance_h]])
    a = np.array(
        [
            [0.0, 1.0, 0.0],
            [0.0, -w.axle_damping_nm_s_per_rad / w.inertia_kg_m2, m.torque_constant_nm_per_a / w.inertia_kg_m2],
            [0.0, -m.back_emf_v_s_per_rad / m.inductance_h, -m.resistance_ohm / m.inductance_h],
        ]
    )
    return a, np.array([[0.0], [0.0], [1.0 / m.inductance_h]])


class FreeWheels:
    """Exact steps of unloaded wheels with state (theta, omega, i), ZOH cached per step length h [s]."""

    def __init__(self, params: ConveyorParams) -> None:
        self.params = params
        self._cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    def discretised(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        """(Phi (3, 3), gamma (3,)) of the wheel over h seconds."""
        cached = self._cache.get(h)
        if cached is None:
            phi, gamma = zero_order_hold(*free_wheel_system(self.params, with_angle=True), h)
            cached = self._cache[h] = (phi, gamma[:, 0])
        return cached

    def advance(
        self, theta: np.ndarray, omega: np.ndarray, current: np.ndarray, v: np.ndarray, h: float, free: np.ndarray, dead: np.ndarray, seized: np.ndarray
    ) -> None:
        """Advance, in place, the (n_wheels,) state of the ``free`` wheels by h [s] at voltages v [V].

        Faults: dead = open circuit (i = 0, coasts under zeta), seized = still.
        """
        dead, seized = free & dead, free & seized
        live = free & ~dead & ~seized
        phi, gamma = self.discretised(h)
        x = np.stack([theta[live], omega[live], current[live]])
        x = phi @ x + gamma[:, None] * v[live][None]
        theta[live], omega[live], current[live] = x
        if np.any(dead):
            w = self.params.wheel
            rate = w.axle_damping_nm_s_per_rad / w.inertia_kg_m2
            decay = math.exp(-h * rate)
            theta[dead] += omega[dead] * (1 - decay) / rate
            omega[dead] *= decay
            current[dead] = 0.0
        omega[seized] = 0.0
        current[seized] = 0.0
