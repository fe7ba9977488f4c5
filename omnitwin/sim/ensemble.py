"""Ensemble members for a check: every member's metrics, or an error if any member failed.

The members are RunSpecs (a loaded scenario, engine, parameter set, member) and go through the
project's one way to run many (omnitwin/sim/many.py: run_many, on the process backend: starting
Ray costs seconds per call). Every run is deterministic, and the results come back in the order
of the specs, whatever the number of workers; ideal-engine members of one scenario are batched
there, which changes only the wall time.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from omnitwin.scenario.schema import Scenario
from omnitwin.sim.executor import RunOutcome, RunSpec
from omnitwin.sim.many import run_many


def member_specs(scenario: Scenario, engine: str, parameter_set: str, members: Sequence[int]) -> list[RunSpec]:
    """One RunSpec per member of a loaded scenario (member 0: the file as written)."""
    return [RunSpec(scenario, engine, parameter_set, member=k) for k in members]


def run_members(specs: Sequence[RunSpec], workers: int = 1, done: Callable[[RunSpec, dict], None] | None = None, batch: bool = True) -> list[dict]:
    """The metrics of every spec, in spec order, on `workers` spawned processes. done(spec,
    metrics) is called as each run finishes (in completion order), e.g. for progress. A member
    that fails twice raises: a check must not pass on the members that happened to run.
    batch=False runs every member alone (the before of `omnitwin bench`'s ensemble row)."""

    def finished(outcome: RunOutcome) -> None:
        if done is not None and outcome.metrics is not None:
            done(outcome.spec, outcome.metrics)

    outcomes = run_many(specs, backend="process", workers=workers, on_result=finished, batch=batch)
    failed = [o for o in outcomes if o.metrics is None]
    if failed:
        first = failed[0].spec
        name = first.scenario if isinstance(first.scenario, str) else first.scenario.name
        raise RuntimeError(f"{len(failed)} of {len(outcomes)} members failed; first: {name} member {first.member}: {failed[0].error}")
    return [o.metrics for o in outcomes if o.metrics is not None]
