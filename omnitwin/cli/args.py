"""Argument types and the parser every `omnitwin` command shares: bad flags are one line, exit 2."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable

EXIT_BAD_INPUT = 2
EXIT_FAILED = 1
EXIT_INTERRUPTED = 130


class UsageError(Exception):
    """A command line that cannot be carried out (exit 2, one line)."""


def positive_float(name: str) -> Callable[[str], float]:
    """An argparse type: a finite number > 0, named in the error."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not (value > 0 and math.isfinite(value)):
            raise argparse.ArgumentTypeError(f"{name} must be a finite number > 0, got {text!r}")
        return value

    return parse


def non_negative_int(name: str) -> Callable[[str], int]:
    """An argparse type: an integer >= 0, named in the error."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < 0:
            raise argparse.ArgumentTypeError(f"{name} must be >= 0, got {value}")
        return value

    return parse


seed = non_negative_int("--seed")


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        print(f"omnitwin: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)
