"""The ensemble executor: run many (scenario, engine, parameter set, member) runs, return their metrics.

One function, :func:`run_members`, so that the executor can be swapped (a later issue moves it
onto Ray) without touching its callers. Every run is deterministic, and the results come back in
the order of the tasks, whatever the number of workers.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass

from omnitwin.model.params import parameter_set
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import Scenario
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


def run_members(tasks: Sequence[MemberTask], workers: int = 1, done: Callable[[MemberTask, dict], None] | None = None) -> list[dict]:
    """The metrics of every task, in task order. workers > 1: a pool of that many processes
    (spawned, so a worker shares no state with the caller); done(task, metrics) is called as
    each run finishes (in completion order), e.g. for progress."""
    tasks = list(tasks)
    if workers <= 1 or len(tasks) <= 1:
        out = []
        for task in tasks:
            metrics = run_member(task)
            if done is not None:
                done(task, metrics)
            out.append(metrics)
        return out
    results: list[dict | None] = [None] * len(tasks)
    with ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {pool.submit(run_member, task): i for i, task in enumerate(tasks)}
        for future in as_completed(futures):
            i = futures[future]
            results[i] = future.result()
            if done is not None:
                done(tasks[i], results[i])
    return [r for r in results if r is not None]
