"""Run metrics from logged time series: tracking, path, convergence, clearance, collisions."""

from __future__ import annotations

import math

import numpy as np

from omnitwin.model.geometry import rectangle_clearance, rectangle_corners
from omnitwin.model.trajectory import distance_to_polyline
from omnitwin.scenario.expect import PACKAGE_METRICS, RUN_METRICS  # noqa: F401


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


def clearance_series(poses: np.ndarray, sizes: np.ndarray, obstacle_poses: np.ndarray, obstacle_sizes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """poses (T, n, 3). Returns min clearance over all pairs (T,), and overlap of any pair (T,)."""
    t_count, n = poses.shape[:2]
    min_clear = np.full(t_count, np.inf)
    overlap_any = np.zeros(t_count, dtype=bool)
    corners = [rectangle_corners(poses[:, i], sizes[i]) for i in range(n)]
    obstacle_corners = [np.broadcast_to(rectangle_corners(obstacle_poses[j], obstacle_sizes[j]), (t_count, 4, 2)) for j in range(len(obstacle_poses))]
    pairs = [(corners[i], corners[j]) for i in range(n) for j in range(i + 1, n)]
    pairs += [(corners[i], oc) for i in range(n) for oc in obstacle_corners]
    for a, b in pairs:
        c = rectangle_clearance(a, b)
        min_clear = np.minimum(min_clear, c)
        overlap_any |= c <= 0.0
    return min_clear, overlap_any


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
