"""Rerun recordings (.rrd) of a run. Every ``rerun`` call of the project lives in this module.

A :class:`RerunRecorder` implements the Recorder protocol of :mod:`omnitwin.sim.runner`. It writes
to its own ``rr.RecordingStream`` (never the global one) whose file sink points at a hidden
temporary file in the destination folder; :meth:`RerunRecorder.end` (or :meth:`close`) flushes,
closes the sink (which writes the RRD footer) and renames the file into place, so a reader never
sees half a recording, and a run stopped by SIGINT still leaves a complete, valid file.

Cost: ``rr.log`` costs 40 to 100 us a call in rerun 0.41, and one control step has ~25 signals
per package, so per-step logging would cost more than the ideal engine itself. Fast signals are
therefore buffered per recorded frame and sent with ``send_columns`` (about 100 us a call
whatever the number of rows) every ``flush_every_s`` of simulated time and at the end.

Decimation is by simulated time, so it is deterministic: control step k is recorded when
``floor(t_k * record_hz)`` differs from that of the last recorded step (every step when
``record_hz`` is at least the control rate); the last step of the run is always recorded.

Two runs can share one .rrd (the compare command): open one :class:`RrdFile` and give it to two
recorders with different ``prefix`` ("/ideal", "/mujoco"); the caller closes the file. The
entity paths are listed in docs/recording.md (kept in sync with :func:`entity_paths`).
"""

from __future__ import annotations

import json
import math
import uuid
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Self

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from scipy.spatial import cKDTree

from omnitwin.io.atomic import make_temp, publish
from omnitwin.model.trajectory import distance_to_polyline

if TYPE_CHECKING:
    from omnitwin.scenario.schema import Scenario
    from omnitwin.sim.runner import RunContext, RunResult, StepFrame

APPLICATION_ID = "omnitwin"
TIMELINE_TIME = "sim_time"  # duration [s]
TIMELINE_STEP = "step"  # control step index
WHEEL_TYPES = 3
TRAIL_WINDOW_S = 60.0  # the travelled path shows the last minute (the whole path of a paper run)
PATH_WINDOW = 8  # polyline segments either side of the nearest vertices, for the path error

# Package bottoms rest on the wheels' rolling envelope: mjcf.AXLE_HEIGHT_M + r_W
# (mjcf.envelope_top_z_m). Not imported from omnitwin.engines.mujoco.build, which would load mujoco into ideal
# runs; the 3D view of the ideal engine only needs it approximately.
AXLE_HEIGHT_M = 0.05

# tab10: one colour per package, cycled
PALETTE = np.array(
    [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
        [188, 189, 34],
        [23, 190, 207],
    ],
    dtype=np.uint8,
)
WHEEL_TYPE_COLOURS = np.array([[230, 80, 80], [80, 200, 80], [80, 120, 240]], dtype=np.uint8)
FLOOR_COLOUR = (110, 110, 110)
OBSTACLE_COLOUR = (90, 90, 90)


def recording_id(scenario_name: str, engine: str, seed: int) -> str:
    """Deterministic recording id: the same scenario, engine and seed give the same id."""
    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"omnitwin/{scenario_name}/{engine}/seed={seed}"))


def normalise_prefix(prefix: str) -> str:
    """ "" stays ""; "ideal", "/ideal/" -> "/ideal"."""
    prefix = prefix.strip().strip("/")
    return f"/{prefix}" if prefix else ""


# --- entity paths ---------------------------------------------------------------------------------
SCALAR_SIGNALS: tuple[tuple[str, str, str], ...] = (
    (
        # (path under plots/<package>/, series name, meaning) -- the order is the column order below
        ("error/e_x", "e_x", "tracking error e = B(t) - measured, x [m]"),
        ("error/e_y", "e_y", "tracking error, y [m]"),
        ("error/norm", "|e|", "tracking error |B(t) - true| [m]"),
        ("error/path", "path error", "distance of the true centre to the planned path [m]"),
        ("sigma/x", "sigma_x", "FSTC sliding surface sigma = a e + b e_dot, x [m]"),
        ("sigma/y", "sigma_y", "sliding surface, y [m]"),
        ("command/u_star_x", "u*_x", "tracking controller output u*, x [V]"),
        ("command/u_star_y", "u*_y", "u*, y [V]"),
        ("command/u_c_x", "u_c_x", "command after FICA u_c, x [V]"),
        ("command/u_c_y", "u_c_y", "u_c, y [V]"),
        ("fica/g_sg", "g_sg", "FICA speed gain g_sg [-]"),
        ("fica/theta_da", "theta_da", "FICA deflection angle theta_da [rad]"),
    )
    + tuple((f"voltage/type_{j}", f"V type {j}", f"mean voltage of the type-{j} wheels under the package, 0 if none [V]") for j in range(WHEEL_TYPES))
    + tuple((f"current/type_{j}", f"I type {j}", f"mean current of the type-{j} wheels under the package, 0 if none [A]") for j in range(WHEEL_TYPES))
)


def _safe(name: str) -> str:
    """An entity-path part: rerun splits on '/', and spaces are awkward in queries."""
    return "".join(c if c.isalnum() or c in "_-." else "_" for c in name) or "_"


@dataclass(frozen=True)
class Paths:
    """Entity paths of one run under one prefix; see docs/recording.md."""

    prefix: str = ""

    @property
    def world(self) -> str:
        return f"{self.prefix}/world"

    @property
    def hexagons(self) -> str:
        return f"{self.world}/floor/hexagons"

    @property
    def wheels(self) -> str:
        return f"{self.world}/floor/wheels"

    @property
    def drive(self) -> str:
        return f"{self.world}/floor/drive_directions"

    @property
    def energised(self) -> str:
        return f"{self.world}/floor/energised"

    def obstacle(self, name: str) -> str:
        return f"{self.world}/obstacles/{_safe(name)}"

    def package(self, name: str) -> str:
        return f"{self.world}/packages/{_safe(name)}"

    @property
    def contacts(self) -> str:
        return f"{self.world}/contacts"

    def plots(self, name: str) -> str:
        return f"{self.prefix}/plots/{_safe(name)}"

    @property
    def run(self) -> str:
        return f"{self.prefix}/run"

    @property
    def log(self) -> str:
        return f"{self.prefix}/log"


def entity_paths(scenario: Scenario, prefix: str = "", diagnostics: Sequence[str] = ()) -> dict[str, str]:
    """Every entity path a recording of the scenario holds -> its archetype (contacts excepted)."""
    p = Paths(normalise_prefix(prefix))
    out = {
        p.world: "ViewCoordinates",
        p.hexagons: "LineStrips3D",
        p.wheels: "Points3D",
        p.drive: "Arrows3D",
        p.energised: "Points3D",
        f"{p.run}/min_clearance": "Scalars",
        f"{p.run}/collision": "Scalars",
        f"{p.run}/collisions": "TextDocument",
        f"{p.run}/summary": "TextDocument",
        p.log: "TextLog",
    }
    for o in scenario.obstacles:
        out[p.obstacle(o.name)] = "Boxes3D"
    for spec in scenario.packages:
        name = spec.body.name
        out[f"{p.package(name)}/box"] = "Boxes3D"
        out[f"{p.package(name)}/measured"] = "Points3D"
        out[f"{p.package(name)}/travelled"] = "LineStrips3D"
        if spec.trajectory is not None:
            out[f"{p.package(name)}/planned"] = "LineStrips3D"
            out[f"{p.package(name)}/reference"] = "Points3D"
        for sub, _, _ in SCALAR_SIGNALS:
            if spec.trajectory is None and sub.startswith("error/path"):
                continue
            out[f"{p.plots(name)}/{sub}"] = "Scalars"
        for key in diagnostics:
            out[f"{p.plots(name)}/diagnostics/{_safe(key)}"] = "Scalars"
    return out


# --- blueprint ------------------------------------------------------------------------------------
def default_blueprint(scenario: Scenario, prefixes: Sequence[str] = ("",)) -> rrb.Blueprint:
    """3D floor view, run summary and log; one tab of time series per package (all prefixes overlaid)."""
    ps = [Paths(normalise_prefix(x)) for x in prefixes]

    def series(name: str, sub: str, title: str) -> rrb.TimeSeriesView:
        return rrb.TimeSeriesView(origin="/", contents=[f"{p.plots(name)}/{sub}/**" for p in ps], name=title)

    tabs = []
    for spec in scenario.packages:
        name = spec.body.name
        tabs.append(
            rrb.Grid(
                series(name, "error", f"{name} errors [m]"),
                series(name, "sigma", f"{name} sliding surfaces [m]"),
                series(name, "command", f"{name} u*, u_c [V]"),
                series(name, "fica", f"{name} FICA g_sg, theta_da"),
                series(name, "voltage", f"{name} wheel voltages [V]"),
                series(name, "current", f"{name} wheel currents [A]"),
                series(name, "diagnostics", f"{name} engine diagnostics"),
                grid_columns=2,
                name=name,
            )
        )
    tabs.append(
        rrb.Vertical(
            rrb.TimeSeriesView(
                origin="/", contents=[f"{p.run}/min_clearance" for p in ps] + [f"{p.run}/collision" for p in ps], name="min clearance [m], collision"
            ),
            rrb.TextDocumentView(origin="/", contents=[f"{p.run}/collisions" for p in ps], name="collisions"),
            name="run",
        )
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(origin="/", contents=[f"{p.world}/**" for p in ps], name="floor"),
                rrb.Horizontal(
                    rrb.TextDocumentView(origin="/", contents=[f"{p.run}/summary" for p in ps], name="metrics"),
                    rrb.TextLogView(origin="/", contents=[p.log for p in ps], name="log"),
                ),
                row_shares=[3, 1],
            ),
            rrb.Tabs(*tabs),
            column_shares=[1, 1],
        ),
        rrb.TimePanel(timeline=TIMELINE_TIME),
        collapse_panels=False,
    )


# --- the file -------------------------------------------------------------------------------------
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


# --- buffers --------------------------------------------------------------------------------------
@dataclass
class _Rows:
    """Recorded frames not yet sent: one list entry per recorded control step."""

    step: list[int] = field(default_factory=list)
    t_s: list[float] = field(default_factory=list)
    true_xyyaw: list[np.ndarray] = field(default_factory=list)  # (n, 3) each
    measured_xyyaw: list[np.ndarray] = field(default_factory=list)  # (n, 3)
    signals: list[np.ndarray] = field(default_factory=list)  # (n, len(SCALAR_SIGNALS)), path error filled at flush
    reference_xy: list[np.ndarray] = field(default_factory=list)  # (n, 2)
    energised_xy: list[np.ndarray] = field(default_factory=list)  # (k, 2)
    energised_owner: list[np.ndarray] = field(default_factory=list)  # (k,)
    diagnostics: dict[str, tuple[list[int], list[float], list[np.ndarray]]] = field(default_factory=dict)  # key -> steps, times, (n,) or (n, m)
    contacts: list[tuple[int, float, np.ndarray, np.ndarray | None, np.ndarray | None]] = field(default_factory=list)
    trail: list[tuple[int, float, int]] = field(default_factory=list)  # (step, time, recorded points so far): trails to send

    def __len__(self) -> int:
        return len(self.step)


def _indexes(steps: Sequence[int], times_s: Sequence[float]) -> list[rr.TimeColumn]:
    return [
        rr.TimeColumn(TIMELINE_STEP, sequence=np.asarray(steps, dtype=np.int64)),
        rr.TimeColumn(TIMELINE_TIME, duration=np.asarray(times_s, dtype=np.float64)),
    ]


def _yaw_quaternions_xyzw(yaw_rad: np.ndarray) -> np.ndarray:
    half = 0.5 * np.asarray(yaw_rad, dtype=float)
    q = np.zeros(half.shape + (4,))
    q[..., 2] = np.sin(half)
    q[..., 3] = np.cos(half)
    return q


def _intervals(t_s: np.ndarray, flags: np.ndarray) -> list[tuple[float, float]]:
    """[(start, end)] of the runs of True in flags, as times of their first and last sample."""
    f = np.asarray(flags, dtype=bool)
    if f.size == 0:
        return []
    edges = np.diff(np.concatenate([[0], f.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(float(t_s[a]), float(t_s[b])) for a, b in zip(starts, ends)]


# --- the recorder ---------------------------------------------------------------------------------
class RerunRecorder:
    """Recorder (runner protocol) writing one run to a .rrd; see the module docstring.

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
        self._rec: rr.RecordingStream | None = None
        self._closed = False
        self._ended = False

    # -- protocol ----------------------------------------------------------------------------------
    def begin(self, run: RunContext) -> None:
        s = run.scenario
        self._context = run
        if self._shared is not None:
            self._file = self._shared
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = RrdFile(
                self.path, recording_id(s.name, run.engine, run.seed), default_blueprint(s, (self.prefix,)), f"{s.name} on {run.engine}, seed {run.seed}"
            )
        self._rec = self._file.stream
        self._names = [p.body.name for p in s.packages]
        self._sizes = np.array([[p.body.length_m, p.body.width_m, p.body.height_m] for p in s.packages], dtype=float).reshape(-1, 3)
        self._bottom_z = AXLE_HEIGHT_M + run.params.wheel.radius_m
        self._colours = PALETTE[np.arange(len(self._names)) % len(PALETTE)]
        self._polylines = [p.trajectory.polyline() if p.trajectory is not None else None for p in s.packages]
        self._polyline_trees = [cKDTree(line) if line is not None else None for line in self._polylines]
        self._wheel_xy = s.floor.wheel_xy
        self._wheel_type = s.floor.wheel_type
        self._rows = _Rows()
        self._trail_xy: list[list[np.ndarray]] = [[] for _ in self._names]  # recorded true xy, per package
        self._trail_dropped = 0  # points dropped from the front of every _trail_xy list
        self._last_slot: int | None = None
        self._last_trail_slot: int | None = None
        self._last_trail_step: int | None = None
        self._last_recorded: tuple[int, float] = (-1, 0.0)
        self._next_flush_s = self.flush_every_s
        self._pending: StepFrame | None = None  # last frame seen and not recorded
        self._ignored_diagnostics: set[str] = set()
        self._diag_keys: set[str] = set()
        try:
            self._log_static(s)
            self._text(0, 0.0, f"run {s.name} on {run.engine}, parameter set {run.params.name}, seed {run.seed}, record {self.record_hz:g} Hz", "INFO")
        except BaseException:
            self._closed = True
            if self._shared is None:
                self._file.discard()
            raise

    def log_step(self, frame: StepFrame) -> None:
        if self._rec is None or self._closed:
            return
        slot = math.floor(frame.t_s * self.record_hz + 1e-6)  # 1e-6: k * period is not exact in binary
        if slot == self._last_slot:
            self._pending = frame
            return
        self._last_slot = slot
        self._pending = None
        self._record(frame)
        if frame.t_s + 1e-9 >= self._next_flush_s:
            self._flush()
            self._next_flush_s = (math.floor(frame.t_s / self.flush_every_s + 1e-9) + 1) * self.flush_every_s

    def end(self, result: RunResult) -> None:
        if self._rec is None or self._closed:
            return
        try:
            if self._pending is not None:
                self._record(self._pending, force_trail=True)
                self._pending = None
            elif self._trail_xy and self._trail_xy[0] and self._last_trail_step != self._last_recorded[0]:
                self._rows.trail.append((*self._last_recorded, len(self._trail_xy[0])))
            self._flush()
            self._log_run(result)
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
            if self._rec is not None and not self._ended:
                self._flush()
        finally:
            if self._file is not None and self._shared is None:
                self._file.close()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- static scene ------------------------------------------------------------------------------
    def _log_static(self, s: Scenario) -> None:
        rec, p, z = self._rec, self.paths, self._bottom_z
        rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log(p.world, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        hexes = s.floor.hexagon_corners_xy()
        closed = np.concatenate([hexes, hexes[:, :1]], axis=1)
        strips = np.concatenate([closed, np.full(closed.shape[:2] + (1,), z)], axis=2)
        rec.log(p.hexagons, rr.LineStrips3D(strips, radii=0.002, colors=FLOOR_COLOUR), static=True)
        wheels = np.column_stack([self._wheel_xy, np.full(len(self._wheel_xy), z)])
        rec.log(p.wheels, rr.Points3D(wheels, radii=0.008, colors=WHEEL_TYPE_COLOURS[self._wheel_type]), static=True)
        drive = np.column_stack([s.floor.wheel_drive_xy * 0.06, np.zeros(len(wheels))])
        rec.log(p.drive, rr.Arrows3D(vectors=drive, origins=wheels, radii=0.003, colors=WHEEL_TYPE_COLOURS[self._wheel_type]), static=True)
        for o in s.obstacles:
            x, y, yaw = o.start_xyyaw
            rec.log(
                p.obstacle(o.name),
                rr.Boxes3D(
                    centers=[[x, y, z + o.height_m / 2]],
                    half_sizes=[[o.length_m / 2, o.width_m / 2, o.height_m / 2]],
                    quaternions=[rr.Quaternion(xyzw=_yaw_quaternions_xyzw(yaw))],
                    colors=OBSTACLE_COLOUR,
                    labels=o.name,
                    fill_mode=rr.components.FillMode.Solid,
                ),
                static=True,
            )
        for i, name in enumerate(self._names):
            colour = tuple(int(c) for c in self._colours[i])
            base, plots = p.package(name), p.plots(name)
            if self._polylines[i] is not None:
                line = np.column_stack([self._polylines[i], np.full(len(self._polylines[i]), z + 0.002)])
                rec.log(f"{base}/planned", rr.LineStrips3D([line], radii=0.01, colors=colour), static=True)
                rec.log(f"{base}/reference", rr.Points3D.from_fields(radii=0.05, colors=(255, 255, 255)), static=True)
            rec.log(f"{base}/box", rr.Boxes3D.from_fields(labels=name, colors=colour, fill_mode=rr.components.FillMode.MajorWireframe), static=True)
            rec.log(f"{base}/measured", rr.Points3D.from_fields(radii=0.04, colors=(0, 0, 0)), static=True)
            rec.log(f"{base}/travelled", rr.LineStrips3D.from_fields(radii=0.015, colors=colour), static=True)
            for sub, label, _ in SCALAR_SIGNALS:
                if self._polylines[i] is None and sub == "error/path":
                    continue
                rec.log(f"{plots}/{sub}", rr.SeriesLines(names=f"{label}{self._series_suffix()}", colors=colour), static=True)

    def _series_suffix(self) -> str:
        return f" ({self.prefix.strip('/')})" if self.prefix else ""

    # -- per recorded frame ------------------------------------------------------------------------
    def _record(self, frame: StepFrame, force_trail: bool = False) -> None:
        rows, c = self._rows, frame.control
        n = len(self._names)
        rows.step.append(int(frame.step))
        rows.t_s.append(float(frame.t_s))
        true = np.array(frame.true_xyyaw, dtype=float).reshape(n, 3)
        rows.true_xyyaw.append(true)
        rows.measured_xyyaw.append(np.array(frame.measured_xyyaw, dtype=float).reshape(n, 3))
        rows.reference_xy.append(np.array(c.reference_xy, dtype=float).reshape(n, 2))
        sig = np.empty((n, len(SCALAR_SIGNALS)))
        sig[:, 0:2] = c.error_xy
        sig[:, 2] = np.hypot(*(np.asarray(c.reference_xy) - true[:, :2]).T)
        sig[:, 3] = np.nan  # path error: vectorised at flush
        sig[:, 4:6] = c.sigma_xy
        sig[:, 6:8] = c.command_xy
        sig[:, 8:10] = c.adjusted_xy
        sig[:, 10] = c.fica_gain
        sig[:, 11] = c.fica_deflection_rad
        # per package and wheel type: mean voltage and current of the energised wheels (0 if none)
        sets = [np.asarray(w, dtype=np.int64) for w in c.wheel_sets[:n]]
        wheels = np.concatenate(sets) if sets else np.zeros(0, np.int64)
        owner = np.repeat(np.arange(len(sets)), [len(w) for w in sets])
        bins = owner * WHEEL_TYPES + self._wheel_type[wheels]
        count = np.bincount(bins, minlength=n * WHEEL_TYPES).reshape(n, WHEEL_TYPES)
        safe = np.maximum(count, 1)
        sig[:, 12:15] = np.bincount(bins, weights=np.asarray(c.wheel_voltages_v, dtype=float)[wheels], minlength=n * WHEEL_TYPES).reshape(n, WHEEL_TYPES) / safe
        sig[:, 15:18] = (
            np.bincount(bins, weights=np.asarray(frame.wheel_currents_a, dtype=float)[wheels], minlength=n * WHEEL_TYPES).reshape(n, WHEEL_TYPES) / safe
        )
        rows.signals.append(sig)
        rows.energised_xy.append(self._wheel_xy[wheels])
        rows.energised_owner.append(owner)
        for i in range(n):
            self._trail_xy[i].append(true[i, :2])
        trail_slot = math.floor(frame.t_s * self.trail_hz + 1e-6)
        if force_trail or trail_slot != self._last_trail_slot:
            self._last_trail_slot = trail_slot
            rows.trail.append((int(frame.step), float(frame.t_s), len(self._trail_xy[0]) if n else 0))
            self._last_trail_step = int(frame.step)
        self._last_recorded = (int(frame.step), float(frame.t_s))
        self._record_diagnostics(frame, n)

    def _record_diagnostics(self, frame: StepFrame, n: int) -> None:
        diag = frame.diagnostics or {}
        points = diag.get("contact_points_xyz")
        if points is not None:
            points = np.asarray(points, dtype=float).reshape(-1, 3)
            forces = diag.get("contact_forces_xyz")
            forces = np.asarray(forces, dtype=float).reshape(-1, 3) if forces is not None and np.size(forces) == points.size else None
            owner = diag.get("contact_package")
            owner = np.asarray(owner, dtype=np.int64).reshape(-1) if owner is not None and np.size(owner) == len(points) else None
            self._rows.contacts.append((int(frame.step), float(frame.t_s), points.copy(), forces, owner))
        for key, value in diag.items():
            if key in ("contact_points_xyz", "contact_forces_xyz", "contact_package"):
                continue
            arr = np.asarray(value)
            if arr.ndim >= 1 and arr.shape[0] == n and arr.ndim <= 2 and np.issubdtype(arr.dtype, np.number) and (arr.ndim == 1 or arr.shape[1] <= 8):
                buf = self._rows.diagnostics.setdefault(key, ([], [], []))
                buf[0].append(int(frame.step))
                buf[1].append(float(frame.t_s))
                buf[2].append(arr.astype(float, copy=True))
                if key not in self._diag_keys:
                    self._diag_keys.add(key)
                    for i, name in enumerate(self._names):
                        colour = tuple(int(c) for c in self._colours[i])
                        width = 1 if arr.ndim == 1 else arr.shape[1]
                        names = [f"{key}{self._series_suffix()}"] if width == 1 else [f"{key}[{j}]{self._series_suffix()}" for j in range(width)]
                        self._rec.log(f"{self.paths.plots(name)}/diagnostics/{_safe(key)}", rr.SeriesLines(names=names, colors=[colour] * width), static=True)
            elif key not in self._ignored_diagnostics:
                self._ignored_diagnostics.add(key)
                self._text(frame.step, frame.t_s, f"diagnostic {key!r} of shape {arr.shape} is not recorded (expected ({n},) or ({n}, m<=8) numbers)", "WARN")

    # -- sending -----------------------------------------------------------------------------------
    def _flush(self) -> None:
        rows = self._rows
        if not len(rows) and not rows.diagnostics and not rows.contacts:
            return
        self._rows = _Rows()
        rec, p = self._rec, self.paths
        if len(rows):
            idx = _indexes(rows.step, rows.t_s)
            true = np.stack(rows.true_xyyaw)  # (T, n, 3)
            meas = np.stack(rows.measured_xyyaw)
            ref = np.stack(rows.reference_xy)
            sig = np.stack(rows.signals)  # (T, n, S)
            t_count = len(rows)
            z = self._bottom_z
            for i, name in enumerate(self._names):
                base, plots = p.package(name), p.plots(name)
                h = self._sizes[i]
                centres = np.column_stack([true[:, i, :2], np.full(t_count, z + h[2] / 2)])
                rec.send_columns(
                    f"{base}/box",
                    idx,
                    rr.Boxes3D.columns(centers=centres, half_sizes=np.tile(h / 2, (t_count, 1)), quaternions=_yaw_quaternions_xyzw(true[:, i, 2])),
                )
                rec.send_columns(f"{base}/measured", idx, rr.Points3D.columns(positions=np.column_stack([meas[:, i, :2], np.full(t_count, z + h[2] + 0.02)])))
                if self._polylines[i] is not None:
                    rec.send_columns(f"{base}/reference", idx, rr.Points3D.columns(positions=np.column_stack([ref[:, i], np.full(t_count, z + h[2] + 0.02)])))
                    sig[:, i, 3] = self._path_error(i, true[:, i, :2])
                for j, (sub, _, _) in enumerate(SCALAR_SIGNALS):
                    if self._polylines[i] is None and sub == "error/path":
                        continue
                    rec.send_columns(f"{plots}/{sub}", idx, rr.Scalars.columns(scalars=sig[:, i, j]))
            lengths = np.array([len(e) for e in rows.energised_xy])
            xy = np.concatenate(rows.energised_xy) if lengths.sum() else np.zeros((0, 2))
            owner = np.concatenate(rows.energised_owner).astype(np.int64) if lengths.sum() else np.zeros(0, np.int64)
            rec.send_columns(
                p.energised,
                idx,
                rr.Points3D.columns(
                    positions=np.column_stack([xy, np.full(len(xy), z + 0.004)]), colors=self._colours[owner], radii=np.full(len(xy), 0.03, np.float32)
                ).partition(lengths),
            )
        if rows.trail:
            self._send_trails(rows)
        for key, (steps, times, values) in rows.diagnostics.items():
            arr = np.stack(values)  # (T, n) or (T, n, m)
            idx = _indexes(steps, times)
            for i, name in enumerate(self._names):
                col = arr[:, i].reshape(len(steps), -1)  # (T, m): m series on one entity
                column = rr.Scalars.columns(scalars=col.reshape(-1))
                if col.shape[1] > 1:
                    column = column.partition(np.full(len(steps), col.shape[1]))
                rec.send_columns(f"{p.plots(name)}/diagnostics/{_safe(key)}", idx, column)
        if rows.contacts:
            steps = [c[0] for c in rows.contacts]
            times = [c[1] for c in rows.contacts]
            lengths = np.array([len(c[2]) for c in rows.contacts])
            pts = np.concatenate([c[2] for c in rows.contacts]) if lengths.sum() else np.zeros((0, 3))
            colours = np.concatenate([self._contact_colours(c[4], len(c[2])) for c in rows.contacts]) if lengths.sum() else np.zeros((0, 3), np.uint8)
            rec.send_columns(
                f"{p.contacts}/points",
                _indexes(steps, times),
                rr.Points3D.columns(positions=pts, colors=colours, radii=np.full(len(pts), 0.006, np.float32)).partition(lengths),
            )
            if all(c[3] is not None for c in rows.contacts):
                vec = np.concatenate([c[3] for c in rows.contacts]) if lengths.sum() else np.zeros((0, 3))
                # 1 N -> 1 cm: a 2 kg package's weight (19.6 N) spread over ~10 contacts is a few cm
                rec.send_columns(
                    f"{p.contacts}/forces", _indexes(steps, times), rr.Arrows3D.columns(origins=pts, vectors=vec * 0.01, colors=colours).partition(lengths)
                )

    def _path_error(self, i: int, xy: np.ndarray) -> np.ndarray:
        """distance_to_polyline over the stretch of the path near this batch of points.

        The nearest polyline vertex of every point (KD tree) bounds the stretch, padded by
        PATH_WINDOW segments; the whole-path computation costs ~40 us a point (T x 400 segments).
        Equal to the whole-path result unless the path comes back within one path error of
        itself away from that stretch (tests compare the two on the paper scenarios).
        """
        line = self._polylines[i]
        _, nearest = self._polyline_trees[i].query(xy)
        lo = max(int(nearest.min()) - PATH_WINDOW, 0)
        hi = min(int(nearest.max()) + PATH_WINDOW + 1, len(line))
        return distance_to_polyline(xy, line[lo:hi])

    def _contact_colours(self, owner: np.ndarray | None, k: int) -> np.ndarray:
        if owner is None:
            return np.tile(np.array([[255, 215, 0]], np.uint8), (k, 1))
        out = np.tile(np.array([[255, 215, 0]], np.uint8), (k, 1))
        valid = (owner >= 0) & (owner < len(self._names))
        out[valid] = self._colours[owner[valid]]
        return out

    def _send_trails(self, rows: _Rows) -> None:
        # A trail row is the path of the last TRAIL_WINDOW_S up to its frame, thinned to about
        # 10 points a second plus the newest point: a growing strip costs O(T^2) bytes, so it is
        # sent at trail_hz, and the window keeps a long run's file and memory growing linearly.
        stride = max(1, round(self.record_hz / 10.0))
        window = max(1, int(round(TRAIL_WINDOW_S * self.record_hz)))
        steps = [s for s, _, _ in rows.trail]
        times = [t for _, t, _ in rows.trail]
        z = self._bottom_z + 0.004
        for i, name in enumerate(self._names):
            xy = np.asarray(self._trail_xy[i]).reshape(-1, 2)
            strips = []
            for _, _, count in rows.trail:
                keep = np.arange(max(0, count - window), count, stride)
                if count and keep[-1] != count - 1:
                    keep = np.append(keep, count - 1)
                strips.append(np.column_stack([xy[keep - self._trail_dropped], np.full(len(keep), z)]))
            self._rec.send_columns(f"{self.paths.package(name)}/travelled", _indexes(steps, times), rr.LineStrips3D.columns(strips=strips))
        if rows.trail:  # points older than every future window are not needed again
            drop = max(0, rows.trail[-1][2] - window - self._trail_dropped)
            if drop:
                for points in self._trail_xy:
                    del points[:drop]
                self._trail_dropped += drop

    # -- run level ---------------------------------------------------------------------------------
    def _text(self, step: int, t_s: float, text: str, level: str) -> None:
        self._rec.send_columns(self.paths.log, _indexes([step], [t_s]), rr.TextLog.columns(text=[text], level=[level]))

    def _log_run(self, result: RunResult) -> None:
        rec, p = self._rec, self.paths
        t = np.asarray(result.t_s, dtype=float)
        steps = np.arange(len(t))
        clearance = np.asarray(result.clearance_m, dtype=float)
        finite = np.isfinite(clearance)
        if np.any(finite):
            rec.log(f"{p.run}/min_clearance", rr.SeriesLines(names=f"min clearance{self._series_suffix()}"), static=True)
            rec.send_columns(f"{p.run}/min_clearance", _indexes(steps[finite], t[finite]), rr.Scalars.columns(scalars=clearance[finite]))
        colliding = finite & (clearance <= 0.0)
        rec.log(f"{p.run}/collision", rr.SeriesLines(names=f"collision{self._series_suffix()}", colors=(220, 30, 30)), static=True)
        if len(t):
            rec.send_columns(f"{p.run}/collision", _indexes(steps, t), rr.Scalars.columns(scalars=colliding.astype(float)))
        intervals = _intervals(t, colliding)
        lines = [f"# Collisions ({len(intervals)})", ""]
        if intervals:
            lines += ["| from [s] | to [s] | duration [s] |", "|---:|---:|---:|"]
        period = result.context.scenario.control_period_s
        for a, b in intervals:
            lines.append(f"| {a:.3f} | {b:.3f} | {b - a + period:.3f} |")
            k = int(np.searchsorted(t, a))
            self._text(k, a, f"collision from t = {a:.3f} s to {b:.3f} s (min clearance 0)", "WARN")
        if not intervals:
            lines.append("none (clearance > 0 throughout)" if np.any(finite) else "no pairs of bodies to check")
        rec.log(f"{p.run}/collisions", rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN), static=True)
        if result.aborted:
            k = len(t) - 1
            self._text(
                max(k, 0), float(t[-1]) if len(t) else 0.0, f"run stopped: {result.aborted}", "ERROR" if result.aborted.startswith("diverged") else "WARN"
            )
        rec.log(f"{p.run}/summary", rr.TextDocument(_metrics_markdown(result.metrics), media_type=rr.MediaType.MARKDOWN), static=True)


def _metrics_markdown(metrics: dict[str, Any]) -> str:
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
