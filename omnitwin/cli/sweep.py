"""`omnitwin sweep FILE --out DIR`: every run of a sweep file as one Ray task; results.parquet,
summary.md and plots in DIR. See omnitwin/analysis/sweep.py and sweeps/*.toml."""

from __future__ import annotations

import argparse
import os
import re
import socket
import sys
from collections import Counter
from dataclasses import replace

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TaskID, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from omnitwin.analysis.sweep import SweepProgress, run_sweep
from omnitwin.analysis.sweep_file import check_runs, load_sweep
from omnitwin.cli.args import EXIT_FAILED, MAX_WORKERS, UsageError, int_in_range
from omnitwin.cli.run import add_controller_flag, checked_controller
from omnitwin.io.atomic import ensure_writable_dir
from omnitwin.scenario.overrides import CONTROLLER_KEY
from omnitwin.sim.executor import RunOutcome

_ADDRESS_RE = re.compile(r"auto|[A-Za-z0-9_.-]+:\d{1,5}|ray://[A-Za-z0-9_.-]+:\d{1,5}")
CONNECT_TIMEOUT_S = 10.0  # per address tried; Ray itself would retry for minutes


def check_reachable(address: str, timeout_s: float = CONNECT_TIMEOUT_S) -> None:
    """UsageError unless something accepts a TCP connection at --address HOST:PORT, within
    timeout_s: an unreachable cluster is one line in seconds, not minutes of Ray's retries.
    "auto" is left to Ray (it reads the address of a cluster started on this machine)."""
    if address == "auto":
        return
    host, _, port = address.removeprefix("ray://").rpartition(":")
    try:
        with socket.create_connection((host, int(port)), timeout=timeout_s):
            return
    except (OSError, ValueError) as exc:
        reason = "timed out" if isinstance(exc, TimeoutError) else (exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc))
        raise UsageError(f"--address {address}: no Ray cluster answers there ({reason})") from None


def _bar() -> tuple[SweepProgress, Progress]:
    """A rich progress bar on stderr (only on a terminal): runs done of total, failed, ETA."""
    console = Console(stderr=True)
    bar = Progress(
        TextColumn("sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("runs, {task.fields[failed]} failed"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=console,
        disable=not console.is_terminal,
    )
    counts: Counter[str] = Counter()
    state: dict[str, TaskID] = {}

    def start(total: int, skipped: int) -> None:
        state["task"] = bar.add_task("sweep", total=total, completed=skipped, failed=0)

    def update(outcome: RunOutcome) -> None:
        counts[outcome.status] += 1
        bar.update(state["task"], advance=1, failed=counts["failed"])

    return SweepProgress(start, update), bar


def cmd_sweep(args: argparse.Namespace) -> int:
    sweep = load_sweep(args.file)  # bad input fails before anything is created
    if checked_controller(args.controller) is not None:
        if CONTROLLER_KEY in sweep.vary:
            raise UsageError(f'--controller and sweep.vary."{CONTROLLER_KEY}" in {args.file}: give the controller once')
        sweep = replace(sweep, vary={CONTROLLER_KEY: (args.controller,), **sweep.vary})
        check_runs(sweep)
    if args.address is not None and not _ADDRESS_RE.fullmatch(args.address):
        raise UsageError(f"--address must be auto or HOST:PORT, got {args.address!r}")
    if args.address is not None:
        check_reachable(args.address)
    workers = args.workers if args.workers is not None else (0 if args.address else os.cpu_count() or 1)
    if workers == 0 and args.address is None:
        raise UsageError("--workers 0 (the cluster's CPU count) needs --address")
    out_dir = ensure_writable_dir(args.out)
    progress, bar = _bar()
    with bar:  # a signal is KeyboardInterrupt at once (cli/main.py): the rows saved are kept (run_sweep)
        report = run_sweep(sweep, out_dir, workers, args.address, args.resume, args.record, progress=progress)
    print(
        f"{report.total} runs ({report.skipped} done before, {report.ran} run now in {report.wall_time_s:.1f} s, {report.failed} failed); "
        f"wrote {report.results}, " + ", ".join(str(p) for p in report.summary)
    )
    if report.failed:
        print(f"omnitwin: {report.failed} runs failed (status and error in {report.results})", file=sys.stderr)
        return EXIT_FAILED
    return 0


def add_sweep_parser(sub) -> None:
    p = sub.add_parser("sweep", help="run a sweep file's runs on Ray (local or a cluster); results.parquet and summary.md")
    p.add_argument("file", help="sweep file (TOML, see sweeps/)")
    p.add_argument("--out", required=True, help="output folder: results.parquet, summary.md, plots/, parts/")
    p.add_argument("--workers", type=int_in_range("--workers", 0, MAX_WORKERS), help="runs at once (default: the CPU count; with --address: the cluster's)")
    p.add_argument("--address", help="join a running Ray cluster: auto or HOST:PORT (default: start a local Ray)")
    p.add_argument("--resume", action="store_true", help="go on in an --out folder that holds rows: skip the runs already written")
    p.add_argument("--record", action="store_true", help="write a Rerun recording of every run (DIR/recordings/)")
    add_controller_flag(p)
    p.set_defaults(func=cmd_sweep)
