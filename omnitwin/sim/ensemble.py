"""The ensemble executor: run many (scenario, engine, parameter set, member) runs, return their metrics.

The members of an ensemble go through the project's one executor (omnitwin/sim/executor.py:
run_specs, with its process backend; sweeps use its Ray backend). Every run is deterministic, and
the results come back in the order of the tasks, whatever the number of workers.

Ideal-engine members of one scenario are stepped together (omnitwin/sim/batch.py), in one chunk
per worker: the batch gives every member exactly the metrics it would get alone
(tests/test_batch.py), so batching changes only the wall time. Twin members, pose-controlled runs
and fed scenarios run one by one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from omnitwin.model.params import parameter_set
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.batch import can_batch, members_per_batch, run_batch
from omnitwin.sim.executor import RunOutcome, run_specs
from omnitwin.sim.runner import run_scenario


@dataclass(frozen=True)
class MemberTask:
    scenario: Scenario  # as written (member 0); the task applies the member's perturbation
    engine: str
    parameter_set: str
    member: int


MAX_BATCH_MEMBERS = 64  # members stepped together in one process (memory grows with it)


@dataclass(frozen=True)
class MemberBatch:
    """Ideal-engine members of one scenario, stepped together in one task."""

    tasks: tuple[MemberTask, ...]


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


def run_member_batch(batch: MemberBatch) -> list[dict]:
    """The metrics of each member of the batch, equal to run_member's for it."""
    scenarios = [member_scenario(t.scenario, t.member) for t in batch.tasks]
    results = run_batch(scenarios, "ideal", [parameter_set(t.parameter_set) for t in batch.tasks])
    return [r.metrics for r in results]


def _batch_outcome(batch: MemberBatch) -> RunOutcome:
    """run_member_batch as the executor's task: metrics {"members": [...]}, or a failed outcome."""
    try:
        members = run_member_batch(batch)
    except Exception as exc:
        return RunOutcome(batch, "failed", f"{type(exc).__name__}: {exc}")  # type: ignore[arg-type]
    return RunOutcome(batch, "ok", "", {"members": members})  # type: ignore[arg-type]


def _task_outcome(task: MemberTask | MemberBatch) -> RunOutcome:
    return _batch_outcome(task) if isinstance(task, MemberBatch) else _member_outcome(task)


def plan_batches(tasks: Sequence[MemberTask], workers: int, batch: bool = True) -> tuple[list[MemberTask | MemberBatch], list[list[int]]]:
    """The work units, and for each the indices of the tasks it holds: the ideal-engine members of
    each batchable scenario in ceil(n / workers) sized chunks (at most MAX_BATCH_MEMBERS, and what
    fits the batch's log budget), so every worker gets a share; every other task alone. Members of one scenario share its floor, package
    count and timing, as a batch requires."""
    groups: dict[int, list[int]] = {}
    units: list[MemberTask | MemberBatch] = []
    indices: list[list[int]] = []
    for i, t in enumerate(tasks):
        if batch and t.engine == "ideal" and can_batch(t.scenario):
            groups.setdefault(id(t.scenario), []).append(i)
        else:
            units.append(t)
            indices.append([i])
    for group in groups.values():
        size = members_per_batch(tasks[group[0]].scenario, min(MAX_BATCH_MEMBERS, math.ceil(len(group) / max(1, workers))))
        for at in range(0, len(group), size):
            chunk = group[at : at + size]
            units.append(MemberBatch(tuple(tasks[i] for i in chunk)))
            indices.append(chunk)
    return units, indices


def _unit_metrics(outcome: RunOutcome) -> list[tuple[MemberTask, dict]]:
    """(task, metrics) of every member an outcome holds."""
    if isinstance(outcome.spec, MemberBatch):
        return list(zip(outcome.spec.tasks, outcome.metrics["members"], strict=True))  # type: ignore[index]
    return [(outcome.spec, outcome.metrics)]  # type: ignore[list-item]


def run_members(tasks: Sequence[MemberTask], workers: int = 1, done: Callable[[MemberTask, dict], None] | None = None, batch: bool = True) -> list[dict]:
    """The metrics of every task, in task order, through the project's one executor
    (omnitwin/sim/executor.py, its process backend: `workers` spawned processes). done(task,
    metrics) is called as each run finishes (in completion order), e.g. for progress. A member that
    fails twice raises: a check must not pass on the members that happened to run. batch=False
    runs every member alone (the before of `omnitwin bench`'s ensemble row)."""

    def finished(outcome: RunOutcome) -> None:
        if done is not None and outcome.metrics is not None:
            for task, metrics in _unit_metrics(outcome):
                done(task, metrics)

    units, indices = plan_batches(tasks, workers, batch)
    outcomes = run_specs(units, workers, task=_task_outcome, on_result=finished, backend="process")
    failed = [(held, o) for held, o in zip(indices, outcomes, strict=True) if o.metrics is None]
    if failed:
        lost = sum(len(held) for held, _ in failed)
        first = tasks[failed[0][0][0]]
        raise RuntimeError(f"{lost} of {len(tasks)} members failed; first: {first.scenario.name} member {first.member}: {failed[0][1].error}")
    metrics: list[dict] = [{} for _ in tasks]
    for held, outcome in zip(indices, outcomes, strict=True):
        for i, (_, m) in zip(held, _unit_metrics(outcome), strict=True):
            metrics[i] = m
    return metrics
