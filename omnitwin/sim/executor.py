"""The one way to run many scenario runs: a list of :class:`RunSpec` in, one :class:`RunOutcome`
per spec out, on Ray (a local Ray started for the call, or a running cluster), on spawned
processes, or inline.

A run spec is data only: (scenario path, engine, parameter set, seed, member, overrides, record).
The worker loads the scenario itself, with the overrides mapped onto the TOML data *before*
validation (:func:`apply_overrides`), so a varied key is checked exactly as if it were written in
the file. The key "controller" switches every tracked package (:data:`CONTROLLER_KEY`). Sweeps
(omnitwin.analysis.sweep), the fault break points and noise seeds (omnitwin.analysis.reliability)
and the ensemble check all call :func:`run_specs`; the first two through
omnitwin.sim.spec_batch, which batches their ideal-engine runs.

Failures: a run that raises, or kills its worker process, is submitted once more; if the retry
fails too its outcome is ``failed`` with the error text, and the other runs go on. ``member``
is the ensemble member (omnitwin/scenario/members.py), applied after the overrides.
"""

from __future__ import annotations

import copy
import hashlib
import json
import multiprocessing
import os
import socket
import sys
import time
import tomllib
import traceback
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from omnitwin.model.params import parameter_set
from omnitwin.scenario.limits import check_engine_limits
from omnitwin.scenario.load import Scenario, ScenarioError, load_scenario, parse_scenario, with_controller
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.schema import SWITCHABLE_CONTROLLERS
from omnitwin.sim.plugins import is_reference
from omnitwin.sim.runner import Recorder, run_scenario


def _ray():
    """Ray, imported on first use: it costs ~0.8 s to import, and only sweeps and ensembles on
    several workers need it, not every `omnitwin` command (nor the local inline backend)."""
    import ray  # noqa: PLC0415  (heavy, needed only by the Ray backend)

    return ray


def ray_module():
    """The ray module (imported on first use), for callers that manage a Ray they started."""
    return _ray()


RETRIES = 1  # a failed run is tried once more before it becomes a failed outcome
CONTROLLER_KEY = "controller"  # not a scenario key: switches every tracked package (scenario.schema.with_controller)
BACKENDS = ("ray", "process", "inline")


@dataclass(frozen=True)
class RunSpec:
    """One run: a scenario (a file's path, or a loaded :class:`Scenario`), the engine, the
    parameter set, the ensemble member, the controller and overrides.

    overrides: dotted scenario keys -> values (``"sensing.noise_std_m"``, ``"packages.*.mass_kg"``,
    ``"duration_s"``), applied to the file's TOML data before validation (a loaded scenario takes
    only ``duration_s``). parameter_set, seed and controller, when given, override the scenario's:
    controller is ``fstc``, ``pid``, ``pose`` or your own as ``module:attr`` or ``file.py:attr``.
    record: the run writes a ``.rrd`` (sweeps: under their ``--out``)."""

    scenario: str | Scenario
    engine: str = "ideal"
    parameter_set: str | None = None
    seed: int | None = None
    member: int = 0
    overrides: Mapping[str, Any] = field(default_factory=dict)
    record: bool = False
    controller: str | None = None

    def all_overrides(self) -> dict[str, Any]:
        out = dict(self.overrides)
        if self.parameter_set is not None:
            out["parameter_set"] = self.parameter_set
        if self.seed is not None:
            out["seed"] = self.seed
        if self.controller is not None:
            out[CONTROLLER_KEY] = self.controller
        return out

    @property
    def run_id(self) -> str:
        """Stable identity of the run (16 hex digits): the same spec gives the same id in any process."""
        where = self.scenario if isinstance(self.scenario, str) else [str(self.scenario.path), self.scenario.name, self.scenario.controller_ref]
        key = [where, self.engine, self.parameter_set, self.seed, self.member, sorted(self.overrides.items()), self.record, self.controller]
        return hashlib.sha256(json.dumps(key, default=str).encode()).hexdigest()[:16]

    def load(self) -> Scenario:
        """The run's scenario: overrides, controller and member applied, engine limits checked."""
        if isinstance(self.scenario, Scenario):
            return member_scenario(_loaded_with_overrides(self.scenario, self.all_overrides(), self.engine), self.member)
        return member_scenario(load_with_overrides(self.scenario, self.all_overrides(), self.engine), self.member)


@dataclass
class RunOutcome:
    """What came of one spec. status: ok, diverged (the run stopped on a non-physical state) or
    failed (it raised or killed its worker, twice). wall_time_s: the task's own time, load included."""

    spec: RunSpec
    status: str
    error: str = ""
    metrics: dict | None = None
    wall_time_s: float = 0.0
    node: str = ""
    host: str = ""
    attempts: int = 1


# -- overrides ---------------------------------------------------------------------------------


def _set(node: Any, parts: list[str], value: Any, done: str, key: str, path: Path) -> None:
    def fail(reason: str) -> ScenarioError:
        return ScenarioError(path, key, reason)

    part, rest = parts[0], parts[1:]
    here = f"{done}.{part}" if done else part
    if isinstance(node, list):
        if part == "*":
            if not node:
                raise fail(f"{done} has no entries for '*' to match")
            for i in range(len(node)):
                if rest:
                    _set(node[i], rest, value, f"{done}[{i}]", key, path)
                else:
                    node[i] = copy.deepcopy(value)
            return
        if not part.isdigit() or int(part) >= len(node):
            raise fail(f"{done} is a list of {len(node)}: use '*' or an index 0..{len(node) - 1}, got {part!r}")
        if rest:
            _set(node[int(part)], rest, value, f"{done}[{part}]", key, path)
        else:
            node[int(part)] = copy.deepcopy(value)
        return
    if not isinstance(node, dict):
        raise fail(f"{done} is a value, not a table")
    if part == "*":
        raise fail(f"'*' needs a list of tables, and {done or 'the top level'} is a table")
    if not rest:
        node[part] = copy.deepcopy(value)
        return
    if part not in node:
        node[part] = {}  # a table the file leaves out ([sensing] with defaults only)
    _set(node[part], rest, value, here, key, path)


def apply_overrides(data: dict, overrides: Mapping[str, Any], path: str | Path) -> dict:
    """A copy of the scenario's TOML data with each dotted key set. ``*`` matches every entry of
    an array of tables (``packages.*.mass_kg``), a number one entry (``packages.0.mass_kg``).
    A key that cannot be placed raises ScenarioError(path, key, reason); one that can but is not
    a scenario key is rejected by the scenario's own validation, which lists the valid keys."""
    out = copy.deepcopy(data)
    for key, value in overrides.items():
        parts = key.split(".")
        if not all(parts):
            raise ScenarioError(path, key, "empty part in the dotted key")
        _set(out, parts, value, "", key, Path(path))
    return out


def load_with_overrides(path: str | Path, overrides: Mapping[str, Any], engine: str | None = None) -> Scenario:
    """load_scenario, with overrides applied to the file's data before validation. The key
    "controller" (fstc, pid or pose) switches every tracked package and the feed afterwards."""
    path = Path(path)
    overrides = dict(overrides)
    controller = overrides.pop(CONTROLLER_KEY, None)
    scenario = load_scenario(path)  # the file itself: readable, TOML, valid
    if overrides:
        scenario = parse_scenario(apply_overrides(tomllib.loads(path.read_text("utf-8")), overrides, path), path)
    scenario = _switched(scenario, controller, path)
    if engine is not None:
        check_engine_limits(scenario, engine)
    return scenario


def _switched(scenario: Scenario, controller: Any, path: Path) -> Scenario:
    if controller is not None:
        if not isinstance(controller, str) or (controller not in SWITCHABLE_CONTROLLERS and not is_reference(controller)):
            valid = ", ".join(SWITCHABLE_CONTROLLERS)
            raise ScenarioError(path, CONTROLLER_KEY, f"unknown controller {controller!r}; valid: {valid}, or your own as module:attr or file.py:attr")
        scenario = with_controller(scenario, controller)  # every tracked package and the feed: no mix is left
    return scenario


LOADED_OVERRIDES = ("duration_s", "seed", "parameter_set", CONTROLLER_KEY)  # what a loaded scenario takes


def _loaded_with_overrides(scenario: Scenario, overrides: Mapping[str, Any], engine: str | None) -> Scenario:
    """A loaded scenario with the overrides it can take (LOADED_OVERRIDES); others need its file."""
    unknown = sorted(set(overrides) - set(LOADED_OVERRIDES))
    if unknown:
        raise ScenarioError(scenario.path, unknown[0], f"a loaded scenario takes only {', '.join(LOADED_OVERRIDES)}; give the file's path for other overrides")
    s = scenario.with_overrides(seed=overrides.get("seed"), duration_s=overrides.get("duration_s"))
    if overrides.get("parameter_set") is not None:
        s = replace(s, parameter_set=parameter_set(overrides["parameter_set"]).name)
    s = _switched(s, overrides.get(CONTROLLER_KEY), s.path)
    if engine is not None:
        check_engine_limits(s, engine)
    return s


# -- one run -----------------------------------------------------------------------------------


def where() -> tuple[str, str]:
    """(Ray node id or "local", host name); Ray is asked only if this process already imported it."""
    ray = sys.modules.get("ray")
    node = ray.get_runtime_context().get_node_id() if ray is not None and ray.is_initialized() else "local"
    return node, socket.gethostname()


def execute_spec(spec: RunSpec, recorders: Callable[[RunSpec, Scenario], tuple[Recorder, ...]] | None = None) -> RunOutcome:
    """Run one spec in this process. An exception becomes a failed outcome (with its text);
    recorders, if given and spec.record, makes the run's recorders (the io layer's RerunRecorder)."""
    start = time.perf_counter()
    node, host = where()
    try:
        scenario = spec.load()
        chosen = recorders(spec, scenario) if (recorders is not None and spec.record) else ()
        metrics = run_scenario(scenario, spec.engine, chosen).metrics
    except Exception as exc:
        text = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
        if os.environ.get("OMNITWIN_DEBUG"):
            text += "\n" + traceback.format_exc()
        return RunOutcome(spec, "failed", text, None, time.perf_counter() - start, node, host)
    status = "diverged" if metrics.get("diverged") else "ok"
    return RunOutcome(spec, status, metrics.get("aborted") or "", metrics, time.perf_counter() - start, node, host)


def _error_text(exc: BaseException) -> str:
    """One line: the task's own exception when Ray wraps one, else Ray's (WorkerCrashedError: ...)."""
    cause = exc.cause if isinstance(exc, _ray().exceptions.RayTaskError) and exc.cause is not None else exc
    first = str(cause).strip().splitlines()[0] if str(cause).strip() else ""
    return f"{type(cause).__name__}: {first}" if first else type(cause).__name__


def with_retry(task: Callable[[Any], RunOutcome], spec: Any) -> RunOutcome:
    """task(spec), tried once more (RETRIES) if its outcome is failed; attempts counts the tries."""
    outcome = task(spec)
    for attempt in range(RETRIES):
        if outcome.status != "failed":
            break
        outcome = task(spec)
        outcome.attempts = attempt + 2
    return outcome


def _call(task: Callable[[RunSpec], RunOutcome], spec: RunSpec) -> RunOutcome:
    return task(spec)


# -- many runs ---------------------------------------------------------------------------------

Task = Callable[[RunSpec], RunOutcome]
Finish = Callable[[int, RunOutcome], None]
OnResult = Callable[[RunOutcome], None]


def dispatch(
    specs: Iterable[RunSpec],
    workers: int = 1,
    address: str | None = None,
    *,
    task: Task = execute_spec,
    on_result: OnResult | None = None,
    backend: str = "ray",
) -> list[RunOutcome]:
    """The transport under :func:`omnitwin.sim.many.run_many`: every unit of work (a spec, or a
    batch of them) on one backend. Returns the outcomes in the order of specs, and gives each to on_result as
    soon as it is final (in finishing order), so a caller can write it down before the next.

    workers: runs at once. address: None starts a local Ray for this call (num_cpus = workers,
    no dashboard) and shuts it down after; "auto" or "HOST:PORT" joins a running
    cluster (workers then caps the runs in flight; 0 means the cluster's CPU count). An already
    initialised Ray in this process is used as it is. backend "process": a pool of `workers`
    spawned processes on this machine, no Ray and no network port (the ensemble check uses it:
    starting Ray costs seconds per call); "inline" runs in this process, one at a time (no
    isolation: a run that kills its process kills the caller). A spec is anything the task takes.
    task: the function run for each spec (module level, so Ray can send it); default execute_spec.
    """
    specs = list(specs)
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")
    if workers < 0 or (workers == 0 and address is None):
        raise ValueError(f"workers must be >= 1 (0 only with an address), got {workers}")
    results: dict[int, RunOutcome] = {}

    def finish(i: int, outcome: RunOutcome) -> None:
        results[i] = outcome
        if on_result is not None:
            on_result(outcome)

    if backend == "inline" or (backend == "process" and (workers <= 1 or len(specs) <= 1)):
        for i, spec in enumerate(specs):
            finish(i, with_retry(task, spec))
    elif backend == "process":
        _run_on_processes(specs, workers, task, finish)
    elif specs:
        _run_on_ray(specs, workers, address, task, finish)
    return [results[i] for i in range(len(specs))]


def start_ray(workers: int, address: str | None) -> bool:
    """Initialise Ray unless it already is; True if this call started (and so must shut down) it."""
    if _ray().is_initialized():
        return False
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no usage report leaves the machine
    if address is None:
        # Ray binds its GCS and raylet to this node's own IP (it maps a loopback address to it), so
        # the ports are guarded by Ray's token authentication, on by default since 2.5x.
        _ray().init(num_cpus=workers, include_dashboard=False, log_to_driver=False, configure_logging=False)
    else:
        _ray().init(address=address, log_to_driver=False, configure_logging=False)
    return True


def _run_on_ray(specs: list[RunSpec], workers: int, address: str | None, task: Task, finish: Callable[[int, RunOutcome], None]) -> None:
    started = start_ray(workers, address)
    try:
        remote = _ray().remote(_call).options(num_cpus=1, max_retries=0)
        window = workers or max(1, int(_ray().cluster_resources().get("CPU", 1)))
        queue = list(enumerate(specs))[::-1]
        in_flight: dict[Any, tuple[int, int, float]] = {}  # ref -> (index, attempt, submitted at)

        def submit(i: int, attempt: int) -> None:
            in_flight[remote.remote(task, specs[i])] = (i, attempt, time.perf_counter())

        while queue or in_flight:
            while queue and len(in_flight) < window:
                submit(queue.pop()[0], 1)
            (ref,), _ = _ray().wait(list(in_flight), num_returns=1)
            i, attempt, submitted = in_flight.pop(ref)
            try:
                outcome = _ray().get(ref)
            except Exception as exc:  # the task raised outside execute_spec, its worker died (os._exit, OOM, a segfault), or Ray lost it
                outcome = RunOutcome(specs[i], "failed", _error_text(exc), wall_time_s=time.perf_counter() - submitted)
            outcome.attempts = attempt
            if outcome.status == "failed" and attempt <= RETRIES:
                submit(i, attempt + 1)
                continue
            finish(i, outcome)
    finally:
        if started:
            _ray().shutdown()


def _run_on_processes(specs: list[Any], workers: int, task: Task, finish: Callable[[int, RunOutcome], None]) -> None:
    """The process backend: spawned workers (they share no state with the caller), one retry of a
    run that raised or killed its worker, results handed to finish as they complete.

    A worker that dies breaks its pool (every future in it raises BrokenProcessPool), so the runs
    in flight then are suspects: each is run again alone, in a pool of its own, which tells the run
    that kills its worker (it fails, and gets its one retry) from those that were only beside it
    (they finish, with no attempt counted). The remaining runs go on in a fresh pool."""
    context = multiprocessing.get_context("spawn")
    queue = list(range(len(specs)))[::-1]
    attempts = dict.fromkeys(queue, 1)

    def settle(i: int, outcome: RunOutcome) -> None:
        outcome.attempts = attempts[i]
        if outcome.status == "failed" and attempts[i] <= RETRIES:
            attempts[i] += 1
            queue.append(i)
        else:
            finish(i, outcome)

    while queue:
        suspects = _pool_round(specs, queue, min(workers, len(queue)), task, context, settle)
        for i in suspects:
            _pool_round(specs, [i], 1, task, context, settle, alone=True)


def _pool_round(specs: list[Any], queue: list[int], workers: int, task: Task, context, settle: Finish, alone: bool = False) -> list[int]:
    """Run queue (popped from its end) on one pool of workers until it is empty or the pool breaks;
    the runs in flight when it broke (none if it did not). alone: a suspect's run in its own pool,
    so a break is its own: a failed outcome."""
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        pending: dict[Any, int] = {}
        while queue or pending:
            while queue and len(pending) < workers:
                i = queue.pop()
                pending[pool.submit(_call, task, specs[i])] = i
            future = next(as_completed(pending))
            i = pending.pop(future)
            try:
                outcome = future.result()
            except BrokenProcessPool as exc:
                if not alone:
                    return [i, *pending.values()]
                outcome = RunOutcome(specs[i], "failed", f"worker died: {type(exc).__name__}: {exc}")
            except Exception as exc:  # the task raised outside its own guard
                outcome = RunOutcome(specs[i], "failed", f"{type(exc).__name__}: {exc}")
            settle(i, outcome)
            if alone:
                return []
    return []
