"""One .rrd file, written through its own RecordingStream and renamed into place when closed."""

from __future__ import annotations

from pathlib import Path
from typing import Self

import rerun as rr
import rerun.blueprint as rrb

from omnitwin.io.atomic import make_temp, publish
from omnitwin.io.recording.paths import APPLICATION_ID


class RrdFile:
    """One .rrd written through a dedicated RecordingStream, renamed into place on close()."""

    def __init__(self, path: str | Path, recording_id: str, blueprint: rrb.Blueprint | None = None, name: str | None = None) -> None:
        self.path = Path(path)
        self._tmp = make_temp(self.path)  # names this process: a later run clears it if we are killed
        self.closed = False
        try:
            self.stream = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id, send_properties=True)
            # send_columns never adds log_time / log_tick; turn them off for rr.log too (determinism)
            self.stream.set_log_time_enabled(False)
            self.stream.set_log_tick_enabled(False)
            self.stream.save(self._tmp, default_blueprint=blueprint)
            if name:
                self.stream.send_recording_name(name)
        except BaseException:
            self._tmp.unlink(missing_ok=True)
            raise

    def close(self) -> None:
        """Flush, write the footer, rename to path. Idempotent; the temp file never outlives a failure."""
        if self.closed:
            return
        self.closed = True
        try:
            self.stream.flush(timeout_sec=60.0)
        finally:
            try:
                self.stream.disconnect()  # closes the file sink: writes the RRD footer
            except BaseException:
                self._tmp.unlink(missing_ok=True)
                raise
        if not self._tmp.parent.is_dir():  # the output folder was deleted mid-run: nothing to keep
            return
        try:
            publish(self._tmp, self.path)
        except FileNotFoundError:  # deleted between the check and the rename
            self._tmp.unlink(missing_ok=True)

    def discard(self) -> None:
        """Close without keeping the file."""
        if not self.closed:
            self.closed = True
            try:
                self.stream.disconnect()
            finally:
                self._tmp.unlink(missing_ok=True)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
