"""The one way to run many: ``run_many(specs, backend=..., workers=...) -> list[RunOutcome]``.

A :class:`RunSpec` is one run (a scenario file or a loaded scenario, engine, parameter set,
member, controller, overrides). ``run_many`` plans the work itself: unrecorded ideal-engine
specs of one scenario that the batch can take (no feed, no pose controller, not your own
controller) are stepped together in :class:`SpecBatch` units (omnitwin/sim/batch.py), which
give every run exactly the metrics it would get alone (tests/test_batch.py); every other spec is
a unit of its own. The units go to one backend (omnitwin/sim/executor.py: ``inline`` in this
process, ``process`` on spawned workers, ``ray`` on a local Ray or a cluster). A failed run, or
one that killed its worker, is tried once more on every backend. So batching changes only the
wall time: each outcome's wall_time_s is its share of its group's time.

``check``, ``suggest-expect``, ``sweep``, the reliability sweeps and the scripts all build lists
of RunSpec and call run_many.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from omnitwin.scenario.load import load_scenario
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.batch import batch_key, can_batch, members_per_batch, run_batch
from omnitwin.sim.executor import (
    CONTROLLER_KEY,
    OnResult,
    RunOutcome,
    RunSpec,
    Task,
    dispatch,
    execute_spec,
    where,
    with_retry,
)

MAX_BATCH_RUNS = 32  # specs per task: memory grows with it, and a killed worker loses at most this many runs
CLUSTER_SPREAD = 4  # tasks a group is at least cut into when the worker count is the cluster's (workers 0)


@dataclass(frozen=True)
class SpecBatch:
    specs: tuple[RunSpec, ...]


def _batchable_file(path: str | Scenario, controller: str | None, duration_s: float | None) -> Scenario | None:
    """The scenario (with the runs' duration) if its ideal runs can be batched: no feed, no pose
    controller and not your own, written or asked for with the controller key; else None."""
    if controller is not None and controller not in ("fstc", "pid"):
        return None
    try:
        scenario = path if isinstance(path, Scenario) else load_scenario(path)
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
            where = spec.scenario if isinstance(spec.scenario, str) else id(spec.scenario)
            groups.setdefault((where, spec.all_overrides().get(CONTROLLER_KEY), spec.overrides.get("duration_s")), []).append(spec)
        else:
            units.append(spec)
    for (_, controller, duration_s), group in groups.items():
        scenario = _batchable_file(group[0].scenario, controller, duration_s)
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
            scenario = spec.load()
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


def execute_unit(unit: RunSpec | SpecBatch, task: Task = execute_spec) -> RunOutcome:
    """A unit's outcome: a batch stepped together, or one spec through task."""
    return execute_batch(unit) if isinstance(unit, SpecBatch) else task(unit)


def unpack(outcome: RunOutcome) -> list[RunOutcome]:
    """The per-spec outcomes of a unit's outcome; a batch that died gives each spec its failure."""
    if not isinstance(outcome.spec, SpecBatch):
        return [outcome]
    if outcome.metrics is None:
        return [RunOutcome(spec, "failed", outcome.error, None, 0.0, outcome.node, outcome.host, outcome.attempts) for spec in outcome.spec.specs]
    return list(outcome.metrics["outcomes"])


def run_many(
    specs: Iterable[RunSpec],
    backend: str = "inline",
    workers: int = 1,
    address: str | None = None,
    *,
    on_result: OnResult | None = None,
    batch: bool = True,
    task: Task = execute_spec,
) -> list[RunOutcome]:
    """One outcome per spec, in the order of specs (module docstring). backend: "inline", "process"
    or "ray"; workers: runs at once (0 with an address: the cluster's CPU count); address: None
    (Ray: a local Ray for this call), "auto" or "HOST:PORT". on_result sees each spec's outcome as
    its unit finishes; batch=False runs every spec alone (benchmarks: the batch's before). task:
    what runs a spec that is not batched (module level, so a backend can send it; sweeps pass
    execute_spec with their recorders); recorded specs are never batched."""
    specs = list(specs)

    def finished(unit_outcome: RunOutcome) -> None:
        if on_result is not None:
            for outcome in unpack(unit_outcome):
                on_result(outcome)

    units: list[RunSpec | SpecBatch] = plan_spec_batches(specs, workers) if batch else list(specs)
    unit_task = functools.partial(execute_unit, task=task)
    outcomes = [o for unit in dispatch(units, workers, address, task=unit_task, on_result=finished, backend=backend) for o in unpack(unit)]
    planned = [spec for unit in units for spec in (unit.specs if isinstance(unit, SpecBatch) else (unit,))]  # the outcomes' order
    position = {id(spec): at for at, spec in enumerate(planned)}  # the caller's objects (a backend returns copies)
    return [outcomes[position[id(s)]] for s in specs]
