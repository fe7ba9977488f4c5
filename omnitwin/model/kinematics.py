"""Planar rigid-body kinematics of a box on omni-wheels: the one no-slip estimator of the project.

A wheel k at floor position p_k with drive direction d_k and rim speed r_W omega_k rolls without
slip on a box moving with planar twist (v, w_z) about its centre c when

    d_k . (v + w_z x (p_k - c)) = r_W omega_k.

Over every wheel under the footprint this is a linear least-squares problem in (v_x, v_y, w_z).
Its solution is the motion the rims imply; the box's measured velocity minus it is the slip.
Both engines' diagnostics and the comparison use this function, so both sides of a comparison
estimate slip by the same rule.
"""

from __future__ import annotations

import numpy as np


def no_slip_twist(wheel_xy: np.ndarray, wheel_drive_xy: np.ndarray, centre_xy: np.ndarray, rim_speed_m_per_s: np.ndarray) -> np.ndarray:
    """(3,) least-squares twist (v_x [m/s], v_y [m/s], w_z [rad/s]) that the rims imply.

    wheel_xy, wheel_drive_xy: (k, 2) positions [m] and unit drive directions of the wheels under
    the box; centre_xy: (2,) box centre [m]; rim_speed_m_per_s: (k,) r_W omega_k. With fewer
    than three independent rows numpy's minimum-norm solution is returned.
    """
    rel = wheel_xy - centre_xy
    # d_k . (v + w_z x rel) = r_W omega_k  ->  rows [d_x, d_y, d . (-rel_y, rel_x)]
    rows = np.column_stack([wheel_drive_xy, wheel_drive_xy[:, 0] * -rel[:, 1] + wheel_drive_xy[:, 1] * rel[:, 0]])
    return np.linalg.lstsq(rows, rim_speed_m_per_s, rcond=None)[0]
