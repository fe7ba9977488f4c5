"""The end of a run: clearance and collision series, the collision intervals, the stop reason, the metrics."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import numpy as np
import rerun as rr

from omnitwin.io.recording.paths import Paths, indexes, log_text

if TYPE_CHECKING:
    from omnitwin.sim.runner import RunResult

COLLISION_COLOUR = (220, 30, 30)


def log_summary(rec: rr.RecordingStream, paths: Paths, result: RunResult) -> None:
    """Everything known once the run is over; run-level series hold every control step."""
    t = np.asarray(result.t_s, dtype=float)
    clearance = np.asarray(result.clearance_m, dtype=float)
    colliding = _log_clearance(rec, paths, t, clearance)
    _log_collisions(rec, paths, t, colliding, has_pairs=bool(np.any(np.isfinite(clearance))), period_s=result.context.scenario.control_period_s)
    if result.aborted:
        level = "ERROR" if result.aborted.startswith("diverged") else "WARN"
        log_text(rec, paths, max(len(t) - 1, 0), float(t[-1]) if len(t) else 0.0, f"run stopped: {result.aborted}", level)
    rec.log(f"{paths.run}/summary", rr.TextDocument(metrics_markdown(result.metrics), media_type=rr.MediaType.MARKDOWN), static=True)


def _log_clearance(rec: rr.RecordingStream, paths: Paths, t: np.ndarray, clearance: np.ndarray) -> np.ndarray:
    """The min_clearance and collision series; returns the (T,) collision flags."""
    steps = np.arange(len(t))
    finite = np.isfinite(clearance)
    suffix = paths.series_suffix
    if np.any(finite):
        rec.log(f"{paths.run}/min_clearance", rr.SeriesLines(names=f"min clearance{suffix}"), static=True)
        rec.send_columns(f"{paths.run}/min_clearance", indexes(steps[finite], t[finite]), rr.Scalars.columns(scalars=clearance[finite]))
    colliding = finite & (clearance <= 0.0)
    rec.log(f"{paths.run}/collision", rr.SeriesLines(names=f"collision{suffix}", colors=COLLISION_COLOUR), static=True)
    if len(t):
        rec.send_columns(f"{paths.run}/collision", indexes(steps, t), rr.Scalars.columns(scalars=colliding.astype(float)))
    return colliding


def _log_collisions(rec: rr.RecordingStream, paths: Paths, t: np.ndarray, colliding: np.ndarray, has_pairs: bool, period_s: float) -> None:
    """The table of collision intervals, and one log line each."""
    found = intervals(t, colliding)
    lines = [f"# Collisions ({len(found)})", ""]
    if found:
        lines += ["| from [s] | to [s] | duration [s] |", "|---:|---:|---:|"]
    for a, b in found:
        lines.append(f"| {a:.3f} | {b:.3f} | {b - a + period_s:.3f} |")
        log_text(rec, paths, int(np.searchsorted(t, a)), a, f"collision from t = {a:.3f} s to {b:.3f} s (min clearance 0)", "WARN")
    if not found:
        lines.append("none (clearance > 0 throughout)" if has_pairs else "no pairs of bodies to check")
    rec.log(f"{paths.run}/collisions", rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN), static=True)


def intervals(t_s: np.ndarray, flags: np.ndarray) -> list[tuple[float, float]]:
    """[(start, end)] of the runs of True in flags, as times of their first and last sample."""
    f = np.asarray(flags, dtype=bool)
    if f.size == 0:
        return []
    edges = np.diff(np.concatenate([[0], f.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(float(t_s[a]), float(t_s[b])) for a, b in zip(starts, ends, strict=True)]


def metrics_markdown(metrics: dict[str, Any]) -> str:
    """The run metrics as Markdown: a table of the run-level values, one of the packages, then JSON."""
    run = {k: v for k, v in metrics.items() if k != "packages"}
    lines = ["# Metrics", "", "| metric | value |", "|---|---|"]
    lines += [f"| {k} | {_fmt(v)} |" for k, v in run.items()]
    packages = metrics.get("packages") or []
    if packages:
        keys = [k for k in packages[0] if k != "name"]
        lines += ["", "| package | " + " | ".join(keys) + " |", "|---" * (len(keys) + 1) + "|"]
        lines += [f"| {p.get('name')} | " + " | ".join(_fmt(p.get(k)) for k in keys) + " |" for p in packages]
    lines += ["", "```json", json.dumps(metrics, indent=1, default=_json_default), "```"]
    return "\n".join(lines)


def _fmt(v: Any) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    return str(obj)
