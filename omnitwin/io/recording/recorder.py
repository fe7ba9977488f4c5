"""RerunRecorder: the Recorder of :mod:`omnitwin.sim.runner` that writes a run to a .rrd."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Self

from omnitwin.io.recording.camera import CameraImages
from omnitwin.io.recording.file import RrdFile
from omnitwin.io.recording.layout import Layout
from omnitwin.io.recording.paths import Paths, log_text, normalise_prefix, recording_id
from omnitwin.io.recording.scene import default_blueprint, log_scene
from omnitwin.io.recording.series import TimeSeries
from omnitwin.io.recording.summary import log_summary

if TYPE_CHECKING:
    from omnitwin.sim.runner import RunContext, RunResult, StepFrame


class RerunRecorder:
    """Recorder (runner protocol) writing one run to a .rrd; see :mod:`omnitwin.io.recording`.

    path: destination .rrd (ignored when ``file`` is given: the file's own path is used).
    record_hz: rate [Hz] of the fast signals, decimated by simulated time.
    prefix: entity-path prefix, e.g. "/ideal", so two runs can share one recording.
    file: a shared :class:`RrdFile`; the caller then owns it and closes it after the runs.
    trail_hz: rate [Hz] at which the travelled path (a growing line strip) is re-sent.
    flush_every_s: simulated time [s] between two sends of the buffered frames.
    """

    def __init__(
        self,
        path: str | Path,
        record_hz: float = 50.0,
        prefix: str = "",
        *,
        file: RrdFile | None = None,
        trail_hz: float = 2.0,
        flush_every_s: float = 5.0,
    ) -> None:
        for name, value in (("record_hz", record_hz), ("trail_hz", trail_hz), ("flush_every_s", flush_every_s)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
        self.path = Path(file.path if file is not None else path)
        self.record_hz = float(record_hz)
        self.trail_hz = float(trail_hz)
        self.flush_every_s = float(flush_every_s)
        self.prefix = normalise_prefix(prefix)
        self.paths = Paths(self.prefix)
        self._shared = file
        self._file: RrdFile | None = None
        self._series: TimeSeries | None = None
        self._camera: CameraImages | None = None
        self._closed = False
        self._ended = False

    def begin(self, run: RunContext) -> None:
        s = run.scenario
        if self._shared is not None:
            self._file = self._shared
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = RrdFile(
                self.path, recording_id(s.name, run.engine, run.seed), default_blueprint(s, (self.prefix,)), f"{s.name} on {run.engine}, seed {run.seed}"
            )
        rec, layout = self._file.stream, Layout.of(run)
        try:
            log_scene(rec, self.paths, s, layout)
            self._series = TimeSeries(rec, self.paths, layout, self.record_hz, self.trail_hz, self.flush_every_s)
            self._series.log_styles()
            if s.sensing.model == "camera":
                self._camera = CameraImages(rec, self.paths, list(layout.names))
            text = f"run {s.name} on {run.engine}, parameter set {run.params.name}, seed {run.seed}, record {self.record_hz:g} Hz"
            log_text(rec, self.paths, 0, 0.0, text, "INFO")
        except BaseException:
            self._closed = True
            if self._shared is None:
                self._file.discard()
            raise

    def log_step(self, frame: StepFrame) -> None:
        if self._series is None or self._closed:
            return
        self._series.offer(frame)
        if self._camera is not None:
            self._camera.offer(frame)

    def end(self, result: RunResult) -> None:
        if self._series is None or self._file is None or self._closed:
            return
        try:
            self._series.finish()
            log_summary(self._file.stream, self.paths, result)
        finally:
            self._ended = True
            self.close()

    def close(self) -> None:
        """Send what is buffered and finish the file (if this recorder owns it). Idempotent; safe
        without end() (e.g. after an exception in the run loop: the partial recording is kept)."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._series is not None and not self._ended:
                self._series.flush()
        finally:
            if self._file is not None and self._shared is None:
                self._file.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
