"""The console script's first module. It imports nothing heavy itself, so a Ctrl-C that arrives
while the command's modules load (numpy, MuJoCo, matplotlib, pyarrow: about a second) ends in
exit 130 and one line, as a Ctrl-C during a run does, instead of a traceback."""

from __future__ import annotations

import signal
import sys

INTERRUPTED = 130


def entry_point() -> None:
    try:
        from omnitwin.cli import main as cli_main  # noqa: PLC0415  (the heavy imports, under this guard)
    except KeyboardInterrupt:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C must not turn this into death by SIGINT
        print("omnitwin: interrupted", file=sys.stderr)
        sys.exit(INTERRUPTED)
    cli_main.entry_point()
