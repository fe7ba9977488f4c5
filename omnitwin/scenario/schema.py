"""What a scenario file describes, as frozen dataclasses: the loader (load.py) builds them, the
run loop (omnitwin/sim) carries them out. No runtime logic lives here."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from controllers.fstc import FstcParams
from omnitwin.model.floor import Floor
from omnitwin.model.geometry import BoxBody
from omnitwin.model.params import DriveLimits
from omnitwin.model.trajectory import BezierTrajectory

ENGINES = ("ideal", "mujoco")
SWITCHABLE_CONTROLLERS = ("fstc", "pid", "pose")  # what with_controller and --controller accept


DEFAULT_BOX_SIZE_M = (0.8, 0.4, 0.2)  # length, width, height of a package or obstacle
DEFAULT_MASS_KG = 2.0


def one_line(text: str) -> str:
    """text, with newlines and other control characters escaped: an error is always one line."""
    return text if text.isprintable() else "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class ScenarioError(ValueError):
    """FILE: KEY: REASON, on one line (a key or path with a newline in it is escaped)."""

    def __init__(self, path: str | Path, key: str, reason: str) -> None:
        self.path, self.key, self.reason = str(path), key, reason
        super().__init__(f"{one_line(str(path))}: {one_line(key)}: {one_line(reason)}")


@dataclass(frozen=True)
class PackageSpec:
    body: BoxBody
    controller: str
    trajectory: BezierTrajectory | None
    fica: bool
    feedforward: bool
    fed: bool = False  # a slot of the continuous feed: parked until released (omnitwin/feed.py)
    yaw: str | float = "hold"  # yaw target of a pose package: "hold" (start yaw), "tangent" or an angle [rad]


DROPOUT_POLICIES = ("hold", "predict")


@dataclass(frozen=True)
class SensingSpec:
    noise_std_m: float = 0.0  # Gaussian, per axis, on the measured x and y
    rate_hz: float = 0.0  # camera frame rate; 0 = a fresh frame every control step
    latency_s: float = 0.0  # age of the frame the controller gets
    dropouts_s: tuple[tuple[float, float], ...] = ()  # (start, duration): no new frame meanwhile
    dropout_policy: str = "hold"  # "hold" the last frame, or "predict" at its constant velocity
    yaw_noise_std_deg: float = 0.0  # Gaussian, on the measured yaw


@dataclass(frozen=True)
class FaultSpec:
    dead_wheels: tuple[int, ...] = ()
    seized_wheels: tuple[int, ...] = ()
    dead_wheel_per_module_along: tuple[str, ...] = ()  # package names: one dead wheel in each module under their path


@dataclass(frozen=True)
class FeedSpec:
    pool: int
    interval_s: float
    lanes: tuple[tuple[tuple[float, float], tuple[float, float]], ...]
    speed_m_per_s: float
    size_m: tuple[float, float, float] = DEFAULT_BOX_SIZE_M
    mass_kg: float = DEFAULT_MASS_KG
    exit_grace_s: float = 5.0
    entry_clearance_m: float = 1.2
    exit_tolerance_m: float = 0.3
    controller: str = "fstc"


@dataclass(frozen=True)
class Scenario:
    path: Path
    name: str
    description: str
    duration_s: float
    seed: int
    parameter_set: str
    control_period_s: float
    physics_step_s: float
    ideal_step_s: float
    convergence_tolerance_m: float
    settle_time_s: float
    floor: Floor
    sensing: SensingSpec
    packages: tuple[PackageSpec, ...]
    obstacles: tuple[BoxBody, ...]
    fstc: FstcParams
    pid_closed_loop_time_constant_s: float
    faults: FaultSpec = FaultSpec()
    limits: DriveLimits = DriveLimits()
    feed: FeedSpec | None = None
    expect: dict[str, Any] = field(default_factory=dict)
    member: int = 0  # ensemble member: 0 is the file as written (omnitwin/scenario/members.py)
    controller_ref: str | None = None  # your own controller (module:attr or file.py:attr) instead of the packages' own laws

    def with_overrides(self, seed: int | None = None, duration_s: float | None = None) -> Scenario:
        return replace(self, seed=self.seed if seed is None else seed, duration_s=self.duration_s if duration_s is None else duration_s)


def is_controller_reference(name: str) -> bool:
    """Your own controller's reference (module:attr, file.py:attr), not a shipped controller's name."""
    return ":" in name


def with_controller(scenario: Scenario, controller: str) -> Scenario:
    """The scenario with every tracked package (one with a trajectory) switched to controller
    ("fstc", "pid" or "pose"), and the feed's packages too; uncontrolled boxes stay as they are.
    A reference ``module:attr`` or ``file.py:attr`` (omnitwin/sim/plugins.py) instead makes your
    own controller drive the whole floor; it is imported when the run starts."""
    if is_controller_reference(controller):
        return replace(scenario, controller_ref=controller)
    if controller not in SWITCHABLE_CONTROLLERS:
        raise ValueError(f"unknown controller {controller!r}; valid: {', '.join(SWITCHABLE_CONTROLLERS)}")
    packages = tuple(replace(p, controller=controller) if p.trajectory is not None and p.controller != "none" else p for p in scenario.packages)
    feed = replace(scenario.feed, controller=controller) if scenario.feed is not None else None
    return replace(scenario, packages=packages, feed=feed)
