"""Run metrics from logged time series: tracking, path, convergence, clearance, collisions."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from omnitwin.model.geometry import rectangle_clearance, rectangle_corners
from omnitwin.model.trajectory import distance_to_polyline
from omnitwin.scenario.expect import DELIVERY_TOLERANCE_M, PACKAGE_METRICS, RUN_METRICS  # noqa: F401


def convergence_time(t_s: np.ndarray, error_m: np.ndarray, tolerance_m: float) -> float | None:
    """First time after which the error stays below tolerance until the end; None if never."""
    above = np.flatnonzero(error_m >= tolerance_m)
    if len(above) == 0:
        return float(t_s[0])
    last = above[-1]
    if last == len(t_s) - 1:
        return None
    return float(t_s[last + 1])


def count_intervals(flags: np.ndarray) -> int:
    """Number of separate runs of True."""
    f = np.asarray(flags, dtype=bool)
    if f.size == 0:
        return 0
    return int(f[0]) + int(np.count_nonzero(f[1:] & ~f[:-1]))


ALL_PAIRS_MAX = 64  # up to this many pairs every pair is measured at every step (vectorised over time)
PAIR_CHUNK = 200_000  # (step, pair) rows measured at once: bounds the memory of one pass


def candidate_pairs(centres_xy: np.ndarray, radius_m: np.ndarray, n_packages: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(step, i, j) of every pair that can be the nearest at its step, from (T, N, 2) centres and
    (N,) bounding radii of N boxes, the first n_packages of them packages (the rest obstacles: an
    obstacle pair is never measured). A pair's clearance is at least its centre distance less both
    radii, and the nearest one is at most the smallest centre distance U of a package to any box
    (two boxes are never further apart than their centres), so a pair whose lower bound exceeds
    U cannot be the minimum. Up to ALL_PAIRS_MAX pairs, all are kept; beyond, a k-d tree per step
    finds those within U + 2 max radius: O(N log N) per step instead of O(N^2)."""
    t_count, n_boxes = centres_xy.shape[:2]
    i, j = np.triu_indices(n_boxes, 1)
    keep = i < n_packages
    i, j = i[keep], j[keep]
    if len(i) <= ALL_PAIRS_MAX:
        return np.repeat(np.arange(t_count), len(i)), np.tile(i, t_count), np.tile(j, t_count)
    out: list[np.ndarray] = []
    slack = 2.0 * float(radius_m.max())
    for t in range(t_count):
        pts = centres_xy[t]
        if not np.all(np.isfinite(pts)):  # no tree over NaN: every pair at this step
            out.append(np.column_stack([np.full(len(i), t), i, j]))
            continue
        tree = cKDTree(pts)
        nearest = tree.query(pts[:n_packages], k=2)[0][:, 1].min()
        pairs = tree.query_pairs(nearest + slack + 1e-9 * (1.0 + nearest), output_type="ndarray")
        if not len(pairs):
            continue
        a, b = np.sort(pairs, axis=1).T
        lower = np.hypot(*(pts[a] - pts[b]).T) - radius_m[a] - radius_m[b]
        near = (a < n_packages) & (lower <= nearest + 1e-9 * (1.0 + nearest))
        out.append(np.column_stack([np.full(int(near.sum()), t), a[near], b[near]]))
    rows = np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)
    return rows[:, 0], rows[:, 1], rows[:, 2]


def clearance_series(poses: np.ndarray, sizes: np.ndarray, obstacle_poses: np.ndarray, obstacle_sizes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """poses (T, n, 3), sizes (n, 2), obstacle poses (m, 3) and sizes (m, 2). Returns the smallest
    clearance [m] over every package pair and package-obstacle pair (T,), and whether any pair
    overlaps (T,). Exact: only pairs that cannot be the nearest are skipped (candidate_pairs), and
    each measured pair's value is the one rectangle_clearance gives it."""
    t_count, n = poses.shape[:2]
    m = len(obstacle_poses)
    min_clear = np.full(t_count, np.inf)
    if n == 0 or n + m < 2 or t_count == 0:
        return min_clear, np.zeros(t_count, dtype=bool)
    corners = np.stack([rectangle_corners(poses[:, k], sizes[k]) for k in range(n)], axis=1)  # (T, n, 4, 2)
    fixed = np.stack([rectangle_corners(obstacle_poses[k], obstacle_sizes[k]) for k in range(m)]) if m else np.zeros((0, 4, 2))
    centres = np.concatenate([poses[:, :, :2], np.broadcast_to(obstacle_poses[:, :2], (t_count, m, 2))], axis=1)
    radius = 0.5 * np.hypot(*np.concatenate([sizes, obstacle_sizes]).reshape(-1, 2).T)
    steps, first, second = candidate_pairs(centres, radius, n)
    for k in range(0, len(steps), PAIR_CHUNK):
        t, a, b = steps[k : k + PAIR_CHUNK], first[k : k + PAIR_CHUNK], second[k : k + PAIR_CHUNK]
        obstacle = b >= n
        other = np.empty((len(t), 4, 2))
        other[~obstacle] = corners[t[~obstacle], b[~obstacle]]
        other[obstacle] = fixed[b[obstacle] - n]
        np.minimum.at(min_clear, t, rectangle_clearance(corners[t, a], other))
    return min_clear, min_clear <= 0.0


def package_metrics(
    t_s: np.ndarray,
    true_xy: np.ndarray,
    reference_xy: np.ndarray,
    path_polyline: np.ndarray | None,
    tolerance_m: float,
    settle_time_s: float,
) -> dict[str, float | None]:
    """Tracking metrics of one package from (T,) times and (T, 2) positions."""
    if path_polyline is None:
        return {k: None for k in PACKAGE_METRICS[:8]}
    error = np.linalg.norm(reference_xy - true_xy, axis=1)
    path_error = distance_to_polyline(true_xy, path_polyline)
    conv = convergence_time(t_s, error, tolerance_m)
    after = t_s >= (conv if conv is not None else math.inf)
    settled = t_s >= settle_time_s
    return {
        "convergence_time_s": conv,
        "max_error_after_convergence_m": float(error[after].max()) if np.any(after) else None,
        "rms_error_m": float(np.sqrt(np.mean(error**2))),
        "rms_error_after_settle_m": float(np.sqrt(np.mean(error[settled] ** 2))) if np.any(settled) else None,
        "final_error_m": float(error[-1]),
        "path_rms_error_m": float(np.sqrt(np.mean(path_error**2))),
        "final_path_error_m": float(path_error[-1]),
        "max_path_error_after_settle_m": float(path_error[settled].max()) if np.any(settled) else None,
    }


# Issue 17: per package, for every controller (registered in scenario/expect.py's PACKAGE_METRICS
# by the owner of that file). Yaw error is the true yaw against the package's yaw target: the
# start yaw ("hold", and every fstc / pid / none package), a fixed angle, or the path tangent at
# the tracked reference point ("tangent", modulo pi: a box is symmetric). delivered: final path
# error <= DELIVERY_TOLERANCE_M. path_length_ratio: travelled / planned path length.
# contact_loss_fraction (twin only): control steps with no roller contact after the first
# CONTACT_GRACE_S of the run.
YAW_AND_DELIVERY_METRICS = (
    "yaw_error_rms_deg",
    "yaw_error_max_deg",
    "yaw_error_p95_deg",
    "delivered",
    "path_length_ratio",
    "contact_loss_fraction",
)
CONTACT_GRACE_S = 1.0


def _wrap(a: np.ndarray, period: float = 2.0 * math.pi) -> np.ndarray:
    return (a + 0.5 * period) % period - 0.5 * period


def tangent_yaw_rad(reference_xy: np.ndarray, polyline: np.ndarray, chunk: int = 4096) -> np.ndarray:
    """(T,) heading of the path's tangent at the polyline point nearest each reference point."""
    seg = np.diff(polyline, axis=0)
    heading = np.arctan2(seg[:, 1], seg[:, 0])
    mids = 0.5 * (polyline[1:] + polyline[:-1])
    out = np.empty(len(reference_xy))
    for k in range(0, len(reference_xy), chunk):
        d = np.sum((reference_xy[k : k + chunk, None, :] - mids[None]) ** 2, axis=2)
        out[k : k + chunk] = heading[np.argmin(d, axis=1)]
    return out


def yaw_error_deg(true_yaw_rad: np.ndarray, target: str | float, reference_xy: np.ndarray, polyline: np.ndarray | None) -> np.ndarray:
    """(T,) |yaw - target| [deg] for a yaw target "hold", "tangent" or an angle [rad]."""
    if target == "tangent" and polyline is not None:
        err = _wrap(true_yaw_rad - tangent_yaw_rad(reference_xy, polyline), math.pi)
    else:
        goal = true_yaw_rad[0] if isinstance(target, str) else float(target)
        err = _wrap(true_yaw_rad - goal)
    return np.degrees(np.abs(err))


def yaw_and_delivery_metrics(
    t_s: np.ndarray,
    true_xyyaw: np.ndarray,
    reference_xy: np.ndarray,
    yaw_target: str | float,
    polyline: np.ndarray | None,
    final_path_error_m: float | None,
    contact_count: np.ndarray | None,
) -> dict[str, float | bool | None]:
    """The YAW_AND_DELIVERY_METRICS of one package from (T,) times, (T, 3) true poses, (T, 2)
    tracked reference points and, on the twin, (T,) roller contact counts. yaw_target: the
    package's own for a pose package, "hold" for every other controller."""
    out: dict[str, float | bool | None] = dict.fromkeys(YAW_AND_DELIVERY_METRICS)
    if len(t_s) == 0:
        return out
    err = yaw_error_deg(np.unwrap(true_xyyaw[:, 2]), yaw_target, reference_xy, polyline)
    out["yaw_error_rms_deg"] = float(np.sqrt(np.mean(err**2)))
    out["yaw_error_max_deg"] = float(err.max())
    out["yaw_error_p95_deg"] = float(np.percentile(err, 95))
    if polyline is not None and final_path_error_m is not None:
        out["delivered"] = bool(final_path_error_m <= DELIVERY_TOLERANCE_M)
        planned = float(np.sum(np.hypot(*np.diff(polyline, axis=0).T)))
        travelled = float(np.sum(np.hypot(*np.diff(true_xyyaw[:, :2], axis=0).T)))
        out["path_length_ratio"] = travelled / planned if planned > 0 else None
    if contact_count is not None:
        late = t_s >= t_s[0] + CONTACT_GRACE_S
        out["contact_loss_fraction"] = float(np.mean(contact_count[late] == 0)) if np.any(late) else 0.0
    return out


def wheel_agreement(floor, true_xyyaw: np.ndarray, size_xy: np.ndarray, wheel_ids: np.ndarray) -> list[float | None]:
    """Per package: do the wheels the controller drives for it match the wheels actually under it?

    true_xyyaw (T, n, 3) true poses; size_xy (n, 2) footprints; wheel_ids (T, n, slots) the wheels
    the controller drove for each package at each control step (-1: unused slot). The wheels under
    a package are those whose contact point lies in its true footprint (Floor.wheels_under on the
    true pose, on both engines). The agreement is pooled over the run: sum over steps of
    |driven & under| / sum of |driven | under| (1: every driven wheel is under the package and every
    wheel under it is driven). None for a package with neither in the whole run (a parked slot).
    Allocation errors lower it: a wheel under two measured footprints handed to the wrong package,
    a footprint measured late (latency) or offset (noise), ownership computed from stale poses.
    """
    steps, n = true_xyyaw.shape[:2]
    if steps == 0 or n == 0:
        return [None] * n
    n_wheels = int(floor.n_wheels)
    under = floor.wheels_under(true_xyyaw.reshape(-1, 3), np.tile(np.asarray(size_xy, dtype=float).reshape(n, 2), (steps, 1)))
    rows_under = np.repeat(np.arange(steps * n), [len(u) for u in under])
    keys_under = rows_under * n_wheels + (np.concatenate(under) if under else np.empty(0, dtype=np.int64))
    ids = wheel_ids.reshape(steps * n, -1).astype(np.int64)
    rows_driven, slot = np.nonzero(ids >= 0)
    keys_driven = rows_driven * n_wheels + ids[rows_driven, slot]
    common = np.isin(keys_driven, keys_under)
    package = np.arange(steps * n) % n
    inter = np.bincount(package[rows_driven[common]], minlength=n)
    driven = np.bincount(package[rows_driven], minlength=n)
    total_under = np.bincount(package[rows_under], minlength=n)
    union = driven + total_under - inter
    return [float(inter[i] / union[i]) if union[i] > 0 else None for i in range(n)]


def contested_wheel_agreement(floor, true_xyyaw: np.ndarray, measured_xyyaw: np.ndarray, size_xy: np.ndarray, wheel_ids: np.ndarray) -> float | None:
    """Of the wheel-steps where a wheel lay under two or more *measured* footprints (the ownership
    rule decided who drives it) and under exactly one *true* footprint, the fraction driven for that
    package. None when the run has no such wheel-step. The allocation's ownership rule in one
    number: wheel_agreement pools it with every uncontested wheel, where it cannot matter."""
    steps, n = true_xyyaw.shape[:2]
    if steps == 0 or n < 2:
        return None
    size = np.tile(np.asarray(size_xy, dtype=float).reshape(n, 2), (steps, 1))
    n_wheels = int(floor.n_wheels)

    def membership(poses: np.ndarray) -> np.ndarray:
        """(steps * n_wheels,) bit mask of the packages over each (step, wheel); packages < 63."""
        sets = floor.wheels_under(poses.reshape(-1, 3), size)
        rows = np.repeat(np.arange(steps * n), [len(s) for s in sets])
        keys = (rows // n) * n_wheels + (np.concatenate(sets) if sets else np.empty(0, dtype=np.int64))
        mask = np.zeros(steps * n_wheels, dtype=np.int64)
        np.bitwise_or.at(mask, keys, np.left_shift(1, rows % n))
        return mask

    measured, true = membership(measured_xyyaw), membership(true_xyyaw)
    popcount = np.vectorize(lambda v: bin(int(v)).count("1"))
    contested = np.flatnonzero(measured & (measured - 1))  # two or more bits
    if contested.size == 0:
        return None
    contested = contested[popcount(true[contested]) == 1] if contested.size else contested
    if contested.size == 0:
        return None
    ids = wheel_ids.reshape(steps, n, -1).astype(np.int64)
    step, package, slot = np.nonzero(ids >= 0)
    driver = np.full(steps * n_wheels, -1, dtype=np.int64)
    driver[step * n_wheels + ids[step, package, slot]] = package
    right = np.left_shift(1, np.maximum(driver[contested], 0)) == true[contested]
    return float(np.mean(right & (driver[contested] >= 0)))
