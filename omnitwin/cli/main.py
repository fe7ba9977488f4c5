"""The `omnitwin` command: one parser, one module per subcommand, one error boundary.

The boundary: bad input (scenario, flags, output paths) is one line and exit 2; any other exception
that escapes a command is one line `omnitwin: error: ...` and exit 1 (a write the disk refused:
`omnitwin: error: disk full writing FILE`), with the traceback only under
the global ``--debug``; Ctrl-C outside a run's own handling is exit 130. A message is always one
line: newlines in a path or a key are escaped.
"""

from __future__ import annotations

import argparse
import signal
import sys
import traceback

from omnitwin.cli.args import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED, Parser, UsageError
from omnitwin.cli.bench import add_bench_parser
from omnitwin.cli.build_model import add_build_model_parser
from omnitwin.cli.check import add_check_parsers
from omnitwin.cli.compare import add_compare_parser
from omnitwin.cli.run import add_run_parser
from omnitwin.cli.signals import StopOnSignal
from omnitwin.cli.sweep import add_sweep_parser
from omnitwin.cli.validate import add_validate_parser
from omnitwin.io.atomic import WriteError
from omnitwin.io.paths import OutputPathError
from omnitwin.scenario.schema import ScenarioError, one_line
from omnitwin.sim.plugins import ControllerRefError

BAD_INPUT = (ScenarioError, ControllerRefError, UsageError, OutputPathError, NotADirectoryError, PermissionError, FileExistsError)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="omnitwin", description="Digital twin of an omnidirectional conveyor (IEEE Access 2023).")
    parser.add_argument("--debug", action="store_true", help="print the traceback of an unexpected error")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    add_run_parser(sub)
    add_check_parsers(sub)
    add_compare_parser(sub)
    add_bench_parser(sub)
    add_build_model_parser(sub)
    add_validate_parser(sub)
    add_sweep_parser(sub)
    for command in sub.choices.values():  # `omnitwin run --debug ...` works too
        command.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS)
    return parser


def _error(message: str, debug: bool) -> None:
    if debug:
        traceback.print_exc()
    print(f"omnitwin: error: {one_line(message)}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    debug = bool(getattr(args, "debug", False))
    StopOnSignal.signalled = False
    try:
        with StopOnSignal():  # SIGTERM as Ctrl-C in every command; run and compare poll their own
            return args.func(args)
    except KeyboardInterrupt:
        print("omnitwin: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:
        if StopOnSignal.signalled:
            # a signal's KeyboardInterrupt raised while a C extension converted an argument comes
            # out as another error (pybind11: "incompatible function arguments"): after a signal,
            # a command that fails was interrupted
            print("omnitwin: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        if isinstance(exc, WriteError):  # a full disk or an I/O error: nothing was published (io/atomic.py)
            _error(str(exc), debug)
            return EXIT_FAILED
        if isinstance(exc, BAD_INPUT):
            _error(str(exc), debug)
            return EXIT_BAD_INPUT
        _error(f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__, debug)  # the one boundary for the unexpected
        return EXIT_FAILED


def entry_point() -> None:
    """The console script: main(), then exit with its code. A Ctrl-C that arrives after the
    command has finished (the second of a double Ctrl-C, during interpreter shutdown) must not
    turn a clean exit 130 into death by SIGINT, so SIGINT is ignored from here on."""
    code = main()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    sys.exit(code)


if __name__ == "__main__":
    entry_point()
