"""The ensemble executor: run many (scenario, engine, parameter set, member) runs, return their metrics.

The members of an ensemble go through the project's one executor (omnitwin/sim/executor.py:
run_specs, with its process backend; sweeps use its Ray backend). Every run is deterministic, and
the results come back in the order of the tasks, whatever the number of workers.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from omnitwin.model.params import parameter_set
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.executor import RunOutcome, run_specs
from omnitwin.sim.runner import run_scenario


@dataclass(frozen=True)
class MemberTask:
    scenario: Scenario  # as written (member 0); the task applies the member's perturbation
    engine: str
    parameter_set: str
    member: int


def run_member(task: MemberTask) -> dict:
    """One member's run: its metrics dict (which names the member)."""
    scenario = member_scenario(task.scenario, task.member)
    return run_scenario(scenario, task.engine, params=parameter_set(task.parameter_set)).metrics


def _member_outcome(task: MemberTask) -> RunOutcome:
    """run_member as the executor's task; an exception is a failed outcome (retried once there)."""
    try:
        metrics = run_member(task)
    except Exception as exc:
        return RunOutcome(task, "failed", f"{type(exc).__name__}: {exc}")  # type: ignore[arg-type]
    return RunOutcome(task, "diverged" if metrics.get("diverged") else "ok", metrics.get("aborted") or "", metrics)  # type: ignore[arg-type]


def run_members(tasks: Sequence[MemberTask], workers: int = 1, done: Callable[[MemberTask, dict], None] | None = None) -> list[dict]:
    """The metrics of every task, in task order, through the project's one executor
    (omnitwin/sim/executor.py, its process backend: `workers` spawned processes). done(task,
    metrics) is called as each run finishes (in completion order), e.g. for progress. A member that
    fails twice raises: a check must not pass on the members that happened to run."""

    def finished(outcome: RunOutcome) -> None:
        if done is not None and outcome.metrics is not None:
            done(outcome.spec, outcome.metrics)  # type: ignore[arg-type]

    outcomes = run_specs(list(tasks), workers, task=_member_outcome, on_result=finished, backend="process")
    failed = [o for o in outcomes if o.metrics is None]
    if failed:
        raise RuntimeError(f"{len(failed)} of {len(outcomes)} members failed; first: {failed[0].error}")
    return [o.metrics for o in outcomes]  # type: ignore[misc]
