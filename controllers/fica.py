"""Fuzzy Inter-package Collision Avoidance, eq. 9-15 and Table 1 of the paper.

Inputs: d_cc = d_pp - l_cc (eq. 9, 13; l_cc = width of the other box) and the collision candidate
angle theta_cc = wrap(theta_cx - theta_bx) (eq. 10-12). Outputs: gain g_sg and deflection
theta_da, applied to the FSTC command by eq. 15.

Our choices where the text is silent (Fig. 6 is not in the text):
* d_cc sets [m]: N = 1 below 0.3, 0 at 0.7; M peaks at 0.7, feet 0.3 and 1.3; F = 1 above 1.3.
* theta_cc sets [rad]: BN = 1 below -2pi/3, 0 at -pi/6; N peaks at -pi/6 (feet -2pi/3, pi/6);
  P mirrors N; BP mirrors BN. Both families are partitions of unity.
* Rule firing strength: min of the two memberships (Mamdani AND).
* g_sg: eq. 14's weighted average. theta_da: eq. 14 averages angles arithmetically, which is
  ill-defined across +-pi: Table 1's Near cells give pi + theta_cc and theta_cc - pi, the same
  direction, but their arithmetic mean with a Medium cell's pi/2 + theta_cc points the package
  at the obstacle. We average the rules' unit vectors with the same weights (circular mean);
  it equals eq. 14 wherever the fired angles lie within pi of each other.
* Several neighbours: each package is adjusted against the neighbour (package or obstacle) with
  the smallest d_cc. Beyond the Far threshold the result is (1, 0) whatever the neighbour.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from controllers.fuzzy import triangular_membership

PI = math.pi


@dataclass(frozen=True)
class FicaParams:
    distance_sets_m: tuple[tuple[float, float, float], ...] = (
        (0.3, 0.3, 0.7),  # N (left shoulder)
        (0.3, 0.7, 1.3),  # M
        (0.7, 1.3, 1.3),  # F (right shoulder)
    )
    angle_sets_rad: tuple[tuple[float, float, float], ...] = (
        (-2 * PI / 3, -2 * PI / 3, -PI / 6),  # BN (left shoulder)
        (-2 * PI / 3, -PI / 6, PI / 6),  # N
        (-PI / 6, PI / 6, 2 * PI / 3),  # P
        (PI / 6, 2 * PI / 3, 2 * PI / 3),  # BP (right shoulder)
    )

    def __post_init__(self) -> None:
        if len(self.distance_sets_m) != 3 or len(self.angle_sets_rad) != 4:
            raise ValueError("FICA needs three distance sets (N, M, F) and four angle sets (BN, N, P, BP)")


# Table 1: rows X_dc in (N, M, F), columns X_theta_c in (BN, N, P, BP).
TABLE1_GAIN = np.array([[0.05, 0.05, 0.05, 0.05], [1.0, 0.2, 0.2, 1.0], [1.0, 1.0, 1.0, 1.0]])


def table1_deflection(theta_cc: np.ndarray) -> np.ndarray:
    """Table 1's theta_da singletons for each theta_cc: (n,) -> (n, 3, 4)."""
    t = np.asarray(theta_cc, dtype=float)[..., None]
    zero = np.zeros_like(t)
    near = np.concatenate([PI + t, PI + t, t - PI, t - PI], axis=-1)
    medium = np.concatenate([zero, PI / 2 + t, PI / 2 + t, zero], axis=-1)
    far = np.concatenate([zero, zero, zero, zero], axis=-1)
    return np.stack([near, medium, far], axis=-2)


def wrap_angle(a: np.ndarray) -> np.ndarray:
    return np.arctan2(np.sin(a), np.cos(a))


def collision_candidate(own_xy: np.ndarray, reference_xy: np.ndarray, other_xy: np.ndarray, other_width_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 9-13: (d_cc [m], theta_cc [rad]) of each package against one other body each."""
    delta = other_xy - own_xy
    d_pp = np.hypot(delta[..., 0], delta[..., 1])
    theta_cx = np.arctan2(delta[..., 1], delta[..., 0])
    to_ref = reference_xy - own_xy
    theta_bx = np.arctan2(to_ref[..., 1], to_ref[..., 0])
    return d_pp - other_width_m, wrap_angle(theta_cx - theta_bx)


def fica_inference(params: FicaParams, d_cc: np.ndarray, theta_cc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Table 1 + eq. 14: (n,) inputs -> gain g_sg (n,) and deflection theta_da [rad] (n,)."""
    mu_d = triangular_membership(d_cc, np.asarray(params.distance_sets_m))  # (n, 3)
    mu_t = triangular_membership(wrap_angle(theta_cc), np.asarray(params.angle_sets_rad))  # (n, 4)
    firing = np.minimum(mu_d[..., :, None], mu_t[..., None, :])  # (n, 3, 4)
    weight = firing.sum(axis=(-1, -2))
    weight = np.where(weight > 0, weight, 1.0)
    gain = (firing * TABLE1_GAIN).sum(axis=(-1, -2)) / weight
    angles = table1_deflection(theta_cc)
    deflection = np.arctan2((firing * np.sin(angles)).sum(axis=(-1, -2)), (firing * np.cos(angles)).sum(axis=(-1, -2)))
    return gain, deflection


def fica_adjust(gain: np.ndarray, deflection: np.ndarray, command_xy: np.ndarray) -> np.ndarray:
    """Eq. 15: u_c = g_sg R(theta_da) u*; all (n,) / (n, 2)."""
    c, s = np.cos(deflection), np.sin(deflection)
    ux, uy = command_xy[..., 0], command_xy[..., 1]
    return gain[..., None] * np.stack([c * ux - s * uy, s * ux + c * uy], axis=-1)


def nearest_neighbour_inputs(
    own_xy: np.ndarray,
    reference_xy: np.ndarray,
    others_xy: np.ndarray,
    others_width_m: np.ndarray,
    exclude_self: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each of n packages of B members, (d_cc, theta_cc, index) against the nearest of m other bodies.

    own_xy, reference_xy (B, n, 2); others_xy (B, m, 2) and others_width_m (B, m) hold every body of
    the member; with exclude_self the first n of them are the packages themselves and a package
    never counts itself. Returns (B, n) arrays; d_cc = +inf where there is no other body.
    """
    b, n, m = own_xy.shape[0], own_xy.shape[1], others_xy.shape[1]
    if m == 0 or (exclude_self and m <= 1 and n <= 1):
        return np.full((b, n), np.inf), np.zeros((b, n)), np.full((b, n), -1)
    d_cc, theta_cc = collision_candidate(own_xy[:, :, None, :], reference_xy[:, :, None, :], others_xy[:, None], others_width_m[:, None])
    if exclude_self:
        d_cc = d_cc.copy()
        d_cc[:, np.arange(n), np.arange(n)] = np.inf
    nearest = np.argmin(d_cc, axis=2)[..., None]
    return np.take_along_axis(d_cc, nearest, 2)[..., 0], np.take_along_axis(theta_cc, nearest, 2)[..., 0], nearest[..., 0]
