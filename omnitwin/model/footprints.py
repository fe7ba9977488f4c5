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
        # the last query and owner pass: asked again, only the footprints (members) whose numbers
        # changed are worked out again (a noise-free run asks the controller's question and the
        # plant's on one pose; an environment's restart moves a few members)
        self._last_sets: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # (pose, half, sets)
        self._last_owning: tuple[np.ndarray, np.ndarray, int, np.ndarray] | None = None  # (sets, centres, n, owns)
        self._trig = (np.zeros(0), np.zeros(0), np.zeros(0))  # the last yaws, their cos and sin

    def wheels_under(self, pose_xyyaw: np.ndarray, size_xy: np.ndarray) -> np.ndarray:
        """(P, K) sorted wheel indices under each of P footprints, padded with n_wheels (read-only)."""
        pose = np.asarray(pose_xyyaw, dtype=float).reshape(-1, 3)
        half = 0.5 * np.asarray(size_xy, dtype=float).reshape(-1, 2)
        if len(half) != len(pose):
            raise ValueError(f"{len(pose)} poses and {len(half)} sizes")
        if len(pose) == 0:
            return np.zeros((0, 0), dtype=np.int64)
        last = self._last_sets
        changed = None if last is None or last[0].shape != pose.shape else _changed_rows((pose, last[0]), (half, last[1]))
        if last is not None and changed is not None and len(changed) <= len(pose) // 8:
            sets = _spliced(last[2], changed, self._query(pose[changed], half[changed], trig=False), self.n_wheels) if len(changed) else last[2]
        else:
            sets = self._query(pose, half)
        sets.flags.writeable = False  # the answer to the next same question too
        self._last_sets = (pose.copy(), half.copy(), sets)
        return sets

    def _query(self, pose: np.ndarray, half: np.ndarray, trig: bool = True) -> np.ndarray:
        """wheels_under's arithmetic, row by row (trig: through the cos and sin cache, else libm per row)."""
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
        c, s = self._cos_sin(yaw) if trig else (np.array([math.cos(a) for a in yaw])[:, None], np.array([math.sin(a) for a in yaw])[:, None])
        local_x = c * dx + s * dy
        local_y = -s * dx + c * dy
        inside = (np.abs(local_x) <= half[:, 0:1]) & (np.abs(local_y) <= half[:, 1:2]) & finite[:, None]
        sets = np.sort(np.where(inside, cand, self.n_wheels), axis=1)
        width = int(inside.sum(axis=1).max())
        return sets[:, :width]

    def _cos_sin(self, yaw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(P, 1) cos and sin of the yaws, libm's (as the per-package query always had), computed
        only where a yaw differs from the last full query's: packages turn seldom (never on the
        ideal engine), and P libm calls cost more than the query's arithmetic."""
        last, c, s = self._trig
        if len(last) != len(yaw):
            last, c, s = np.full(len(yaw), np.nan), np.zeros(len(yaw)), np.zeros(len(yaw))
        else:
            c, s = c.copy(), s.copy()
        for i in np.flatnonzero(yaw.view(np.int64) != last.view(np.int64)).tolist():  # bits: -0.0 is not 0.0 to sin
            c[i], s[i] = math.cos(yaw[i]), math.sin(yaw[i])
        self._trig = (yaw.copy(), c, s)
        return c[:, None], s[:, None]

    def owning(self, sets: np.ndarray, centres_xy: np.ndarray, packages_per_member: int) -> np.ndarray:
        """(P, K) true where a footprint owns that wheel of its set (:func:`omnitwin.model.geometry.owning_entries`; read-only)."""
        centres = np.asarray(centres_xy, dtype=float).reshape(-1, 2)
        n, last = packages_per_member, self._last_owning
        changed = None
        if last is not None and last[2] == n and last[0].shape == sets.shape and n > 0 and last[1].shape == centres.shape:
            members = np.unique(_changed_rows((sets, last[0]), (centres, last[1])) // n)
            changed = (members[:, None] * n + np.arange(n)).reshape(-1)  # every footprint of a changed member
        if last is not None and changed is not None and len(changed) <= len(sets) // 8:
            owns = _spliced(last[3], changed, owning_entries(sets[changed], self.wheel_xy, centres[changed], n, self.n_wheels)) if len(changed) else last[3]
        else:
            owns = owning_entries(sets, self.wheel_xy, centres, n, self.n_wheels)
        owns.flags.writeable = False
        self._last_owning = (sets.copy(), centres.copy(), n, owns)  # a copy: a caller may change its array and ask again
        return owns

    def owners(self, sets: np.ndarray, centres_xy: np.ndarray, packages_per_member: int) -> np.ndarray:
        """(B, n_wheels) index (within its member) of the package owning each wheel, -1: none
        (:func:`omnitwin.model.geometry.nearest_owners`: the nearest centre wins, the first package on a tie)."""
        return nearest_owners(sets, self.wheel_xy, centres_xy, packages_per_member, self.n_wheels)


def _changed_rows(*pairs: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """The rows where any pair's arrays (now, before; same shapes) differ in any bit."""
    same = np.ones(len(pairs[0][0]), dtype=bool)
    for now, before in pairs:
        if now.dtype.kind == "f":
            now, before = now.view(np.int64), before.view(np.int64)
        same &= (now == before).reshape(len(now), -1).all(axis=1)
    return np.flatnonzero(~same)


def _spliced(before: np.ndarray, rows: np.ndarray, new: np.ndarray, pad: int | None = None) -> np.ndarray:
    """before with its given rows replaced by new's. Owning entries (pad None): the same width.
    Wheel sets: padded with pad to the wider of the two, then trimmed to the widest row, as one
    query of all of them gives."""
    if pad is None:
        out = before.copy()
        out[rows] = new
        return out
    width = max(before.shape[1], new.shape[1])
    out = np.full((len(before), width), pad, dtype=before.dtype)
    out[:, : before.shape[1]] = before
    out[rows] = pad
    out[rows, : new.shape[1]] = new
    return out[:, : int((out < pad).sum(axis=1).max(initial=0))]
