"""`omnitwin sweep`: a sweep file's runs through the executor, journalled, compacted, summarised.

Modules: sweep_file (the file, its validation, the run specs), omnitwin.sim.executor (running
them, local Ray or a cluster), sweep_results (rows, the journal, results.parquet), sweep_summary
(summary.md and the plots). This one ties them together for one output folder.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa

from omnitwin.analysis.sweep_file import Sweep
from omnitwin.analysis.sweep_results import RESULTS, Journal, outcome_row
from omnitwin.analysis.sweep_summary import write_summary
from omnitwin.io.atomic import write_atomic
from omnitwin.io.recording import RerunRecorder
from omnitwin.scenario.load import Scenario
from omnitwin.sim.executor import RunOutcome, RunSpec, Task, execute_spec
from omnitwin.sim.many import run_many

RECORD_HZ = 50.0


def rerun_recorders(out_dir: str, spec: RunSpec, scenario: Scenario) -> tuple[RerunRecorder, ...]:
    """--record: one .rrd per run, DIR/recordings/<scenario>.<engine>.<run_id>.rrd."""
    folder = Path(out_dir) / "recordings"
    folder.mkdir(parents=True, exist_ok=True)
    return (RerunRecorder(folder / f"{scenario.name}.{spec.engine}.{spec.run_id}.rrd", RECORD_HZ),)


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
    (omnitwin/sim/spec_batch.py): the same rows, stepped together; batch=False runs each alone."""
    journal = Journal(out_dir)
    if journal.exists() and not resume:
        raise FileExistsError(f"{out_dir}: holds a sweep's rows already ({journal.parts}); pass --resume to go on, or choose another --out")
    journal.open()
    write_atomic(out_dir / "sweep.toml", sweep.path.read_bytes())  # provenance: the file this folder ran
    specs = sweep.specs(record)
    done = journal.done()
    todo = [s for s in specs if s.run_id not in done]
    progress = progress or SweepProgress()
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
    run_many(todo, "ray", workers, address, on_result=on_result, batch=batch, task=task)
    wall = time.perf_counter() - start
    table = journal.compact([s.run_id for s in specs])
    summary = write_summary(rows_of(table), varied, out_dir, sweep.path.name)
    return SweepReport(len(specs), len(specs) - len(todo), len(todo), failed, wall, out_dir / RESULTS, summary)


def rows_of(table: pa.Table) -> list[dict]:
    return table.to_pylist()
