"""Avoidance against every neighbour in range: velocity-obstacle deflection plus a barrier filter.

Geometry: every box (package or obstacle) is a capsule: a segment along its long axis of length
L - W with radius W / sqrt(2). It contains the rectangle (its corners lie exactly on the rounded
ends), so capsule clearance <= true clearance: conservative by at most W (sqrt(2) - 1) / 2.

For package i and each neighbour j (package or obstacle) whose capsule clearance c_ij is below
`range_m`:

1. Deflection (velocity obstacle). With relative velocity w = v_i - v_j and centre offset
   p = x_i - x_j, the closest approach of the centres is |m|, m = p + w t*, t* = -p.w / |w|^2.
   If t* > 0 and |m| < rho_i + rho_j + margin (rho: bounding-circle radius), package i adds a
   lateral velocity along m (the side it is already passing on) of share_i (required - |m|) / t*:
   exactly what makes the predicted miss distance the required one. An exact head-on meeting
   (|m| ~ 0) passes to the right of w for both packages (the two w are opposite, so they part).
   These corrections are summed over all neighbours.
2. Barrier filter (safety). For each neighbour in range: n = unit vector from j's closest
   point to i's, and the approach speed of i along -n is limited to
   share_i g(c) + (v_j . -n), g(c) = sign(c - c_min) min(k |c - c_min|, sqrt(2 a |c - c_min|)):
   the sqrt term is the speed from which i can still stop before c_min with deceleration a, so
   the constraint can always be met within the traction limit. Below c_min it pushes apart. The
   velocity closest to the deflected one that satisfies every constraint is found by Dykstra's
   alternating projections onto the half-planes (the exact Euclidean projection onto their
   intersection when it is non-empty).

share_i = m_j / (m_i + m_j) against a controlled package (the lighter parcel gives way more;
equal masses split half-half, reciprocal like ORCA), 1 against obstacles and uncontrolled boxes.

Shared trajectories (:class:`ArcTable`): packages whose trajectories are equal form a lane; the
pose controller time-scales each follower's reference so that it stays a spacing behind its
leader along the arc, instead of chasing the same point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


@dataclass(frozen=True)
class ObstacleBoxes:
    """Static boxes every package avoids: poses (m, 3) [m, m, rad] and footprints (m, 2) [m]."""

    xyyaw: np.ndarray
    size_xy: np.ndarray

    @classmethod
    def none(cls) -> ObstacleBoxes:
        return cls(np.zeros((0, 3)), np.zeros((0, 2)))


class ArcTable:
    """Arc-length table of one trajectory (position(t), duration_s): arc(tau), tau(arc), progress of a point."""

    def __init__(self, reference, samples: int = 1500) -> None:
        self.tau = np.linspace(0.0, float(reference.duration_s), samples)
        self.xy = np.array([reference.position(t) for t in self.tau])
        self.arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(self.xy, axis=0).T))])

    def arc_at(self, tau: float) -> float:
        return float(np.interp(tau, self.tau, self.arc))

    def tau_at(self, arc: float) -> float:
        return float(np.interp(arc, self.arc, self.tau))

    def progress(self, xy: np.ndarray) -> float:
        return float(self.arc[int(np.argmin(np.sum((self.xy - xy) ** 2, axis=1)))])


def capsules(xyyaw: np.ndarray, size_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(n, 3) poses and (n, 2) sizes -> segment ends a (n, 2), b (n, 2) and radii (n,)."""
    xyyaw = np.atleast_2d(np.asarray(xyyaw, dtype=float))
    size = np.atleast_2d(np.asarray(size_xy, dtype=float))
    half_seg = 0.5 * np.maximum(size[:, 0] - size[:, 1], 0.0)
    axis = np.stack([np.cos(xyyaw[:, 2]), np.sin(xyyaw[:, 2])], axis=1)
    centre = xyyaw[:, :2]
    return centre - half_seg[:, None] * axis, centre + half_seg[:, None] * axis, size[:, 1] / math.sqrt(2.0)


class Bodies(NamedTuple):
    """Shapes of N bodies for :meth:`Avoidance.adjust`: capsule segment ends a, b (N, 2), capsule
    radii (N,) and bounding-circle radii rho (N,)."""

    a: np.ndarray
    b: np.ndarray
    radius: np.ndarray
    rho: np.ndarray


def bodies(xyyaw: np.ndarray, size_xy: np.ndarray) -> Bodies:
    """(N, 3) poses and (N, 2) sizes -> their :class:`Bodies`."""
    size_xy = np.atleast_2d(np.asarray(size_xy, dtype=float))
    return Bodies(*capsules(xyyaw, size_xy), 0.5 * np.hypot(size_xy[:, 0], size_xy[:, 1]))


def segment_closest_points(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closest points c1 on segment p1-q1 and c2 on p2-q2 (2D; Ericson, Real-Time Collision Detection 5.1.9)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e, f = float(d1 @ d1), float(d2 @ d2), float(d2 @ r)
    eps = 1e-12
    if a <= eps and e <= eps:
        return p1.copy(), p2.copy()
    if a <= eps:
        s, t = 0.0, min(max(f / e, 0.0), 1.0)
    else:
        c = float(d1 @ r)
        if e <= eps:
            t, s = 0.0, min(max(-c / a, 0.0), 1.0)
        else:
            b = float(d1 @ d2)
            denom = a * e - b * b
            s = min(max((b * f - c * e) / denom, 0.0), 1.0) if denom > eps else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t, s = 0.0, min(max(-c / a, 0.0), 1.0)
            elif t > 1.0:
                t, s = 1.0, min(max((b - c) / a, 0.0), 1.0)
    return p1 + d1 * s, p2 + d2 * t


def barrier_speed(clearance_m: float, min_clearance_m: float, gain_per_s: float, decel_m_per_s2: float) -> float:
    """g(c): allowed approach speed [m/s] (negative: required separation speed)."""
    gap = clearance_m - min_clearance_m
    mag = min(gain_per_s * abs(gap), math.sqrt(2.0 * decel_m_per_s2 * abs(gap)))
    return math.copysign(mag, gap)


def project_half_planes(v: np.ndarray, normals: list[np.ndarray], offsets: list[float], iterations: int = 50) -> np.ndarray:
    """Closest point to v with n_k . x >= -b_k for all k (Dykstra's algorithm)."""
    if not normals:
        return v
    x = v.astype(float).copy()
    corrections = [np.zeros(2) for _ in normals]
    for _ in range(iterations):
        moved = 0.0
        for k, (n, b) in enumerate(zip(normals, offsets, strict=True)):
            y = x + corrections[k]
            viol = -b - float(n @ y)
            proj = y + max(viol, 0.0) * n
            corrections[k] = y - proj
            moved = max(moved, float(np.abs(proj - x).max()))
            x = proj
        if moved < 1e-9:
            break
    return x


HEAD_ON_BAND_M = 0.02  # |lateral miss| below this is a head-on meeting: pass on the right
MIN_HORIZON_S = 0.3  # the lateral correction is spread over at least this time (no jerk at t* -> 0)


class Avoidance:
    """Per-pair memory (which side a pair passes on) and the two steps of the module doc."""

    def __init__(self, range_m: float, min_clearance_m: float, pass_margin_m: float, barrier_gain_per_s: float, decel_m_per_s2: float) -> None:
        self.range_m = range_m
        self.min_clearance_m = min_clearance_m
        self.pass_margin_m = pass_margin_m
        self.barrier_gain_per_s = barrier_gain_per_s
        self.decel_m_per_s2 = decel_m_per_s2
        self._side: dict[tuple[int, int], float] = {}

    def adjust(
        self,
        i: int,
        v_des: np.ndarray,
        xyyaw: np.ndarray,
        shapes: Bodies,
        velocity_xy: np.ndarray,
        share: np.ndarray,
        reactive: np.ndarray,
        present: np.ndarray,
        speed_cap_m_per_s: float,
    ) -> tuple[np.ndarray, int]:
        """Adjusted velocity for body i against every present body j != i in range.

        Arrays over all bodies (packages then obstacles): xyyaw (N, 3) estimated poses, shapes
        their :class:`Bodies` (:func:`bodies`, once per step for every i), velocity_xy (N, 2) current
        (planned) velocities, share (N,) i's part of the
        avoidance against j, reactive (N,) True where j avoids too, present (N,).
        Returns (velocity, number of neighbours in range)."""
        if not isinstance(shapes, Bodies):  # the sizes of an older call would unpack as four rows
            raise TypeError(f"Avoidance.adjust takes the bodies' shapes (avoidance.bodies), not {type(shapes).__name__}")
        a, b, rad, rho = shapes
        v = np.asarray(v_des, dtype=float).copy()
        deflect = np.zeros(2)
        normals: list[np.ndarray] = []
        offsets: list[float] = []
        in_range = 0
        for j in range(len(xyyaw)):
            if j == i or not present[j]:
                continue
            ci, cj = segment_closest_points(a[i], b[i], a[j], b[j])
            gap = ci - cj
            dist = float(np.hypot(*gap))
            clearance = dist - rad[i] - rad[j]
            if clearance > self.range_m:
                self._side.pop((i, j), None)
                continue
            in_range += 1
            n = gap / dist if dist > 1e-9 else np.array([1.0, 0.0])
            # 1. velocity-obstacle deflection
            w = v - velocity_xy[j]
            p = xyyaw[i, :2] - xyyaw[j, :2]
            ww = float(w @ w)
            if ww > 1e-12:
                t_star = -float(p @ w) / ww
                if t_star > 0.0:
                    miss = p + w * t_star
                    required = rho[i] + rho[j] + self.min_clearance_m + self.pass_margin_m
                    if float(np.hypot(*miss)) < required:
                        right = np.array([w[1], -w[0]]) / math.sqrt(ww)
                        side = self._side.get((i, j))
                        if side is None:  # chosen once per encounter: the side it already passes on
                            lean = float(miss @ right)
                            side = 1.0 if lean >= -HEAD_ON_BAND_M else -1.0
                            self._side[(i, j)] = side
                        lateral = side * right
                        needed = required - float(miss @ lateral)
                        deflect += share[j] * lateral * max(needed, 0.0) / max(t_star, MIN_HORIZON_S)
            # 2. barrier: n . v_i >= -b
            g = barrier_speed(clearance, self.min_clearance_m, self.barrier_gain_per_s, self.decel_m_per_s2)
            toward = float(n @ velocity_xy[j])  # > 0: j moves toward i
            if reactive[j]:  # j limits its own approach; i may follow j away from it
                b_off = share[j] * g - min(toward, 0.0)
            else:
                b_off = g - toward
            normals.append(n)
            offsets.append(b_off)
        mag = float(np.hypot(*deflect))
        if mag > speed_cap_m_per_s:
            deflect *= speed_cap_m_per_s / mag
        v = project_half_planes(v + deflect, normals, offsets)
        return v, in_range
