"""Engine diagnostics: every per-package number an engine reports, as time series under plots/<package>/diagnostics/."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import rerun as rr

from omnitwin.io.recording.layout import Layout
from omnitwin.io.recording.paths import Paths, indexes, log_text

if TYPE_CHECKING:
    from omnitwin.sim.runner import StepFrame

MAX_SERIES = 8  # a diagnostic of shape (n, m) is recorded as m series if m <= MAX_SERIES


class Diagnostics:
    """Buffered diagnostics of the recorded frames: key -> (steps, times [s], values (n,) or (n, m))."""

    def __init__(self, rec: rr.RecordingStream, paths: Paths, layout: Layout) -> None:
        self._rec, self._paths, self._layout = rec, paths, layout
        self._rows: dict[str, tuple[list[int], list[float], list[np.ndarray]]] = {}
        self._seen: set[str] = set()  # keys whose series are styled
        self._ignored: set[str] = set()  # keys named once in the log as not recordable

    def add(self, frame: StepFrame) -> None:
        n = len(self._layout.names)
        for key, value in (frame.diagnostics or {}).items():
            arr = np.asarray(value)
            if 1 <= arr.ndim <= 2 and arr.shape[0] == n and np.issubdtype(arr.dtype, np.number) and (arr.ndim == 1 or arr.shape[1] <= MAX_SERIES):
                steps, times, values = self._rows.setdefault(key, ([], [], []))
                steps.append(int(frame.step))
                times.append(float(frame.t_s))
                values.append(arr.astype(float, copy=True))
                if key not in self._seen:
                    self._seen.add(key)
                    self._log_style(key, 1 if arr.ndim == 1 else arr.shape[1])
            elif key not in self._ignored:
                self._ignored.add(key)
                text = f"diagnostic {key!r} of shape {arr.shape} is not recorded (expected ({n},) or ({n}, m<={MAX_SERIES}) numbers)"
                log_text(self._rec, self._paths, frame.step, frame.t_s, text, "WARN")

    def _log_style(self, key: str, width: int) -> None:
        suffix = self._paths.series_suffix
        names = [f"{key}{suffix}"] if width == 1 else [f"{key}[{j}]{suffix}" for j in range(width)]
        for i, name in enumerate(self._layout.names):
            self._rec.log(self._paths.diagnostic(name, key), rr.SeriesLines(names=names, colors=[self._layout.colour(i)] * width), static=True)

    def send(self) -> None:
        rows, self._rows = self._rows, {}
        for key, (steps, times, values) in rows.items():
            arr = np.stack(values)  # (T, n) or (T, n, m)
            idx = indexes(steps, times)
            for i, name in enumerate(self._layout.names):
                col = arr[:, i].reshape(len(steps), -1)  # (T, m): m series on one entity
                column = rr.Scalars.columns(scalars=col.reshape(-1))
                if col.shape[1] > 1:
                    column = column.partition(np.full(len(steps), col.shape[1]))
                self._rec.send_columns(self._paths.diagnostic(name, key), idx, column)
