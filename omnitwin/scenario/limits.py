"""Limits of a whole run, checked before anything is opened: its size (control steps, memory of
the preallocated run log) and the engine's own limits (the twin's largest physics step)."""

from __future__ import annotations

from omnitwin.scenario.keys import LOG_BYTES_PER_PACKAGE_STEP, MAX_CONTROL_STEPS, MAX_RUN_LOG_BYTES, MUJOCO_MAX_PHYSICS_STEP_S
from omnitwin.scenario.schema import ENGINES, Scenario, ScenarioError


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
    if engine == "mujoco" and scenario.physics_step_s > MUJOCO_MAX_PHYSICS_STEP_S:
        raise ScenarioError(
            scenario.path,
            "physics_step_s",
            f"must be <= {MUJOCO_MAX_PHYSICS_STEP_S:g} s on the mujoco engine (largest validated step), got {scenario.physics_step_s:g}",
        )
