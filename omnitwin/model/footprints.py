"""Footprint queries for many packages at once: which wheels lie under each, and who owns them.

The footprint index of a floor: ``Floor.wheels_under`` answers through it (one vectorised query
for all packages), and the batched ideal engine and controller use it directly. Wheel sets come as one padded (P, K) array of sorted
wheel indices (padding = ``n_wheels``, which sorts last) instead of P arrays. The arithmetic per
package is the floor's, element for element (same subtractions, products and comparisons), so the
sets and owners are identical to the single-package queries; only the candidate search differs:
a grid of cells at least one footprint circle across, so every circle meets at most 2 x 2 cells.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from omnitwin.model.geometry import nearest_owners, owning_entries

if TYPE_CHECKING:  # Floor builds its own index: a runtime import would be a cycle
    from omnitwin.model.floor import Floor

FAR_M = 1e30  # coordinates of the padding wheel: outside every footprint
_QUAD_DI = np.array([0, 1, 0, 1], dtype=np.int64)
_QUAD_DJ = np.array([0, 0, 1, 1], dtype=np.int64)
MIN_CELL_M = 0.5  # tiny boxes must not make a grid of millions of cells (each holds a few modules then)


class FootprintIndex:
    """Padded wheel sets of P footprints on one floor (packages of at most ``max_half_diagonal_m``)."""

    def __init__(self, floor: Floor, max_half_diagonal_m: float) -> None:
        self.n_wheels, self.max_half_diagonal_m = floor.n_wheels, max_half_diagonal_m
        self.wheel_xy = np.concatenate([floor.wheel_xy, [[FAR_M, FAR_M]]])
        self._wheel_x, self._wheel_y = self.wheel_xy[:, 0].copy(), self.wheel_xy[:, 1].copy()  # 1-D gathers: 5x faster than rows of (n, 2)
        cell = max(2.0 * max_half_diagonal_m + 1e-6, MIN_CELL_M)  # >= one footprint circle across
        origin = floor.wheel_xy.min(axis=0) - cell  # one empty cell on every side
        ij = np.floor((floor.wheel_xy - origin) / cell).astype(np.int64)
        shape = ij.max(axis=0) + 2
        flat = ij[:, 0] * shape[1] + ij[:, 1]
        counts = np.bincount(flat, minlength=int(shape[0] * shape[1]))
        cells = np.full((len(counts), int(counts.max())), self.n_wheels, dtype=np.int64)
        order = np.argsort(flat, kind="stable")
        rank = np.arange(len(order)) - np.repeat(np.cumsum(counts) - counts, counts)
        cells[flat[order], rank] = order
        self._cells, self._cell, self._origin, self._shape = cells, cell, origin, shape

    def wheels_under(self, pose_xyyaw: np.ndarray, size_xy: np.ndarray) -> np.ndarray:
        """(P, K) sorted wheel indices under each of P footprints, padded with n_wheels."""
        pose = np.asarray(pose_xyyaw, dtype=float).reshape(-1, 3)
        half = 0.5 * np.asarray(size_xy, dtype=float).reshape(-1, 2)
        if len(half) != len(pose):
            raise ValueError(f"{len(pose)} poses and {len(half)} sizes")
        if len(pose) == 0:
            return np.zeros((0, 0), dtype=np.int64)
        radius = np.hypot(half[:, 0], half[:, 1])
        # a pose that is not finite, or beyond any floor, has no wheels under it: it searches cell 0
        # and its inside test is masked off (no cast or inf arithmetic warns)
        finite = np.all(np.isfinite(pose), axis=1) & np.all(np.abs(pose[:, :2]) < FAR_M, axis=1)
        xy = np.where(finite[:, None], pose[:, :2], 0.0)
        low = np.floor((xy - radius[:, None] - self._origin) / self._cell).astype(np.int64)
        i0 = np.minimum(np.maximum(low[:, 0:1], 0), self._shape[0] - 2)  # (P, 1)
        j0 = np.minimum(np.maximum(low[:, 1:2], 0), self._shape[1] - 2)
        ny = int(self._shape[1])
        quad = (i0 + _QUAD_DI) * ny + j0 + _QUAD_DJ  # the cells (i0, j0), (i0+1, j0), (i0, j0+1), (i0+1, j0+1)
        cand = self._cells[quad].reshape(len(pose), -1)
        dx, dy = self._wheel_x.take(cand) - xy[:, 0:1], self._wheel_y.take(cand) - xy[:, 1:2]
        yaw = np.where(finite, pose[:, 2], 0.0)
        c = np.array([math.cos(a) for a in yaw])[:, None]  # libm's, as the per-package query always had
        s = np.array([math.sin(a) for a in yaw])[:, None]
        local_x = c * dx + s * dy
        local_y = -s * dx + c * dy
        inside = (np.abs(local_x) <= half[:, 0:1]) & (np.abs(local_y) <= half[:, 1:2]) & finite[:, None]
        sets = np.sort(np.where(inside, cand, self.n_wheels), axis=1)
        width = int(inside.sum(axis=1).max())
        return sets[:, :width]

    def owning(self, sets: np.ndarray, centres_xy: np.ndarray, packages_per_member: int) -> np.ndarray:
        """(P, K) true where a footprint owns that wheel of its set (:func:`omnitwin.model.geometry.owning_entries`)."""
        return owning_entries(sets, self.wheel_xy, centres_xy, packages_per_member, self.n_wheels)

    def owners(self, sets: np.ndarray, centres_xy: np.ndarray, packages_per_member: int) -> np.ndarray:
        """(B, n_wheels) index (within its member) of the package owning each wheel, -1: none
        (:func:`omnitwin.model.geometry.nearest_owners`: the nearest centre wins, the first package on a tie)."""
        return nearest_owners(sets, self.wheel_xy, centres_xy, packages_per_member, self.n_wheels)
