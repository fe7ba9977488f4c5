"""The `omnitwin` command: one parser, one module per subcommand, one error boundary."""

from __future__ import annotations

import argparse
import sys

from omnitwin.cli.args import EXIT_BAD_INPUT, Parser, UsageError
from omnitwin.cli.bench import add_bench_parser
from omnitwin.cli.build_model import add_build_model_parser
from omnitwin.cli.check import add_check_parsers
from omnitwin.cli.compare import add_compare_parser
from omnitwin.cli.run import add_run_parser
from omnitwin.scenario.load import ScenarioError


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="omnitwin", description="Digital twin of an omnidirectional conveyor (IEEE Access 2023).")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    add_run_parser(sub)
    add_check_parsers(sub)
    add_compare_parser(sub)
    add_bench_parser(sub)
    add_build_model_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ScenarioError as exc:
        print(f"omnitwin: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (UsageError, NotADirectoryError, PermissionError, FileExistsError) as exc:
        print(f"omnitwin: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
