"""Argument types and the parser every `omnitwin` command shares: bad flags are one line, exit 2."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn

from omnitwin.scenario.expect import MAX_MEMBERS
from omnitwin.scenario.keys import FLOOR

EXIT_BAD_INPUT = 2
EXIT_FAILED = 1
EXIT_INTERRUPTED = 130
MAX_WORKERS = 1024  # processes or Ray tasks at once
MAX_MEMBER_INDEX = 10**9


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


def int_in_range(name: str, lo: int = 0, hi: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer in [lo, hi] (hi None: no upper end), named in the error."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < lo or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"{name} must be " + (f">= {lo}" if hi is None else f"between {lo} and {hi}") + f", got {value}")
        return value

    return parse


def non_negative_int(name: str) -> Callable[[str], int]:
    """An argparse type: an integer >= 0, named in the error."""
    return int_in_range(name, 0)


def positive_int(name: str) -> Callable[[str], int]:
    """An argparse type: an integer >= 1, named in the error."""
    return int_in_range(name, 1)


def floor_size(text: str) -> tuple[float, float]:
    """An argparse type: 'WxH' in metres, each side in the scenario file's range for the floor."""
    sides = text.lower().split("x")
    if len(sides) != 2:
        raise argparse.ArgumentTypeError(f"--floor must look like WxH in metres (e.g. 10x10), got {text!r}")
    side = positive_float("--floor side")
    w, h = (side(s) for s in sides)
    lo, hi = FLOOR["width_m"].lo, FLOOR["width_m"].hi
    assert lo is not None and hi is not None  # the floor's width key has both bounds
    if not all(lo <= v <= hi for v in (w, h)):
        raise argparse.ArgumentTypeError(f"--floor sides must be between {lo:g} and {hi:g} m, got {text!r}")
    return w, h


def worker_count(name: str) -> Callable[[str], int]:
    """An argparse type: a worker count, 1..MAX_WORKERS."""
    return int_in_range(name, 1, MAX_WORKERS)


def ensemble_size(name: str) -> Callable[[str], int]:
    """An argparse type: an ensemble size, 1..MAX_MEMBERS."""
    return int_in_range(name, 1, MAX_MEMBERS)


def output_file(name: str) -> Callable[[str], Path]:
    """An argparse type: a file to write, whose folder exists (checked before any work)."""

    def parse(text: str) -> Path:
        path = Path(text)
        if not path.parent.is_dir():
            raise argparse.ArgumentTypeError(f"{name}: the folder {path.parent} does not exist")
        if path.is_dir():
            raise argparse.ArgumentTypeError(f"{name}: {path} is a directory")
        return path

    return parse


seed = int_in_range("--seed", 0, 2**63 - 1)  # the scenario file's range
member_index = int_in_range("--member", 0, MAX_MEMBER_INDEX)


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2
        print(f"omnitwin: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)
