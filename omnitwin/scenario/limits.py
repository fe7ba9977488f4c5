"""Limits of a whole run, checked before anything is opened: its size (control steps, memory of
the preallocated run log) and the engine's own limits (the twin's largest physics step)."""

from __future__ import annotations

from collections.abc import Sequence

from omnitwin.engines.mujoco.cache import model_bodies
from omnitwin.engines.mujoco.plant import FULL_LAYOUT_MAX_MODULES
from omnitwin.engines.mujoco.window import WINDOW_MARGIN_M, window_margin_m, window_slots_needed
from omnitwin.engines.plant import BoxBody
from omnitwin.model.floor import Floor
from omnitwin.model.params import ConveyorParams, parameter_set
from omnitwin.scenario.keys import LOG_BYTES_PER_PACKAGE_STEP, MAX_CONTROL_STEPS, MAX_RUN_LOG_BYTES, MUJOCO_MAX_PHYSICS_STEP_S
from omnitwin.scenario.schema import ENGINES, Scenario, ScenarioError

# The twin's largest model: the 10 m x 10 m floor in full layout has 47,126 bodies (minutes to build,
# ~9 GB of mjData address space, which grows with bodies^2). Beyond it a build would run for hours.
MUJOCO_MAX_BODIES = 50_000


def run_log_bytes(scenario: Scenario) -> float:
    """Estimated memory of the run log [bytes]: (steps + 1) x packages x bytes per package-step."""
    steps = scenario.duration_s / scenario.control_period_s
    return (steps + 1) * max(len(scenario.packages), 1) * LOG_BYTES_PER_PACKAGE_STEP


def check_run_size(scenario: Scenario) -> None:
    """ScenarioError (key duration_s) if the run has too many control steps or too large a log.
    Call it again after overriding the duration (``--duration``)."""
    steps = scenario.duration_s / scenario.control_period_s
    if steps > MAX_CONTROL_STEPS:
        raise ScenarioError(
            scenario.path, "duration_s", f"{steps:.3g} control steps (duration_s / control_period_s, {scenario.duration_s:g} s); at most {MAX_CONTROL_STEPS:,}"
        )
    size = run_log_bytes(scenario)
    if size > MAX_RUN_LOG_BYTES:
        raise ScenarioError(
            scenario.path,
            "duration_s",
            f"the run log would take {size / 2**30:.3g} GiB ({len(scenario.packages)} packages x {steps:.3g} steps); at most {MAX_RUN_LOG_BYTES / 2**30:g} GiB",
        )


def check_engine_limits(scenario: Scenario, engine: str) -> None:
    """The engine's own limits. Masses and sizes have safe minimums for every engine (keys.py);
    the twin also needs a physics step no larger than the one it was validated at."""
    if engine not in ENGINES:
        raise ScenarioError(scenario.path, "(engine)", f"unknown engine {engine!r}; valid: {', '.join(ENGINES)}")
    if engine == "mujoco":
        params = parameter_set(scenario.parameter_set)
        margin = window_margin_m(params, scenario.limits, scenario.control_period_s, scenario.physics_step_s)  # the run's pool (sim/member.make_plant)
        bodies = twin_bodies(scenario.floor, params, [p.body for p in scenario.packages], len(scenario.obstacles), margin_m=margin)
        if bodies > MUJOCO_MAX_BODIES:
            key = "floor" if scenario.floor.n_modules <= FULL_LAYOUT_MAX_MODULES else "packages"
            raise ScenarioError(scenario.path, key, f"the twin's model would have {bodies:,} bodies; at most {MUJOCO_MAX_BODIES:,} (smaller boxes or floor)")
    if engine == "mujoco" and scenario.physics_step_s > MUJOCO_MAX_PHYSICS_STEP_S:
        raise ScenarioError(
            scenario.path,
            "physics_step_s",
            f"must be <= {MUJOCO_MAX_PHYSICS_STEP_S:g} s on the mujoco engine (largest validated step), got {scenario.physics_step_s:g}",
        )


def twin_bodies(
    floor: Floor,
    params: ConveyorParams,
    packages: Sequence[BoxBody],
    n_obstacles: int,
    n_slots: int | None = None,
    layout: str = "auto",
    margin_m: float = WINDOW_MARGIN_M,
) -> int:
    """Bodies of the twin's model of this floor, in the layout the MuJoCo plant picks ("auto": the
    full floor up to FULL_LAYOUT_MAX_MODULES modules, else a window as large as the boxes need, its
    pool sized for margin_m)."""
    window = layout == "window" or (layout == "auto" and floor.n_modules > FULL_LAYOUT_MAX_MODULES)
    slots = (n_slots if n_slots is not None else window_slots_needed(floor, packages, margin_m)) if window else None
    return model_bodies(floor, params, len(packages) + n_obstacles, slots)
