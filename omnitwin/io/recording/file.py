"""One .rrd file, written through its own RecordingStream and published when closed and whole.

Rerun's file sink writes a temporary beside the destination; :meth:`RrdFile.close` flushes, closes
the sink (which writes the RRD footer), then checks the temporary is a whole stream (the RRD
header at the start, the footer at the end: a write that the disk cut short has no footer) and
only then publishes it through :func:`omnitwin.io.atomic.publish` (fsync, rename, folder fsync).
A sink that failed (a full disk) is one :class:`~omnitwin.io.atomic.WriteError`, and the
temporary is removed: a .rrd under its final name always verifies.
"""

from __future__ import annotations

from pathlib import Path
from typing import Self

import rerun as rr
import rerun.blueprint as rrb

from omnitwin.io.atomic import discard, make_temp, publish, write_error
from omnitwin.io.recording.paths import APPLICATION_ID

RRD_HEADER = b"RRF2"
RRD_FOOTER = b"RRF2FOOT"  # followed by a 4-byte version (rerun-sdk 0.41)


def is_whole_rrd(path: Path) -> bool:
    """The file starts with the RRD header and ends with the RRD footer."""
    with open(path, "rb") as f:
        head = f.read(len(RRD_HEADER))
        f.seek(0, 2)
        size = f.tell()
        if size < len(RRD_HEADER) + len(RRD_FOOTER) + 4:
            return False
        f.seek(size - len(RRD_FOOTER) - 4)
        tail = f.read(len(RRD_FOOTER))
    return head == RRD_HEADER and tail == RRD_FOOTER


class RrdFile:
    """One .rrd written through a dedicated RecordingStream, published on close() when whole."""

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
            discard(self._tmp)
            raise

    def close(self) -> None:
        """Flush, write the footer, check, publish. Idempotent; the temp file never outlives a failure.
        WriteError if the sink could not write the whole stream (a full disk)."""
        if self.closed:
            return
        self.closed = True
        try:
            try:
                self.stream.flush(timeout_sec=60.0)
            finally:
                self.stream.disconnect()  # closes the file sink: writes the RRD footer
        except RuntimeError as exc:  # the sink's writer thread died: the disk refused the bytes
            error = write_error(self.path)  # while the temporary still fills the disk
            discard(self._tmp)
            raise error from exc
        except BaseException:
            discard(self._tmp)
            raise
        if not self._tmp.parent.is_dir():  # the output folder was deleted mid-run: nothing to keep
            discard(self._tmp)
            return
        try:
            publish(self._tmp, self.path, check=is_whole_rrd)
        except FileNotFoundError:  # deleted between the check and the rename
            discard(self._tmp)

    def discard(self) -> None:
        """Close without keeping the file."""
        if not self.closed:
            self.closed = True
            try:
                self.stream.disconnect()
            finally:
                discard(self._tmp)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
