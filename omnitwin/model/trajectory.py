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
