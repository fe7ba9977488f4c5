"""Rerun recordings (.rrd) of a run. Every ``rerun`` call of the project lives in this package.

A :class:`RerunRecorder` implements the Recorder protocol of :mod:`omnitwin.sim.runner`. It writes
to its own ``rr.RecordingStream`` (never the global one) whose file sink points at a hidden
temporary file in the destination folder; :meth:`RerunRecorder.end` (or :meth:`close`) flushes,
closes the sink (which writes the RRD footer) and renames the file into place, so a reader never
sees half a recording, and a run stopped by SIGINT still leaves a complete, valid file.

Two runs can share one .rrd (the compare command): open one :class:`RrdFile` and give it to two
recorders with different ``prefix`` ("/ideal", "/mujoco"); the caller closes the file. The
entity paths are listed in docs/recording.md (kept in sync with :func:`entity_paths`).

Modules, one job each:

- :mod:`.paths`: entity paths, timelines, the per-package signals, the recording id;
- :mod:`.file`: :class:`RrdFile`, the file and its stream;
- :mod:`.layout`: what is drawn of a run (package sizes and colours, planned paths, wheels);
- :mod:`.scene`: the static scene (floor, wheels, drive directions, obstacles, planned paths) and the blueprint;
- :mod:`.series`: the buffered time series, decimated to ``record_hz``, sent with ``send_columns``;
  with :mod:`.trails` (travelled paths) and :mod:`.diagnostics` (engine diagnostics);
- :mod:`.summary`: the end of a run (clearance, collision intervals, metrics);
- :mod:`.recorder`: :class:`RerunRecorder`, which runs them in order.

Rerun's Rust logger is silenced (``RUST_LOG=off`` unless the user set RUST_LOG) before rerun is
imported: a failed sink is reported once, as the CLI's one line, never as a coloured ERROR line.
"""

import os

os.environ.setdefault("RUST_LOG", "off")

from omnitwin.io.recording.file import RrdFile
from omnitwin.io.recording.paths import SIGNALS, Paths, entity_paths, normalise_prefix, recording_id
from omnitwin.io.recording.recorder import RerunRecorder
from omnitwin.io.recording.scene import default_blueprint

__all__ = ["SIGNALS", "Paths", "RerunRecorder", "RrdFile", "default_blueprint", "entity_paths", "normalise_prefix", "recording_id"]
