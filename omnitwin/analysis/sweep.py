"""`omnitwin sweep`: a sweep file's runs through the executor, journalled, compacted, summarised.

Modules: sweep_file (the file, its validation, the run specs), omnitwin.sim.executor (running
them, local Ray or a cluster), sweep_results (rows, the journal, results.parquet), sweep_summary
(summary.md and the plots). This one ties them together for one output folder.
"""

from __future__ import annotations

import functools
import hashlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa

from omnitwin.analysis.sweep_file import Sweep
from omnitwin.analysis.sweep_results import RESULTS, Journal, outcome_row
from omnitwin.analysis.sweep_summary import write_summary
from omnitwin.io.atomic import write_atomic
from omnitwin.io.lock import folder_lock
from omnitwin.io.paths import output_path
from omnitwin.io.recording import RerunRecorder
from omnitwin.scenario.load import Scenario
from omnitwin.sim.executor import RunOutcome, RunSpec, Task, execute_spec
from omnitwin.sim.many import run_many

RECORD_HZ = 50.0
PROVENANCE = "sweep.toml"  # a copy of the sweep file this folder ran


def rerun_recorders(out_dir: str, spec: RunSpec, scenario: Scenario) -> tuple[RerunRecorder, ...]:
    """--record: one .rrd per run, DIR/recordings/<scenario>.<engine>.<run_id>.rrd."""
    path = output_path(out_dir, "recordings", f"{scenario.name}.{spec.engine}.{spec.run_id}.rrd")
    path.parent.mkdir(parents=True, exist_ok=True)
    return (RerunRecorder(path, RECORD_HZ),)


class SweepMismatchError(FileExistsError):
    """--resume in a folder that holds another sweep's rows."""


def check_resume(sweep: Sweep, out_dir: Path, done: set[str], run_ids: list[str]) -> None:
    """SweepMismatchError unless the folder's sweep file is this one (sha256 of the bytes) and every
    row already written is a run of this sweep (a --controller flag changes the runs, not the file)."""
    provenance = output_path(out_dir, PROVENANCE)
    if provenance.is_file():
        theirs, ours = (hashlib.sha256(p.read_bytes()).hexdigest() for p in (provenance, sweep.path))
        if theirs != ours:
            raise SweepMismatchError(
                f"--resume: {out_dir} holds the rows of another sweep file ({provenance}: sha256 {theirs[:12]}; {sweep.path}: sha256 {ours[:12]})"
            )
    foreign = done - set(run_ids)
    if foreign:
        raise SweepMismatchError(f"--resume: {len(foreign)} rows in {out_dir} are not runs of this sweep (e.g. {sorted(foreign)[0]}); choose another --out")


@dataclass
class SweepProgress:
    """What a progress display is told: total runs, those done before (resume), then each outcome."""

    start: Callable[[int, int], None] = lambda total, skipped: None
    update: Callable[[RunOutcome], None] = lambda outcome: None


@dataclass
class SweepReport:
    total: int
    skipped: int
    ran: int
    failed: int
    wall_time_s: float
    results: Path
    summary: list[Path]


def run_sweep(
    sweep: Sweep,
    out_dir: Path,
    workers: int = 1,
    address: str | None = None,
    resume: bool = False,
    record: bool = False,
    task: Task | None = None,
    progress: SweepProgress | None = None,
    batch: bool = True,
) -> SweepReport:
    """Run the sweep into out_dir (an existing folder). A folder that already holds a sweep's rows
    needs resume=True, which skips the runs already written. task replaces execute_spec (tests).
    Unrecorded ideal-engine runs of one scenario file go to the executor in batches
    (omnitwin/sim/spec_batch.py): the same rows, stepped together; batch=False runs each alone.
    One sweep at a time writes into out_dir (io/lock.py); --resume refuses another sweep's folder."""
    with folder_lock(out_dir, "sweep"):
        return _run_sweep(sweep, out_dir, workers, address, resume, record, task, progress or SweepProgress(), batch)


def _run_sweep(
    sweep: Sweep, out_dir: Path, workers: int, address: str | None, resume: bool, record: bool, task: Task | None, progress: SweepProgress, batch: bool
) -> SweepReport:
    for name in (PROVENANCE, RESULTS, "summary.md", "plots", "recordings"):  # a planted symlink fails now, not after the runs
        output_path(out_dir, name)
    journal = Journal(out_dir)
    if journal.exists() and not resume:
        raise FileExistsError(f"{out_dir}: holds a sweep's rows already ({journal.parts}); pass --resume to go on, or choose another --out")
    specs = sweep.specs(record)
    done = journal.done()
    check_resume(sweep, out_dir, done, [s.run_id for s in specs])
    journal.open()
    write_atomic(output_path(out_dir, PROVENANCE), sweep.path.read_bytes())  # provenance: the file this folder ran
    todo = [s for s in specs if s.run_id not in done]
    progress.start(len(specs), len(specs) - len(todo))
    varied = list(sweep.vary)
    failed = 0

    def on_result(outcome: RunOutcome) -> None:
        nonlocal failed
        journal.write(outcome_row(outcome, varied))
        failed += outcome.status == "failed"
        progress.update(outcome)

    start = time.perf_counter()
    batch = batch and task is None  # a task of the caller's own runs every spec (tests: one that kills its worker)
    if task is None:
        task = functools.partial(execute_spec, recorders=functools.partial(rerun_recorders, str(out_dir))) if record else execute_spec
    try:
        run_many(todo, "ray", workers, address, on_result=on_result, batch=batch, task=task)
    except KeyboardInterrupt:  # stopped: results.parquet holds the rows saved so far (--resume goes on)
        journal.compact([s.run_id for s in specs])
        raise
    wall = time.perf_counter() - start
    table = journal.compact([s.run_id for s in specs])
    summary = write_summary(rows_of(table), varied, out_dir, sweep.path.name)
    return SweepReport(len(specs), len(specs) - len(todo), len(todo), failed, wall, output_path(out_dir, RESULTS), summary)


def rows_of(table: pa.Table) -> list[dict]:
    return table.to_pylist()
