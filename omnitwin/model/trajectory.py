"""Bezier trajectories of any order (eq. 17-18): B(s) = sum_k C(n,k) (1-s)^(n-k) s^k P_k, s = t / T."""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np
from scipy.spatial import cKDTree

_BINOMIALS: dict[int, tuple[np.ndarray, np.ndarray]] = {}


# Samples of a planned path. For path-error metrics the chord sag between samples must be far
# below the 0.1 m delivery tolerance and the 1 mm reporting resolution (a 13 m curve in 2,000
# samples: 6.7 mm chords, sag < 0.01 mm); for drawing, fault expansion along a path and the
# loader's on-the-floor check, 400 samples (33 mm chords) are plenty.
METRIC_POINTS = 2000
DRAW_POINTS = 400


@dataclass(frozen=True)
class BezierTrajectory:
    control_points_xy: tuple[tuple[float, float], ...]
    duration_s: float

    def __post_init__(self) -> None:
        pts = np.asarray(self.control_points_xy, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
            raise ValueError("a Bezier curve needs at least two (x, y) control points")
        if not np.all(np.isfinite(pts)):
            raise ValueError("Bezier control points must be finite")
        if not (np.isfinite(self.duration_s) and self.duration_s > 0):
            raise ValueError(f"trajectory duration must be > 0, got {self.duration_s!r}")

    @property
    def order(self) -> int:
        return len(self.control_points_xy) - 1

    def _points(self) -> np.ndarray:
        return np.asarray(self.control_points_xy, dtype=float)

    @staticmethod
    def _bernstein(n: int, s: np.ndarray) -> np.ndarray:
        k, binom = _BINOMIALS.get(n) or _BINOMIALS.setdefault(n, (np.arange(n + 1), np.array([comb(n, i) for i in range(n + 1)], dtype=float)))
        s = s[..., None]
        return binom * (1.0 - s) ** (n - k) * s**k

    def at_s(self, s: np.ndarray | float) -> np.ndarray:
        """Position(s) at curve parameter s in [0, 1]; shape (..., 2)."""
        clipped: np.ndarray = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
        return self._bernstein(self.order, clipped) @ self._points()

    def position(self, t_s: np.ndarray | float) -> np.ndarray:
        """B(t) [m]; held at the end point after the duration."""
        return self.at_s(np.asarray(t_s, dtype=float) / self.duration_s)

    def velocity(self, t_s: np.ndarray | float) -> np.ndarray:
        """dB/dt [m/s]; zero after the duration."""
        t = np.asarray(t_s, dtype=float)
        s = np.clip(t / self.duration_s, 0.0, 1.0)
        p = self._points()
        deriv_points = self.order * (p[1:] - p[:-1])
        v = self._bernstein(self.order - 1, s) @ deriv_points / self.duration_s
        return np.where((t > self.duration_s)[..., None], 0.0, v)

    def polyline(self, n: int = DRAW_POINTS) -> np.ndarray:
        """(n, 2) points along the curve, evenly spaced in the curve parameter."""
        return self.at_s(np.linspace(0.0, 1.0, n))

    def length_m(self, n: int = 20001) -> float:
        pts = self.polyline(n)
        return float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))


class Curves:
    """R reference curves evaluated together: B(t) and B'(t) at one time per curve, row by row
    (every operation elementwise along the rows, so a row's numbers do not depend on R). Rows of
    one order are one stacked evaluation; ``set(start, curves)`` replaces rows from start on."""

    def __init__(self, curves: list[BezierTrajectory]) -> None:
        self.curves = list(curves)
        self._stack()

    def set(self, start: int, curves: list[BezierTrajectory]) -> None:
        rows = range(start, start + len(curves))
        same_order = all(c.order == self.curves[r].order for r, c in zip(rows, curves, strict=True))
        for r, c in zip(rows, curves, strict=True):
            self.curves[r] = c
        if not same_order:
            self._stack()
            return
        for r, c in zip(rows, curves, strict=True):  # in place: the row keeps its group
            self.duration[r] = c.duration_s
            self.end[r] = c.control_points_xy[-1]
            self.chord[r] = np.subtract(c.control_points_xy[-1], c.control_points_xy[0])
            for _, group_rows, points, deriv in self.groups:
                at = np.flatnonzero(group_rows == r)
                if at.size:
                    points[at[0]] = c.control_points_xy
                    deriv[at[0]] = c.order * (points[at[0], 1:] - points[at[0], :-1])

    def _stack(self) -> None:
        self.duration = np.array([c.duration_s for c in self.curves], dtype=float)
        self.groups = []
        for order in sorted({c.order for c in self.curves}):
            rows = np.array([r for r, c in enumerate(self.curves) if c.order == order], dtype=np.int64)
            points = np.array([c.control_points_xy for c in (self.curves[r] for r in rows)], dtype=float)
            self.groups.append((order, rows, points, order * (points[:, 1:] - points[:, :-1])))
        self.end = np.array([c.control_points_xy[-1] for c in self.curves], dtype=float).reshape(-1, 2)
        self.chord = self.end - np.array([c.control_points_xy[0] for c in self.curves], dtype=float).reshape(-1, 2)

    @staticmethod
    def _combine(order: int, s: np.ndarray, points: np.ndarray) -> np.ndarray:
        """sum_k C(n,k) (1-s)^(n-k) s^k P_k per row, summed in k order."""
        out = np.zeros((len(s), 2))
        for k in range(order + 1):
            out += (comb(order, k) * (1.0 - s) ** (order - k) * s**k)[:, None] * points[:, k]
        return out

    def position(self, t: np.ndarray) -> np.ndarray:
        """(R, 2) B(t) [m] at (R,) times; held at the end point after the duration."""
        out = np.zeros((len(self.curves), 2))
        s = np.clip(t / self.duration, 0.0, 1.0)
        for order, rows, points, _ in self.groups:
            out[rows] = self._combine(order, s[rows], points)
        return out

    def velocity(self, t: np.ndarray) -> np.ndarray:
        """(R, 2) dB/dt [m/s]; zero after the duration."""
        out = np.zeros((len(self.curves), 2))
        s = np.clip(t / self.duration, 0.0, 1.0)
        for order, rows, _, deriv in self.groups:
            out[rows] = self._combine(order - 1, s[rows], deriv) / self.duration[rows, None]
        return np.where((t > self.duration)[:, None], 0.0, out)

    def heading(self, t: np.ndarray) -> np.ndarray:
        """(R,) the reference frame's heading: B'(t) (the end's tangent past the curve; the chord
        where that is zero)."""
        v = self.velocity(np.minimum(t, self.duration))
        v = np.where((np.hypot(v[:, 0], v[:, 1]) < 1e-9)[:, None], self.chord, v)
        return np.arctan2(v[:, 1], v[:, 0])


def distance_to_polyline(points_xy: np.ndarray, polyline_xy: np.ndarray) -> np.ndarray:
    """Shortest distance [m] from each of (n, 2) points to a (k, 2) polyline (cross-track error).

    Exact for polylines whose segments are short compared with the point's distance to the
    nearest vertex: the nearest vertex is found with a k-d tree, then the two segments that
    meet there are measured exactly. Falls back to all segments for short polylines.
    """
    p = np.atleast_2d(np.asarray(points_xy, dtype=float))
    line = np.asarray(polyline_xy, dtype=float)
    if len(line) < 64:
        return segments_distance(p[:, None, :], line[:-1][None], line[1:][None]).min(axis=1)
    _, nearest = cKDTree(line).query(p, k=4)
    best = np.full(len(p), np.inf)
    for column in nearest.T:
        for lo in (np.maximum(column - 1, 0), np.minimum(column, len(line) - 2)):
            best = np.minimum(best, segments_distance(p, line[lo], line[lo + 1]))
    return best


def segments_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance [m] from points p to segments a-b, broadcast over leading dimensions."""
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, axis=-1) / np.maximum(np.sum(ab * ab, axis=-1), 1e-18), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


# READING.md: B1's first control point was lost in extraction; (1, 1) restores the 13.387 m length.
PAPER_B1 = ((1.0, 1.0), (21 / 4, 1 / 3), (11 / 2, 5.0), (23 / 4, 29 / 3), (10.0, 9.0))
PAPER_B2 = ((9.0, 1.0), (15 / 2, 4.0), (5.0, 5.0), (5 / 2, 6.0), (1.0, 10.0))
NAMED_CURVES = {"B1": PAPER_B1, "B2": PAPER_B2}
