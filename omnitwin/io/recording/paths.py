"""Where things are in a recording: entity paths, timelines, the per-package signals, the log.

The entity paths are listed in docs/recording.md (kept in sync with :func:`entity_paths`).
"""

from __future__ import annotations

import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import rerun as rr

if TYPE_CHECKING:
    from omnitwin.scenario.schema import Scenario

APPLICATION_ID = "omnitwin"
TIMELINE_TIME = "sim_time"  # duration [s]
TIMELINE_STEP = "step"  # control step index
WHEEL_TYPES = 3


def recording_id(scenario_name: str, engine: str, seed: int) -> str:
    """Deterministic recording id: the same scenario, engine and seed give the same id."""
    return str(uuid.uuid5(uuid.NAMESPACE_URL, f"omnitwin/{scenario_name}/{engine}/seed={seed}"))


def normalise_prefix(prefix: str) -> str:
    """ "" stays ""; "ideal", "/ideal/" -> "/ideal"."""
    prefix = prefix.strip().strip("/")
    return f"/{prefix}" if prefix else ""


def safe_name(name: str) -> str:
    """An entity-path part: rerun splits on '/', and spaces are awkward in queries."""
    return "".join(c if c.isalnum() or c in "_-." else "_" for c in name) or "_"


@dataclass(frozen=True)
class Signal:
    """One scalar time series per package, at ``plots/<package>/<path>``."""

    path: str  # under plots/<package>/; also the key of the signal's column buffer
    label: str  # series name in the viewer
    meaning: str


PATH_ERROR = "error/path"  # the one signal that needs a planned path; computed when sent

SIGNALS: tuple[Signal, ...] = (
    Signal("error/e_x", "e_x", "tracking error e = B(t) - measured, x [m]"),
    Signal("error/e_y", "e_y", "tracking error, y [m]"),
    Signal("error/norm", "|e|", "tracking error |B(t) - true| [m]"),
    Signal(PATH_ERROR, "path error", "distance of the true centre to the planned path [m]"),
    Signal("sigma/x", "sigma_x", "FSTC sliding surface sigma = a e + b e_dot, x [m]"),
    Signal("sigma/y", "sigma_y", "sliding surface, y [m]"),
    Signal("command/u_star_x", "u*_x", "tracking controller output u*, x [V]"),
    Signal("command/u_star_y", "u*_y", "u*, y [V]"),
    Signal("command/u_c_x", "u_c_x", "command after FICA u_c, x [V]"),
    Signal("command/u_c_y", "u_c_y", "u_c, y [V]"),
    Signal("fica/g_sg", "g_sg", "FICA speed gain g_sg [-]"),
    Signal("fica/theta_da", "theta_da", "FICA deflection angle theta_da [rad]"),
    *tuple(
        Signal(f"voltage/type_{j}", f"V type {j}", f"mean applied voltage of the type-{j} wheels under the package, 0 if none [V]") for j in range(WHEEL_TYPES)
    ),
    *tuple(
        Signal(f"voltage_commanded/type_{j}", f"V cmd type {j}", f"mean commanded voltage of the type-{j} wheels, before the drive [V]")
        for j in range(WHEEL_TYPES)
    ),
    *tuple(Signal(f"current/type_{j}", f"I type {j}", f"mean current of the type-{j} wheels under the package, 0 if none [A]") for j in range(WHEEL_TYPES)),
)


def package_signals(has_path: bool) -> tuple[Signal, ...]:
    """The signals a package records: the path error only with a planned path."""
    return SIGNALS if has_path else tuple(s for s in SIGNALS if s.path != PATH_ERROR)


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
        return f"{self.world}/obstacles/{safe_name(name)}"

    def package(self, name: str) -> str:
        return f"{self.world}/packages/{safe_name(name)}"

    def camera(self, name: str) -> str:
        return f"{self.prefix}/camera/{safe_name(name)}"

    def plots(self, name: str) -> str:
        return f"{self.prefix}/plots/{safe_name(name)}"

    def diagnostic(self, name: str, key: str) -> str:
        return f"{self.plots(name)}/diagnostics/{safe_name(key)}"

    @property
    def run(self) -> str:
        return f"{self.prefix}/run"

    @property
    def log(self) -> str:
        return f"{self.prefix}/log"

    @property
    def series_suffix(self) -> str:
        """Appended to series names, so two runs overlaid in one plot are told apart."""
        return f" ({self.prefix.strip('/')})" if self.prefix else ""


def entity_paths(scenario: Scenario, prefix: str = "", diagnostics: Sequence[str] = ()) -> dict[str, str]:
    """Every entity path a recording of the scenario holds -> its archetype."""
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
        for signal in package_signals(spec.trajectory is not None):
            out[f"{p.plots(name)}/{signal.path}"] = "Scalars"
        for key in diagnostics:
            out[p.diagnostic(name, key)] = "Scalars"
    if scenario.sensing.model == "camera":
        for camera in scenario.sensing.cameras:
            out[f"{p.camera(camera.name)}/image"] = "EncodedImage"
            out[f"{p.camera(camera.name)}/detections"] = "LineStrips2D"
    return out


def indexes(steps: Sequence[int] | np.ndarray, times_s: Sequence[float] | np.ndarray) -> list[rr.TimeColumn]:
    """The two timelines of send_columns rows: control step and simulated time [s]."""
    return [
        rr.TimeColumn(TIMELINE_STEP, sequence=np.asarray(steps, dtype=np.int64)),
        rr.TimeColumn(TIMELINE_TIME, duration=np.asarray(times_s, dtype=np.float64)),
    ]


def log_text(rec: rr.RecordingStream, paths: Paths, step: int, t_s: float, text: str, level: str) -> None:
    """One line of the run's log at control step ``step``, simulated time ``t_s`` [s]."""
    rec.send_columns(paths.log, indexes([step], [t_s]), rr.TextLog.columns(text=[text], level=[level]))
