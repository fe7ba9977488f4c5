"""Unloaded wheels outside the window, stepped with MuJoCo's own discretisation.

In the window layout the wheels without a slot carry no load, so eq. 3-4 with F = 0 is linear.
:class:`omnitwin.engines.freewheel.FreeWheels` advances them exactly (zero-order hold), but the
wheels MuJoCo integrates are not exact: under the ``discrete`` integrator a hub's fast mode
(zeta / I_W ~ 6700 /s, faster than the step) and the dcmotor current are stepped implicitly, which
differs from the exact solution by up to ~1 rad/s in the first 10 ms after a voltage change. A wheel
that enters the window then carries a state the full layout would not have (3.7 um of package pose
after 1.5 s in tests/test_twin_validation.py). So the window steps its free wheels with MuJoCo's
own one-step map instead: x_{n+1} = A x_n + b V, identified once from the compiled model (the map is
linear, so probing it with unit states gives it exactly, to round-off), and over a control step of n
physics steps (A^n, sum_k A^k b). Then window and full layout agree to round-off.
"""

from __future__ import annotations

import mujoco
import numpy as np

from omnitwin.engines.freewheel import FreeWheels
from omnitwin.model.params import ConveyorParams


def one_step_map(model: mujoco.MjModel, motor: int, axle_qpos: int, axle_dof: int, voltage_scale: float) -> tuple[np.ndarray, np.ndarray]:
    """(A (3, 3), b (3,)) of one MuJoCo physics step of a contact-free hub, state (theta [rad],
    omega [rad/s], i [A]) in the paper's variables, input the terminal voltage V [V]. Probed on a
    scratch MjData, so the caller's data is untouched; the hub must touch nothing."""
    data = mujoco.MjData(model)
    act = int(model.actuator_actadr[motor])

    def step(x: np.ndarray, v: float) -> np.ndarray:
        mujoco.mj_resetData(model, data)
        data.qpos[axle_qpos], data.qvel[axle_dof], data.act[act] = x[0], x[1], voltage_scale * x[2]
        data.ctrl[motor] = voltage_scale * v
        mujoco.mj_step(model, data)
        return np.array([data.qpos[axle_qpos], data.qvel[axle_dof], data.act[act] / voltage_scale])

    b = step(np.zeros(3), 1.0)
    a = np.column_stack([step(e, 0.0) for e in np.eye(3)])
    return a, b


class MatchedFreeWheels(FreeWheels):
    """FreeWheels whose live and dead wheels follow MuJoCo's one-step maps (module docstring).

    live, dead: (A, b) of one physics step of a driven and of an open-circuit hub; physics_dt_s [s].
    """

    def __init__(self, params: ConveyorParams, live: tuple[np.ndarray, np.ndarray], dead: tuple[np.ndarray, np.ndarray], physics_dt_s: float) -> None:
        super().__init__(params)
        self._live, self._dead, self._dt = live, dead, physics_dt_s
        self._dead_cache: dict[float, np.ndarray] = {}

    def _power(self, step_map: tuple[np.ndarray, np.ndarray], h: float) -> tuple[np.ndarray, np.ndarray]:
        a, b = step_map
        phi, gamma = np.eye(3), np.zeros(3)
        for _ in range(round(h / self._dt)):
            phi, gamma = a @ phi, a @ gamma + b
        return phi, gamma

    def discretised(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        """(Phi (3, 3), gamma (3,)) of n = h / physics_dt_s MuJoCo steps of a driven hub."""
        cached = self._cache.get(h)
        if cached is None:
            cached = self._cache[h] = self._power(self._live, h)
        return cached

    def advance(
        self, theta: np.ndarray, omega: np.ndarray, current: np.ndarray, v: np.ndarray, h: float, free: np.ndarray, dead: np.ndarray, seized: np.ndarray
    ) -> None:
        """As FreeWheels.advance, with the dead (open-circuit) wheels on MuJoCo's coasting map too."""
        dead_free = free & dead
        super().advance(theta, omega, current, v, h, free & ~dead, dead, seized)
        if np.any(dead_free):
            phi = self._dead_cache.get(h)
            if phi is None:
                phi = self._dead_cache[h] = self._power(self._dead, h)[0]
            x = phi @ np.stack([theta[dead_free], omega[dead_free], np.zeros(int(dead_free.sum()))])
            theta[dead_free], omega[dead_free] = x[0], x[1]
            current[dead_free] = 0.0
