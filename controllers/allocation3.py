"""Three-degree-of-freedom allocation: planar twist (vx, vy, omega) <-> wheel rim speeds.

A wheel at offset r = (rx, ry) from the package centre with unit drive direction d contributes
the rim speed u = d . (v + omega x r) = dx vx + dy vy + omega (rx dy - ry dx). Stacking the
wheels under a footprint gives u = G q with G (n_w, 3) and q = (vx, vy, omega).

* Forward (command -> wheels): u = G q, exact.
* Inverse (wheels -> command): least squares q = pinv(G) u; exact when G has rank 3 (three or
  more wheels with at least two drive directions and lever arms that are not all parallel).
* Forces: the contact force of wheel k acts along d_k at r_k, so the wrench on the package is
  (Fx, Fy, Mz) = G^T f. The least-norm forces for a wrench are f = pinv(G^T) w.

These are the one-package forms; the pose controller runs them for every package at once
(controllers/pose_drive.py), and a test checks the two against each other.

Pure numpy; no MuJoCo, no omnitwin.
"""

from __future__ import annotations

import numpy as np


def twist_matrix(wheel_xy: np.ndarray, drive_xy: np.ndarray, centre_xy: np.ndarray) -> np.ndarray:
    """(n_w, 3) G for wheels at (n_w, 2) positions with (n_w, 2) unit drive directions."""
    r = np.asarray(wheel_xy, dtype=float) - np.asarray(centre_xy, dtype=float)
    d = np.asarray(drive_xy, dtype=float)
    return np.column_stack([d[:, 0], d[:, 1], r[:, 0] * d[:, 1] - r[:, 1] * d[:, 0]])


def rim_speeds(g: np.ndarray, twist: np.ndarray) -> np.ndarray:
    """(n_w,) rim speeds [m/s] of twist (vx [m/s], vy [m/s], omega [rad/s])."""
    return g @ np.asarray(twist, dtype=float)


def twist_from_rim_speeds(g: np.ndarray, rim_speed_m_per_s: np.ndarray) -> np.ndarray:
    """Least-squares (vx, vy, omega) from (n_w,) rim speeds."""
    return np.linalg.lstsq(g, np.asarray(rim_speed_m_per_s, dtype=float), rcond=None)[0]


def full_rank(g: np.ndarray, tol: float = 1e-9) -> bool:
    """True when the wheels determine all three degrees of freedom."""
    return g.shape[0] >= 3 and np.linalg.matrix_rank(g, tol) == 3


def force_map(g: np.ndarray) -> np.ndarray:
    """(n_w, 3) pinv(G^T): a wrench (Fx, Fy, Mz) -> the least-norm contact forces [N] along the
    drive directions. One pseudo-inverse serves every wrench of the same wheels."""
    if g.shape[0] == 0:
        return np.zeros((0, 3))
    return np.linalg.pinv(g.T)


def wheel_forces(g: np.ndarray, wrench: np.ndarray) -> np.ndarray:
    """(n_w,) least-norm contact forces [N] along the drive directions for wrench (Fx, Fy, Mz)."""
    return force_map(g) @ np.asarray(wrench, dtype=float)
