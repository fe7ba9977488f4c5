"""Plane geometry shared by every layer: boxes, their footprints and the wheels they own."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from omnitwin.model.trajectory import segments_distance

PARK_ORIGIN_XY = (-50.0, -50.0)  # off every floor: no wheel lies under a parked package
PARK_SPACING_M = 3.0


def parking_pose(slot: int) -> tuple[float, float, float]:
    return (PARK_ORIGIN_XY[0] - PARK_SPACING_M * slot, PARK_ORIGIN_XY[1], 0.0)


@dataclass(frozen=True)
class BoxBody:
    """A box on the floor: a package (moves) or a static obstacle (fixed to the world)."""

    name: str
    length_m: float
    width_m: float
    height_m: float
    mass_kg: float
    start_xyyaw: tuple[float, float, float]  # [m, m, rad]

    @property
    def size_xy(self) -> np.ndarray:
        return np.array([self.length_m, self.width_m])


def rectangle_corners(poses_xyyaw: np.ndarray, size_xy: np.ndarray) -> np.ndarray:
    """(..., 3) poses and (2,) size -> (..., 4, 2) corners, counter-clockwise."""
    half = 0.5 * np.asarray(size_xy, dtype=float)
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float) * half
    c, s = np.cos(poses_xyyaw[..., 2]), np.sin(poses_xyyaw[..., 2])
    x = c[..., None] * local[:, 0] - s[..., None] * local[:, 1] + poses_xyyaw[..., 0, None]
    y = s[..., None] * local[:, 0] + c[..., None] * local[:, 1] + poses_xyyaw[..., 1, None]
    return np.stack([x, y], axis=-1)


def rectangles_overlap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Separating-axis test, vectorised over leading dims: (T, 4, 2) x2 -> (T,) bool."""
    result = np.ones(a.shape[0], dtype=bool)
    for poly in (a, b):
        for i in range(2):  # rectangles: two edge directions each
            edge = poly[:, i + 1] - poly[:, i]
            axis = np.stack([-edge[:, 1], edge[:, 0]], axis=-1)
            pa = np.einsum("tkd,td->tk", a, axis)
            pb = np.einsum("tkd,td->tk", b, axis)
            separated = (pa.max(axis=1) <= pb.min(axis=1)) | (pb.max(axis=1) <= pa.min(axis=1))
            result &= ~separated
    return result


def rectangle_clearance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Boundary-to-boundary distance of two rectangles over time, 0 where they overlap: (T,)."""
    dist = np.full(a.shape[0], np.inf)
    for p_poly, q_poly in ((a, b), (b, a)):
        for k in range(4):
            p = p_poly[:, k][:, None, :]
            seg_a = q_poly
            seg_b = np.roll(q_poly, -1, axis=1)
            dist = np.minimum(dist, segments_distance(p, seg_a, seg_b).min(axis=1))
    return np.where(rectangles_overlap(a, b), 0.0, dist)


def owning_entries(sets: np.ndarray, wheel_xy: np.ndarray, centres_xy: np.ndarray, packages_per_member: int, n_wheels: int) -> np.ndarray:
    """(P, K) true where footprint p owns wheel sets[p, k]: the project's one owner rule.

    sets (P, K): the wheels under each of P = B x n footprints, padded with n_wheels; centres_xy
    (P, 2). A wheel in two sets of one member goes to the package whose centre is nearer, the first
    package on a tie (a NaN or infinite distance never owns). The floor's, the ideal engine's and
    the controllers' queries all come here (:func:`nearest_owners` is its per-wheel view)."""
    n, count = packages_per_member, len(sets)
    valid = sets < n_wheels
    if not np.any(valid):
        return valid
    wheel_xy, at = np.asarray(wheel_xy, dtype=float), np.where(valid, sets, 0)
    centres = np.asarray(centres_xy, dtype=float)
    dist = np.hypot(wheel_xy[:, 0].take(at) - centres[:, None, 0], wheel_xy[:, 1].take(at) - centres[:, None, 1])  # 1-D gathers: faster than rows
    valid &= dist < np.inf  # NaN and inf never own a wheel (the loop's "nearer than the best so far")
    if n == 1:  # one package per member: no wheel is contested
        return valid
    entry = np.flatnonzero(valid)
    package = entry // sets.shape[1]
    wheels = (package // n) * n_wheels + sets.reshape(-1)[entry]  # one key per (member, wheel)
    order = np.lexsort((package, dist.reshape(-1)[entry], wheels))  # by wheel, then nearest, then first package
    first = np.ones(len(order), dtype=bool)
    first[1:] = wheels[order][1:] != wheels[order][:-1]
    owns = np.zeros(count * sets.shape[1], dtype=bool)
    owns[entry[order][first]] = True
    return owns.reshape(sets.shape)


def owner_table(owns: np.ndarray, sets: np.ndarray, packages_per_member: int, n_wheels: int) -> np.ndarray:
    """(B, n_wheels) index (within its member) of the package each wheel belongs to (-1: none),
    from the (P, K) owning entries of the footprints' sets (:func:`owning_entries`)."""
    n, count = packages_per_member, len(sets)
    members = count // n if n else 0
    owner = np.full(members * n_wheels, -1, dtype=np.int64)
    package, k = np.nonzero(owns)
    owner[(package // n) * n_wheels + sets[package, k]] = package % n
    return owner.reshape(members, n_wheels)


def nearest_owners(sets: np.ndarray, wheel_xy: np.ndarray, centres_xy: np.ndarray, packages_per_member: int, n_wheels: int) -> np.ndarray:
    """(B, n_wheels) index (within its member) of the package each wheel belongs to (-1: none):
    :func:`owning_entries`, per wheel."""
    return owner_table(owning_entries(sets, wheel_xy, centres_xy, packages_per_member, n_wheels), sets, packages_per_member, n_wheels)


def nearest_owner(wheel_sets: list[np.ndarray], wheel_xy: np.ndarray, centres_xy: np.ndarray, n_wheels: int) -> np.ndarray:
    """(n_wheels,) :func:`nearest_owners` of one member whose wheel sets come as n index arrays."""
    if not any(len(idx) for idx in wheel_sets):
        return np.full(n_wheels, -1, dtype=np.int64)
    padded = np.full((len(wheel_sets), max(len(idx) for idx in wheel_sets)), n_wheels, dtype=np.int64)
    for p, idx in enumerate(wheel_sets):
        padded[p, : len(idx)] = idx
    return nearest_owners(padded, wheel_xy, centres_xy, len(wheel_sets), n_wheels)[0]
