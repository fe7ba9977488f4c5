"""The unit of work and its transports: :class:`RunSpec` (one run) and :class:`RunOutcome`, one
run in this process (:func:`execute_spec`), and :func:`dispatch`, which hands units of work to a
backend: Ray (a local Ray started for the call, or a running cluster), spawned processes, or
inline. Users and commands call :func:`omnitwin.sim.many.run_many`, which plans the units.

A run spec is data only. The worker loads the scenario itself (:meth:`RunSpec.load`), with the
overrides mapped onto the TOML data *before* validation (omnitwin/scenario/overrides.py), so a
varied key is checked exactly as if it were written in the file; ``member`` is the ensemble member
(omnitwin/scenario/members.py), applied after the overrides.

Failures: a run that raises, or kills its worker process, is submitted once more on every
backend; if the retry fails too its outcome is ``failed`` with the error text, and the other runs
go on.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
import secrets
import shutil
import signal
import socket
import sys
import tempfile
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

from omnitwin.scenario.load import Scenario
from omnitwin.scenario.members import member_scenario
from omnitwin.scenario.overrides import CONTROLLER_KEY, load_with_overrides, loaded_with_overrides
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
            return member_scenario(loaded_with_overrides(self.scenario, self.all_overrides(), self.engine), self.member)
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
    """Initialise Ray unless it already is; True if this call started (and so must stop_ray) it.
    A local Ray keeps its session folder in a temporary folder of its own, removed by stop_ray.
    Where Ray is not imported yet (a CLI command) and the user chose no token or auth mode, its
    token lives in this process's environment (inherited by its workers), not under ~/.ray: Ray
    reads the auth settings once, when it is imported."""
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # no usage report leaves the machine
    if address is None and "ray" not in sys.modules and not any(k in os.environ for k in _RAY_AUTH):
        _RAY_SESSION["token"] = secrets.token_hex(32)
        os.environ.update(RAY_AUTH_MODE="token", RAY_AUTH_TOKEN=_RAY_SESSION["token"])
    if _ray().is_initialized():
        return False
    saved = _signal_handlers()
    try:
        if address is None:
            # Ray binds its GCS and raylet to this node's own IP (it maps a loopback address to it), so
            # the ports are guarded by Ray's token authentication, on by default since 2.5x.
            _RAY_SESSION["dir"] = tempfile.mkdtemp(prefix="omnitwin-ray-")  # short: Ray's socket paths must stay < 108 bytes
            _ray().init(num_cpus=workers, include_dashboard=False, log_to_driver=False, configure_logging=False, _temp_dir=_RAY_SESSION["dir"])
        else:
            _ray().init(address=address, log_to_driver=False, configure_logging=False)
    except SystemExit as exc:  # Ray's own SIGTERM handler, while it starts: a stop like any other
        stop_ray()
        if exc.code == signal.SIGTERM:
            raise KeyboardInterrupt from None
        raise
    except BaseException:
        stop_ray()
        raise
    finally:
        _restore_signal_handlers(saved)
    return True


def _signal_handlers() -> dict[int, Any]:
    return {sig: signal.getsignal(sig) for sig in (signal.SIGTERM, signal.SIGINT)}


def _restore_signal_handlers(saved: dict[int, Any]) -> None:
    """ray.init installs its own SIGTERM handlers in the driver (Python's sys.exit, and at C level a
    crash dump and abort, exit 134); give SIGTERM and SIGINT back to the caller's handlers."""
    if threading.current_thread() is not threading.main_thread():
        return
    for sig, handler in saved.items():
        if handler is not None:
            signal.signal(sig, handler)  # re-registers Python's C-level handler too


_RAY_SESSION: dict[str, str] = {}
_RAY_AUTH = ("RAY_AUTH_TOKEN", "RAY_AUTH_TOKEN_PATH", "RAY_AUTH_MODE")


def stop_ray() -> None:
    """Shut down the Ray this process started; remove its session folder and its token."""
    try:
        if _ray().is_initialized():
            _ray().shutdown()
    finally:
        if "dir" in _RAY_SESSION:
            shutil.rmtree(_RAY_SESSION.pop("dir"), ignore_errors=True)
        if "token" in _RAY_SESSION and os.environ.get("RAY_AUTH_TOKEN") == _RAY_SESSION.pop("token"):
            os.environ.pop("RAY_AUTH_TOKEN")  # Ray has read it: a later Ray in this process starts as this one did
            os.environ.pop("RAY_AUTH_MODE", None)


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
            stop_ray()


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
    so a break is its own: a failed outcome. Ctrl-C or SIGTERM (KeyboardInterrupt, signals.py)
    ends the workers at once: a pool's own exit would wait for the runs in flight."""
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        try:
            return _drain(specs, queue, workers, task, pool, settle, alone)
        except BaseException:
            _end_workers(pool)
            raise


def _end_workers(pool: ProcessPoolExecutor) -> None:
    """Terminate a pool's workers now and cancel what waits (Python 3.14's terminate_workers)."""
    end = getattr(pool, "terminate_workers", None)
    if end is not None:
        end()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):  # before 3.14: the pool's own record of its workers
        process.terminate()
    pool.shutdown(wait=False, cancel_futures=True)


def _drain(specs: list[Any], queue: list[int], workers: int, task: Task, pool: ProcessPoolExecutor, settle: Finish, alone: bool) -> list[int]:
    """_pool_round's loop on an open pool."""
    pending: dict[Any, int] = {}
    while queue or pending:
        while queue and len(pending) < workers:
            try:
                future = pool.submit(_call, task, specs[queue[-1]])
            except BrokenProcessPool:  # a worker died since the last result: the runs in flight are the suspects
                return list(pending.values())
            pending[future] = queue.pop()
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
