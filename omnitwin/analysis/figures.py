"""The comparison's three figures as PNG bytes, drawn with matplotlib's Agg canvas.

``Figure`` + ``FigureCanvasAgg`` directly, not pyplot: no global figure state, no GUI backend,
safe to call from any thread. PNG metadata is fixed (no "Software" version string) so a rerun
of the same comparison writes identical bytes.
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from omnitwin.analysis.fidelity import EngineSeries
from omnitwin.model.trajectory import DRAW_POINTS
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.metrics import rectangle_corners

ENGINE_COLOURS = ("tab:blue", "tab:orange")  # run A (ideal), run B (mujoco)
PLAN_COLOUR = "0.6"
LIMIT_COLOUR = "tab:red"
OBSTACLE_COLOUR = "0.35"
DPI = 100
ROW_HEIGHT_IN = 3.0


def png_bytes(fig: Figure) -> bytes:
    """The figure as PNG bytes, without the matplotlib version in the metadata (reproducible files)."""
    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def _figure_legend(fig: Figure, axes: Any) -> None:
    """One legend above all panels (never over the data): every distinct label of the axes, in order."""
    entries: dict[str, Any] = {}
    for ax in np.ravel(axes):
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            entries.setdefault(label, handle)
    fig.legend(list(entries.values()), list(entries), loc="outside upper center", ncols=len(entries))


def _closed(corners: np.ndarray) -> np.ndarray:
    return np.vstack([corners, corners[:1]])


def figure_paths(result_a: Any, result_b: Any, labels: tuple[str, str]) -> Figure:
    """XY paths of both runs over the planned trajectories, obstacles filled, final footprints outlined."""
    s: Scenario = result_a.context.scenario
    fig = Figure(figsize=(9.0, 8.2), dpi=DPI, layout="constrained")
    ax = fig.add_subplot()
    ax.set_axisbelow(True)  # grid under the obstacles too
    for k, o in enumerate(s.obstacles):
        corners = rectangle_corners(np.asarray(o.start_xyyaw, float), np.array([o.length_m, o.width_m]))
        ax.add_patch(Polygon(corners, closed=True, facecolor=OBSTACLE_COLOUR, edgecolor="none", label="obstacle" if k == 0 else None))
    plans = [p.trajectory.polyline(DRAW_POINTS) for p in s.packages if p.trajectory is not None]
    for k, plan in enumerate(plans):
        ax.plot(plan[:, 0], plan[:, 1], "--", color=PLAN_COLOUR, lw=1.5, label="plan" if k == 0 else None)
    for result, colour, label in ((result_a, ENGINE_COLOURS[0], labels[0]), (result_b, ENGINE_COLOURS[1], labels[1])):
        for i, spec in enumerate(s.packages):
            xy = result.true_xyyaw[:, i, :2]
            if len(xy) == 0:
                continue
            ax.plot(xy[:, 0], xy[:, 1], color=colour, lw=1.5, label=label if i == 0 else None)
            ax.plot(xy[0, 0], xy[0, 1], "s", color=colour, ms=6)
            end = _closed(rectangle_corners(result.true_xyyaw[-1, i], np.array([spec.body.length_m, spec.body.width_m])))
            ax.plot(end[:, 0], end[:, 1], color=colour, lw=1.5)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set(title=f"{s.name}: xy paths", xlabel="x [m]", ylabel="y [m]")
    ax.grid(True, color="0.9")
    _figure_legend(fig, [ax])
    fig.supxlabel("squares: start; outlines: final footprint; dashed: planned path", fontsize="small")
    return fig


def figure_error(result_a: Any, result_b: Any, sa: EngineSeries, sb: EngineSeries, labels: tuple[str, str]) -> Figure:
    """|B(t) - true| against time for both runs, one panel per package, plus clearance if any."""
    s: Scenario = result_a.context.scenario
    ca, cb = np.asarray(result_a.clearance_m, float), np.asarray(result_b.clearance_m, float)
    has_clearance = bool(np.any(np.isfinite(ca)) or np.any(np.isfinite(cb)))
    rows = len(s.packages) + int(has_clearance)
    fig = Figure(figsize=(10.0, 0.5 + ROW_HEIGHT_IN * rows), dpi=DPI, layout="constrained")
    axes = fig.subplots(rows, 1, squeeze=False, sharex=True)[:, 0]
    tol = s.convergence_tolerance_m
    for i, spec in enumerate(s.packages):
        ax = axes[i]
        ax.plot(sa.t_s, sa.error_m[:, i], color=ENGINE_COLOURS[0], label=labels[0])
        ax.plot(sb.t_s, sb.error_m[:, i], color=ENGINE_COLOURS[1], label=labels[1])
        ax.axhline(tol, ls="--", lw=1, color=LIMIT_COLOUR, label=f"tolerance {tol:g} m")
        ax.set(title=f"{spec.body.name}: tracking error |b(t) - true|", ylabel="error [m]")
        ax.set_ylim(bottom=0.0)
    if has_clearance:
        ax = axes[-1]
        ax.plot(result_a.t_s, ca, color=ENGINE_COLOURS[0], label=labels[0])
        ax.plot(result_b.t_s, cb, color=ENGINE_COLOURS[1], label=labels[1])
        ax.axhline(0.0, ls="--", lw=1, color=LIMIT_COLOUR, label="collision")
        ax.set(title="min clearance between bodies (0 = collision)", ylabel="clearance [m]")
    for ax in axes:
        ax.grid(True, color="0.9")
    _figure_legend(fig, axes)
    axes[-1].set_xlabel("time [s]")
    return fig


def figure_slip(result_a: Any, sa: EngineSeries, sb: EngineSeries, labels: tuple[str, str]) -> Figure:
    """Per package: slip speed against time (left), traction demand over the friction limit (right)."""
    s: Scenario = result_a.context.scenario
    rows = len(s.packages)
    fig = Figure(figsize=(14.0, 0.5 + ROW_HEIGHT_IN * rows), dpi=DPI, layout="constrained")
    axes = fig.subplots(rows, 2, squeeze=False, sharex=True)
    for i, spec in enumerate(s.packages):
        ax = axes[i, 0]
        ax.plot(sa.t_s, sa.slip_m_per_s[:, i], color=ENGINE_COLOURS[0], label=labels[0])
        ax.plot(sb.t_s, sb.slip_m_per_s[:, i], color=ENGINE_COLOURS[1], label=labels[1])
        ax.set(title=f"{spec.body.name}: slip |v - v no-slip|", ylabel="slip [m/s]")
        ax.set_ylim(bottom=0.0)
        ra, rb = sa.traction_n[:, i] / sa.traction_limit_n[i], sb.traction_n[:, i] / sb.traction_limit_n[i]
        # the ratio spikes where a wheel set changes; clip the axis at the 99th percentile so the body shows
        finite = np.concatenate([ra[np.isfinite(ra)], rb[np.isfinite(rb)], [1.0]])
        ax = axes[i, 1]
        ax.plot(sa.t_s, ra, color=ENGINE_COLOURS[0], label=labels[0])
        ax.plot(sb.t_s, rb, color=ENGINE_COLOURS[1], label=labels[1])
        ax.axhline(1.0, ls="--", color=LIMIT_COLOUR, label="friction limit")
        ax.set(title=f"{spec.body.name}: traction demand / (mu_c m g)", ylabel="ratio [-]")
        ax.set_ylim(0.0, float(max(1.2, np.percentile(finite, 99) * 1.1)))
    for ax in axes.ravel():
        ax.grid(True, color="0.9")
    _figure_legend(fig, axes)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    return fig
