"""The buffered time series of a run: per-step columns, decimated to record_hz, sent with send_columns.

Cost: ``rr.log`` costs 40 to 100 us a call in rerun 0.41, and one control step has ~25 signals
per package, so per-step logging would cost more than the ideal engine itself. Fast signals are
therefore buffered per recorded frame and sent with ``send_columns`` (about 100 us a call
whatever the number of rows) every ``flush_every_s`` of simulated time and at the end.

Decimation is by simulated time, so it is deterministic: control step k is recorded when
``floor(t_k * record_hz)`` differs from that of the last recorded step (every step when
``record_hz`` is at least the control rate); the last step of the run is always recorded.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import rerun as rr
from scipy.spatial import cKDTree

from omnitwin.io.recording.diagnostics import Diagnostics
from omnitwin.io.recording.layout import Layout, yaw_quaternions_xyzw
from omnitwin.io.recording.paths import PATH_ERROR, WHEEL_TYPES, Paths, indexes, package_signals
from omnitwin.io.recording.trails import Trails
from omnitwin.model.trajectory import distance_to_polyline

if TYPE_CHECKING:
    from omnitwin.sim.runner import StepFrame

PATH_WINDOW = 8  # polyline segments either side of the nearest vertices, for the path error
MARKER_ABOVE_M = 0.02  # measured and reference points are drawn this far above the box


@dataclass
class Frames:
    """Recorded frames not yet sent: one list entry per recorded control step."""

    step: list[int] = field(default_factory=list)
    t_s: list[float] = field(default_factory=list)
    true_xyyaw: list[np.ndarray] = field(default_factory=list)  # (n, 3) each
    measured_xyyaw: list[np.ndarray] = field(default_factory=list)  # (n, 3)
    reference_xy: list[np.ndarray] = field(default_factory=list)  # (n, 2)
    energised_xy: list[np.ndarray] = field(default_factory=list)  # (k, 2)
    energised_owner: list[np.ndarray] = field(default_factory=list)  # (k,)
    signals: dict[str, list[np.ndarray]] = field(default_factory=dict)  # Signal.path -> (n,) per frame; no path error

    def __len__(self) -> int:
        return len(self.step)


def frame_signals(frame: StepFrame, true_xy: np.ndarray, wheel_type: np.ndarray, wheels: np.ndarray, owner: np.ndarray) -> dict[str, np.ndarray]:
    """Signal.path -> (n,) values of one frame, for every signal but the path error (computed when sent).

    true_xy: (n, 2) true centres [m]; wheels: (k,) energised wheel indices; owner: (k,) their package.
    """
    c = frame.control
    n = len(true_xy)
    error = np.array(c.error_xy, dtype=float).reshape(n, 2)
    sigma = np.array(c.sigma_xy, dtype=float).reshape(n, 2)
    command = np.array(c.command_xy, dtype=float).reshape(n, 2)
    adjusted = np.array(c.adjusted_xy, dtype=float).reshape(n, 2)
    out = {
        "error/e_x": error[:, 0],
        "error/e_y": error[:, 1],
        "error/norm": np.hypot(*(np.asarray(c.reference_xy) - true_xy).T),
        "sigma/x": sigma[:, 0],
        "sigma/y": sigma[:, 1],
        "command/u_star_x": command[:, 0],
        "command/u_star_y": command[:, 1],
        "command/u_c_x": adjusted[:, 0],
        "command/u_c_y": adjusted[:, 1],
        "fica/g_sg": np.array(c.fica_gain, dtype=float).reshape(n),
        "fica/theta_da": np.array(c.fica_deflection_rad, dtype=float).reshape(n),
    }
    # per package and wheel type: mean voltage and current of the energised wheels (0 if none)
    bins = owner * WHEEL_TYPES + wheel_type[wheels]
    count = np.maximum(np.bincount(bins, minlength=n * WHEEL_TYPES).reshape(n, WHEEL_TYPES), 1)

    def means(per_wheel: np.ndarray) -> np.ndarray:
        weights = np.asarray(per_wheel, dtype=float)[wheels]
        return np.bincount(bins, weights=weights, minlength=n * WHEEL_TYPES).reshape(n, WHEEL_TYPES) / count

    volts, commanded, amps = means(frame.applied_v), means(c.wheel_voltages_v), means(frame.wheel_currents_a)
    for j in range(WHEEL_TYPES):
        out[f"voltage/type_{j}"] = volts[:, j]
        out[f"voltage_commanded/type_{j}"] = commanded[:, j]
        out[f"current/type_{j}"] = amps[:, j]
    return out


class TimeSeries:
    """Decimates the frames of a run to record_hz, buffers them and sends them as columns.

    record_hz: rate [Hz] of the fast signals; trail_hz: rate [Hz] of the travelled path;
    flush_every_s: simulated time [s] between two sends of the buffered frames.
    """

    def __init__(self, rec: rr.RecordingStream, paths: Paths, layout: Layout, record_hz: float, trail_hz: float, flush_every_s: float) -> None:
        self._rec, self._paths, self._layout = rec, paths, layout
        self.record_hz, self.flush_every_s = record_hz, flush_every_s
        self._trees = [cKDTree(line) if line is not None else None for line in layout.polylines_xy]
        self._frames = Frames()
        self._trails = Trails(rec, paths, layout, record_hz, trail_hz)
        self._diagnostics = Diagnostics(rec, paths, layout)
        self._last_slot: int | None = None
        self._next_flush_s = flush_every_s
        self._pending: StepFrame | None = None  # last frame seen and not recorded

    def log_styles(self) -> None:
        """Static styles of the moving entities and of the signal series."""
        rec, p, suffix = self._rec, self._paths, self._paths.series_suffix
        for i, name in enumerate(self._layout.names):
            colour, base, has_path = self._layout.colour(i), p.package(name), self._layout.polylines_xy[i] is not None
            if has_path:
                rec.log(f"{base}/reference", rr.Points3D.from_fields(radii=0.05, colors=(255, 255, 255)), static=True)
            rec.log(f"{base}/box", rr.Boxes3D.from_fields(labels=name, colors=colour, fill_mode=rr.components.FillMode.MajorWireframe), static=True)
            rec.log(f"{base}/measured", rr.Points3D.from_fields(radii=0.04, colors=(0, 0, 0)), static=True)
            rec.log(f"{base}/travelled", rr.LineStrips3D.from_fields(radii=0.015, colors=colour), static=True)
            for signal in package_signals(has_path):
                rec.log(f"{p.plots(name)}/{signal.path}", rr.SeriesLines(names=f"{signal.label}{suffix}", colors=colour), static=True)

    def offer(self, frame: StepFrame) -> None:
        """A control step: recorded if it starts a new 1/record_hz slot, else kept as the pending last frame."""
        slot = math.floor(frame.t_s * self.record_hz + 1e-6)  # 1e-6: k * period is not exact in binary
        if slot == self._last_slot:
            self._pending = frame
            return
        self._last_slot = slot
        self._pending = None
        self._record(frame)
        if frame.t_s + 1e-9 >= self._next_flush_s:
            self.flush()
            self._next_flush_s = (math.floor(frame.t_s / self.flush_every_s + 1e-9) + 1) * self.flush_every_s

    def finish(self) -> None:
        """End of the run: record the last step (and its trail) if it was decimated away, send everything."""
        if self._pending is not None:
            self._record(self._pending, force_trail=True)
            self._pending = None
        else:
            self._trails.finish()
        self.flush()

    def _record(self, frame: StepFrame, force_trail: bool = False) -> None:
        frames, n = self._frames, len(self._layout.names)
        true = np.array(frame.true_xyyaw, dtype=float).reshape(n, 3)
        sets = [np.asarray(w, dtype=np.int64) for w in frame.control.wheel_sets[:n]]
        wheels = np.concatenate(sets) if sets else np.zeros(0, np.int64)
        owner = np.repeat(np.arange(len(sets)), [len(w) for w in sets])
        frames.step.append(int(frame.step))
        frames.t_s.append(float(frame.t_s))
        frames.true_xyyaw.append(true)
        frames.measured_xyyaw.append(np.array(frame.measured_xyyaw, dtype=float).reshape(n, 3))
        frames.reference_xy.append(np.array(frame.control.reference_xy, dtype=float).reshape(n, 2))
        frames.energised_xy.append(self._layout.wheel_xy[wheels])
        frames.energised_owner.append(owner)
        for key, values in frame_signals(frame, true[:, :2], self._layout.wheel_type, wheels, owner).items():
            frames.signals.setdefault(key, []).append(values)
        self._trails.add(int(frame.step), float(frame.t_s), true[:, :2], force=force_trail)
        self._diagnostics.add(frame)

    def flush(self) -> None:
        """Send every buffered frame, trail and diagnostic."""
        frames, self._frames = self._frames, Frames()
        if len(frames):
            self._send_packages(frames)
            self._send_energised(frames)
        self._trails.send()
        self._diagnostics.send()

    def _send_packages(self, frames: Frames) -> None:
        rec, p, layout = self._rec, self._paths, self._layout
        idx = indexes(frames.step, frames.t_s)
        true = np.stack(frames.true_xyyaw)  # (T, n, 3)
        meas = np.stack(frames.measured_xyyaw)
        ref = np.stack(frames.reference_xy)
        signals = {key: np.stack(values) for key, values in frames.signals.items()}  # (T, n) each
        t_count, z = len(frames), layout.bottom_z_m
        for i, name in enumerate(layout.names):
            base, h, has_path = p.package(name), layout.sizes_m[i], layout.polylines_xy[i] is not None
            centres = np.column_stack([true[:, i, :2], np.full(t_count, z + h[2] / 2)])
            boxes = rr.Boxes3D.columns(centers=centres, half_sizes=np.tile(h / 2, (t_count, 1)), quaternions=yaw_quaternions_xyzw(true[:, i, 2]))
            rec.send_columns(f"{base}/box", idx, boxes)
            marker_z = np.full(t_count, z + h[2] + MARKER_ABOVE_M)
            rec.send_columns(f"{base}/measured", idx, rr.Points3D.columns(positions=np.column_stack([meas[:, i, :2], marker_z])))
            if has_path:
                rec.send_columns(f"{base}/reference", idx, rr.Points3D.columns(positions=np.column_stack([ref[:, i], marker_z])))
            for signal in package_signals(has_path):
                values = self._path_error(i, true[:, i, :2]) if signal.path == PATH_ERROR else signals[signal.path][:, i]
                rec.send_columns(f"{p.plots(name)}/{signal.path}", idx, rr.Scalars.columns(scalars=values))

    def _send_energised(self, frames: Frames) -> None:
        lengths = np.array([len(e) for e in frames.energised_xy])
        xy = np.concatenate(frames.energised_xy) if lengths.sum() else np.zeros((0, 2))
        owner = np.concatenate(frames.energised_owner).astype(np.int64) if lengths.sum() else np.zeros(0, np.int64)
        positions = np.column_stack([xy, np.full(len(xy), self._layout.bottom_z_m + 0.004)])
        points = rr.Points3D.columns(positions=positions, colors=self._layout.colours[owner], radii=np.full(len(xy), 0.03, np.float32))
        self._rec.send_columns(self._paths.energised, indexes(frames.step, frames.t_s), points.partition(lengths))

    def _path_error(self, i: int, xy: np.ndarray) -> np.ndarray:
        """distance_to_polyline over the stretch of the path near this batch of points.

        The nearest polyline vertex of every point (KD tree) bounds the stretch, padded by
        PATH_WINDOW segments; the whole-path computation costs ~40 us a point (T x
        DRAW_POINTS segments). Equal to the whole-path result unless the path comes
        back within one path error of itself away from that stretch (tests compare the two on
        the paper scenarios).
        """
        line = self._layout.polylines_xy[i]
        tree = self._trees[i]
        assert line is not None and tree is not None
        _, nearest = tree.query(xy)
        lo = max(int(nearest.min()) - PATH_WINDOW, 0)
        hi = min(int(nearest.max()) + PATH_WINDOW + 1, len(line))
        return distance_to_polyline(xy, line[lo:hi])
