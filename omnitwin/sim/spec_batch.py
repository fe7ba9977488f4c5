"""Sweep runs on the ideal engine, stepped together: many RunSpecs as one executor task.

A :class:`SpecBatch` holds ideal-engine specs of one scenario file. Its task loads each spec's
scenario (overrides and member applied, exactly as :func:`execute_spec` does), groups the loaded
runs by ``batch_key`` (same floor, timing and counts: omnitwin/sim/batch.py) and steps each group
with ``run_batch``, which gives every run exactly the metrics it would get alone
(tests/test_batch.py). A spec that fails to load, or fails alone, is tried once more, as the
executor tries a failed task once more; a run the batch cannot take (a feed, a pose controller)
runs alone. So batching changes only the wall time: each outcome's wall_time_s is its share of
its group's time.

The task returns one RunOutcome whose metrics are ``{"outcomes": [RunOutcome, ...]}`` (one per
spec, in order); :func:`unpack` turns it back into those. If the task itself dies twice (its
worker killed), every spec in it becomes a failed outcome carrying that error.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from omnitwin.scenario.load import load_scenario
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.batch import batch_key, can_batch, members_per_batch, run_batch
from omnitwin.sim.executor import (
    CONTROLLER_KEY,
    OnResult,
    RunOutcome,
    RunSpec,
    execute_spec,
    load_with_overrides,
    run_specs,
    where,
    with_retry,
)

MAX_BATCH_RUNS = 16  # specs per task: a killed sweep loses at most this many runs per worker
CLUSTER_SPREAD = 4  # tasks a group is at least cut into when the worker count is the cluster's (workers 0)


@dataclass(frozen=True)
class SpecBatch:
    specs: tuple[RunSpec, ...]


def _batchable_file(path: str, controller: str | None, duration_s: float | None) -> Scenario | None:
    """The file's scenario (with the runs' duration) if its ideal runs can be batched: no feed, no
    pose controller, written or asked for with the controller key; else None."""
    if controller == "pose":
        return None
    try:
        scenario = load_scenario(path)
        if duration_s is not None:
            scenario = scenario.with_overrides(duration_s=duration_s)
    except Exception:  # a bad file or duration fails in its own runs, with its own error
        return None
    return scenario if can_batch(scenario) else None


def plan_spec_batches(specs: Sequence[RunSpec], workers: int, size: int = MAX_BATCH_RUNS) -> list[RunSpec | SpecBatch]:
    """Unrecorded ideal-engine specs of each batchable scenario file (per controller key and
    duration) in chunks of at most ``size`` and of what fits the batch's log budget, and of
    ceil(n / workers) when that is smaller, so every worker gets a share (workers 0, a cluster's
    own count: CLUSTER_SPREAD shares at least); every other spec alone. Chunks do not shrink with
    more workers than needed: a smaller batch is a slower one per run (README, Sweeps)."""
    groups: dict[tuple, list[RunSpec]] = {}
    units: list[RunSpec | SpecBatch] = []
    for spec in specs:
        if spec.engine == "ideal" and not spec.record:
            groups.setdefault((spec.scenario, spec.overrides.get(CONTROLLER_KEY), spec.overrides.get("duration_s")), []).append(spec)
        else:
            units.append(spec)
    for (path, controller, duration_s), group in groups.items():
        scenario = _batchable_file(path, controller, duration_s)
        if scenario is None:
            units.extend(group)
            continue
        chunk = min(size, math.ceil(len(group) / (workers if workers > 0 else CLUSTER_SPREAD)))
        chunk = members_per_batch(scenario, max(1, chunk))
        units.extend(SpecBatch(tuple(group[i : i + chunk])) for i in range(0, len(group), chunk))
    return units


def _alone(spec: RunSpec) -> RunOutcome:
    """execute_spec with the executor's one retry of a failed run."""
    return with_retry(execute_spec, spec)


def _group_outcomes(group: list[tuple[RunSpec, Scenario]], node: str, host: str) -> list[RunOutcome]:
    start = time.perf_counter()
    try:
        results = run_batch([s for _, s in group], "ideal")
    except ValueError:  # the batch refused these runs (its checks come before any step): each alone
        return [_alone(spec) for spec, _ in group]
    share = (time.perf_counter() - start) / len(group)
    out = []
    for (spec, _), result in zip(group, results, strict=True):
        status = "diverged" if result.metrics.get("diverged") else "ok"
        out.append(RunOutcome(spec, status, result.metrics.get("aborted") or "", result.metrics, share, node, host))
    return out


def execute_batch(batch: SpecBatch) -> RunOutcome:
    """The executor's task for a SpecBatch (module docstring)."""
    node, host = where()
    outcomes: dict[int, RunOutcome] = {}
    groups: dict[tuple, list[tuple[int, RunSpec, Scenario]]] = {}
    for i, spec in enumerate(batch.specs):
        try:
            scenario = member_scenario(load_with_overrides(spec.scenario, spec.all_overrides(), spec.engine), spec.member)
        except Exception:
            outcomes[i] = _alone(spec)  # fails again, with execute_spec's error text and retry
            continue
        if can_batch(scenario):
            groups.setdefault(batch_key(scenario), []).append((i, spec, scenario))
        else:
            outcomes[i] = _alone(spec)
    for group in groups.values():
        for (i, _, _), outcome in zip(group, _group_outcomes([(spec, s) for _, spec, s in group], node, host), strict=True):
            outcomes[i] = outcome
    ordered = [outcomes[i] for i in range(len(batch.specs))]
    return RunOutcome(batch, "ok", "", {"outcomes": ordered}, sum(o.wall_time_s for o in ordered), node, host)  # type: ignore[arg-type]


def execute_unit(unit: RunSpec | SpecBatch) -> RunOutcome:
    return execute_batch(unit) if isinstance(unit, SpecBatch) else execute_spec(unit)


def unpack(outcome: RunOutcome) -> list[RunOutcome]:
    """The per-spec outcomes of a unit's outcome; a batch that died gives each spec its failure."""
    if not isinstance(outcome.spec, SpecBatch):
        return [outcome]
    if outcome.metrics is None:
        return [RunOutcome(spec, "failed", outcome.error, None, 0.0, outcome.node, outcome.host, outcome.attempts) for spec in outcome.spec.specs]
    return list(outcome.metrics["outcomes"])


def run_specs_batched(specs: Iterable[RunSpec], workers: int = 1, address: str | None = None, on_result: OnResult | None = None) -> list[RunOutcome]:
    """run_specs with the ideal-engine runs batched: one outcome per spec, in the order of specs;
    on_result sees each spec's outcome as its task finishes."""
    specs = list(specs)

    def finished(unit_outcome: RunOutcome) -> None:
        if on_result is not None:
            for outcome in unpack(unit_outcome):
                on_result(outcome)

    units = plan_spec_batches(specs, workers)
    by_id = {o.spec.run_id: o for unit in run_specs(units, workers, address, task=execute_unit, on_result=finished) for o in unpack(unit)}
    return [by_id[s.run_id] for s in specs]
