"""The travelled path of every package: a line strip of its recent true positions, re-sent at trail_hz."""

from __future__ import annotations

import math

import numpy as np
import rerun as rr

from omnitwin.io.recording.layout import Layout
from omnitwin.io.recording.paths import Paths, indexes

TRAIL_WINDOW_S = 60.0  # the travelled path shows the last minute (the whole path of a paper run)
TRAIL_POINTS_PER_S = 10.0  # points a second kept in a sent strip (plus the newest point)


class Trails:
    """Recorded true positions of every package and the trail rows (step, time, points so far) not yet sent.

    record_hz: rate [Hz] at which points are added (one per recorded frame).
    trail_hz: rate [Hz] of the sent strips, by simulated time.
    """

    def __init__(self, rec: rr.RecordingStream, paths: Paths, layout: Layout, record_hz: float, trail_hz: float) -> None:
        self._rec, self._paths, self._layout = rec, paths, layout
        self.record_hz, self.trail_hz = record_hz, trail_hz
        self._xy: list[list[np.ndarray]] = [[] for _ in layout.names]  # recorded true xy, per package
        self._dropped = 0  # points dropped from the front of every _xy list
        self._rows: list[tuple[int, float, int]] = []  # (step, time, recorded points so far): strips to send
        self._last_slot: int | None = None
        self._last_step: int | None = None  # step of the newest trail row
        self._last_added: tuple[int, float] = (-1, 0.0)  # step and time of the newest point

    def add(self, step: int, t_s: float, true_xy: np.ndarray, force: bool = False) -> None:
        """Add the (n, 2) true positions of a recorded frame; a trail row if a trail_hz slot begins (or force)."""
        for i, xy in enumerate(self._xy):
            xy.append(true_xy[i])
        slot = math.floor(t_s * self.trail_hz + 1e-6)
        if force or slot != self._last_slot:
            self._last_slot = slot
            self._rows.append((step, t_s, self._count()))
            self._last_step = step
        self._last_added = (step, t_s)

    def finish(self) -> None:
        """A trail row at the newest point unless it has one: the strip ends where the run ends."""
        if self._xy and self._xy[0] and self._last_step != self._last_added[0]:
            self._rows.append((*self._last_added, self._count()))
            self._last_step = self._last_added[0]

    def _count(self) -> int:
        return self._dropped + len(self._xy[0]) if self._xy else 0

    def send(self) -> None:
        # A trail row is the path of the last TRAIL_WINDOW_S up to its frame, thinned to about
        # TRAIL_POINTS_PER_S plus the newest point: a growing strip costs O(T^2) bytes, so it is
        # sent at trail_hz, and the window keeps a long run's file and memory growing linearly.
        if not self._rows:
            return
        rows, self._rows = self._rows, []
        stride = max(1, round(self.record_hz / TRAIL_POINTS_PER_S))
        window = max(1, round(TRAIL_WINDOW_S * self.record_hz))
        idx = indexes([s for s, _, _ in rows], [t for _, t, _ in rows])
        z = self._layout.bottom_z_m + 0.004
        for i, name in enumerate(self._layout.names):
            xy = np.asarray(self._xy[i]).reshape(-1, 2)
            strips = []
            for _, _, count in rows:
                keep = np.arange(max(0, count - window), count, stride)
                if count and keep[-1] != count - 1:
                    keep = np.append(keep, count - 1)
                strips.append(np.column_stack([xy[keep - self._dropped], np.full(len(keep), z)]))
            self._rec.send_columns(f"{self._paths.package(name)}/travelled", idx, rr.LineStrips3D.columns(strips=strips))
        # points older than every future window are not needed again
        drop = max(0, rows[-1][2] - window - self._dropped)
        if drop:
            for points in self._xy:
                del points[:drop]
            self._dropped += drop
