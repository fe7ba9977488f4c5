"""Many runs of one floor at once: ensembles and sweeps, as one :class:`Simulation` of B members.

``run_batch(scenarios)`` returns, for each scenario, the RunResult that ``run_scenario`` would
give it alone, array for array and metric for metric (tests/test_batch.py checks it with ==).
Only the wall-clock figures differ.

* ``engine="ideal"``: the members share one IdealPlant and one ConveyorController, one vectorised
  call per stage and control step. They must share the floor, package count, control period,
  physics step and duration; they may differ in start poses, seeds, sensing noise, trajectories,
  faults and parameter sets. No feed.
* ``engine="mujoco"``: each member has its own MjData, stepped on ``threads`` threads (MuJoCo
  releases the GIL inside mj_step).
"""

from __future__ import annotations

from collections.abc import Callable

from omnitwin.model.params import ConveyorParams, parameter_set
from omnitwin.scenario.limits import check_run_size, run_log_bytes
from omnitwin.scenario.schema import Scenario
from omnitwin.sim.laws import ScenarioControllers
from omnitwin.sim.pose import uses_pose
from omnitwin.sim.run_log import RunResult
from omnitwin.sim.runner import Simulation


def run_batch(
    scenarios: list[Scenario],
    engine: str = "ideal",
    params: list[ConveyorParams] | None = None,
    stage_times_s: dict[str, list[float]] | None = None,
    threads: int = 2,
    stop_requested: Callable[[], bool] | None = None,
) -> list[RunResult]:
    """One RunResult per scenario, each equal to run_scenario's for it (module docstring)."""
    if not scenarios:
        return []
    params = list(params) if params is not None else [parameter_set(s.parameter_set) for s in scenarios]
    if len(params) != len(scenarios):
        raise ValueError(f"{len(params)} parameter sets for {len(scenarios)} scenarios")
    if engine not in ("ideal", "mujoco"):
        raise ValueError(f"unknown engine {engine!r}; valid: ideal, mujoco")
    if engine == "ideal":
        _check_batchable(scenarios)
    sim = Simulation(scenarios, engine, params, threads=threads if engine == "mujoco" else 1, stage_times_s=stage_times_s)
    sim.stop_requested = stop_requested
    return sim.run(ScenarioControllers(scenarios, params))


BATCH_LOG_BUDGET_BYTES = 2 * 2**30  # the run logs of one batch together: one run's own limit (MAX_RUN_LOG_BYTES)


def can_batch(scenario: Scenario) -> bool:
    """Whether the ideal batch can step this scenario (with others of the same batch_key):
    packages on the paper's controllers (not your own), no continuous feed, the Gaussian camera (a
    rendered camera runs alone: its metrics carry a camera section the batch log does not keep)."""
    s = scenario
    plain = s.feed is None and not any(p.fed for p in s.packages) and not uses_pose(s) and s.controller_ref is None
    return bool(s.packages) and plain and s.sensing.model == "gaussian"


def batch_key(scenario: Scenario) -> tuple:
    """What the members of one batch must share: floor, timing, numbers of packages and obstacles."""
    s = scenario
    return (s.floor, s.control_period_s, s.ideal_step_s, s.duration_s, len(s.packages), len(s.obstacles))


def members_per_batch(scenario: Scenario, wanted: int) -> int:
    """At most `wanted` members of this scenario, and no more than fit BATCH_LOG_BUDGET_BYTES."""
    return max(1, min(wanted, int(BATCH_LOG_BUDGET_BYTES // max(run_log_bytes(scenario), 1.0))))


def _check_batchable(scenarios: list[Scenario]) -> None:
    key = batch_key(scenarios[0])
    names = ("floor", "control period", "ideal step", "duration", "number of packages", "number of obstacles")
    for s in scenarios:
        check_run_size(s)
        for name, mine, first in zip(names, batch_key(s), key, strict=True):
            if mine != first:
                raise ValueError(f"batched runs must share the {name}: {s.name} has {mine!r}, {scenarios[0].name} {first!r}")
        if not can_batch(s):
            raise ValueError(f"{s.name}: a continuous feed, a pose controller, the camera model or a run without packages is not batched; run it alone")
    if sum(run_log_bytes(s) for s in scenarios) > BATCH_LOG_BUDGET_BYTES:
        raise ValueError(f"{len(scenarios)} run logs exceed the batch's {BATCH_LOG_BUDGET_BYTES / 2**30:g} GiB; batch fewer (members_per_batch)")
