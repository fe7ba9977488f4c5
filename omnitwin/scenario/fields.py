"""One generic validator for the declarative scenario schema (the tables in keys.py).

A :class:`Field` says what a key holds (kind, range, default, unit); :func:`validate` checks a TOML
table against a dict of them and returns plain Python values, with defaults filled. Every failure
is ``fail(KEY, REASON)``: the key spelt as in the file (``packages[0].size_m[1]``), the reason
saying the rule that was broken.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from omnitwin.scenario.schema import ScenarioError

Fail = Callable[[str, str], ScenarioError]

REQUIRED = "<required>"  # Field.default: the key must be given
ABSENT = None  # Field.default: a missing key stays missing (the dataclass default, or the builder's)

NAME_RULE = "[A-Za-z0-9_.-]{1,64}, not starting with a dot"
_NAME_RE = re.compile(r"[A-Za-z0-9_.-]{1,64}")
MAX_INT_DIGITS = 19  # beyond +-2^63 no key has a meaning; a 400-digit integer fails here, not in float()


def show(value: Any, limit: int = 60) -> str:
    """repr(value), short and on one line (a 400-digit integer or a 1 MB string stay readable)."""
    if isinstance(value, int) and not isinstance(value, bool) and len(str(abs(value))) > MAX_INT_DIGITS:
        return f"a {len(str(abs(value)))}-digit integer"
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _g(value: float) -> str:
    return f"{value:g}"


@dataclass(frozen=True)
class Field:
    """One key of a scenario table. kind: number, integer, bool, string, choice, name, vector,
    points (a Bezier control polygon), pairs (a list of [a, b] numbers), ints, strings, table,
    tables (an array of tables)."""

    kind: str
    doc: str = ""
    default: Any = ABSENT
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False  # the range is (lo, hi] instead of [lo, hi]
    length: int = 0  # vector: number of elements; points, pairs, ints, strings, tables: the most items
    choices: tuple[str, ...] = ()
    what: str = ""  # choice: the noun in "unknown controller 'x'; valid: ..."

    def range_text(self) -> str:
        lo = "" if self.lo is None else ("> " if self.lo_open else ">= ") + _g(self.lo)
        hi = "" if self.hi is None else "<= " + _g(self.hi)
        return " and ".join(t for t in (lo, hi) if t)


def check_keys(table: dict, valid: dict | set, prefix: str, fail: Fail) -> None:
    for key in table:
        if key not in valid:
            raise fail(prefix + str(key), f"unknown key; valid keys: {', '.join(sorted(valid))}")


def reject_huge_integers(value: Any, key: str, fail: Fail) -> None:
    """Anywhere in the file (also the [expect] tables): an integer beyond +-2^63 is an error."""
    if isinstance(value, dict):
        for k, v in value.items():
            reject_huge_integers(v, f"{key}.{k}" if key else str(k), fail)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            reject_huge_integers(v, f"{key}[{i}]", fail)
    elif isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 2**63:
        raise fail(key, f"integer out of range (|n| < 2^63), got {show(value)}")


def number(value: Any, f: Field, key: str, fail: Fail) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(key, f"expected a number, got {type(value).__name__} {show(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise fail(key, f"must be finite, got {value}")
    # compare before float(): an int too large for a float still compares exactly
    if f.lo is not None and (value <= f.lo if f.lo_open else value < f.lo):
        if f.lo > 0 and value <= 0:  # say the sign first: "must be > 0 (>= 0.001 and <= 100)"
            raise fail(key, f"must be > 0 ({f.range_text()}), got {show(value)}")
        raise fail(key, f"must be {f.range_text()}, got {show(value)}")
    if f.hi is not None and value > f.hi:
        raise fail(key, f"must be {f.range_text()}, got {show(value)}")
    return float(value)


def integer(value: Any, f: Field, key: str, fail: Fail) -> int:
    bad = isinstance(value, bool) or not isinstance(value, int)
    if bad or (f.lo is not None and value < f.lo) or (f.hi is not None and value > f.hi):
        raise fail(key, f"expected an integer {f.range_text()}, got {show(value)}")
    return value


def check_name(value: Any, key: str, fail: Fail) -> str:
    if not isinstance(value, str):
        raise fail(key, f"expected a string, got {show(value)}")
    if not _NAME_RE.fullmatch(value) or value.startswith("."):
        raise fail(key, f"a name must match {NAME_RULE} (it names output files), got {show(value)}")
    return value


def _vector(value: Any, f: Field, key: str, fail: Fail) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != f.length:
        raise fail(key, f"expected a list of {f.length} numbers, got {show(value)}")
    return tuple(number(v, f, f"{key}[{i}]", fail) for i, v in enumerate(value))


def _xy(value: Any, f: Field, key: str, fail: Fail) -> tuple[float, float]:
    """_vector of a pair field (f.length 2), typed as a pair."""
    x, y = _vector(value, f, key, fail)
    return x, y


def _points(value: Any, f: Field, key: str, fail: Fail) -> str | tuple[tuple[float, float], ...]:
    """A control polygon, or the name of one (f.choices): the name is returned as it is."""
    if isinstance(value, str):
        if value not in f.choices:
            raise fail(key, f"unknown curve {show(value)}; valid: {', '.join(f.choices)} or a list of [x, y] points")
        return value
    if not isinstance(value, list) or not 2 <= len(value) <= f.length:
        raise fail(key, f"expected a curve name or a list of 2 to {f.length} [x, y] points, got {show(value)}")
    pair = Field("number", lo=f.lo, hi=f.hi, length=2)
    return tuple(_xy(p, pair, f"{key}[{j}]", fail) for j, p in enumerate(value))


def _pairs(value: Any, f: Field, key: str, fail: Fail) -> tuple[tuple[float, float], ...]:
    if not isinstance(value, list) or len(value) > f.length:
        raise fail(key, f"expected a list of at most {f.length} [a, b] pairs, got {show(value)}")
    pair = Field("number", lo=f.lo, hi=f.hi, length=2)
    return tuple(_xy(p, pair, f"{key}[{i}]", fail) for i, p in enumerate(value))


def _list_of(value: Any, f: Field, key: str, fail: Fail, item: type, noun: str) -> tuple:
    ok = isinstance(value, list) and all(isinstance(v, item) and not isinstance(v, bool) for v in value)
    if not ok:
        raise fail(key, f"expected a list of {noun}, got {show(value)}")
    if len(value) > f.length:
        raise fail(key, f"at most {f.length} entries, got {len(value)}")
    return tuple(value)


def _choice(value: Any, f: Field, key: str, fail: Fail) -> str:
    if not isinstance(value, str):
        raise fail(key, f"expected a string, got {show(value)}")
    if value not in f.choices:
        raise fail(key, f"unknown {f.what} {show(value)}; valid: {', '.join(f.choices)}")
    return value


def _string(value: Any, f: Field, key: str, fail: Fail) -> str:
    if not isinstance(value, str):
        raise fail(key, f"expected a string, got {show(value)}")
    if f.length and len(value) > f.length:
        raise fail(key, f"at most {f.length} characters, got {len(value)}")
    return value


def _bool(value: Any, f: Field, key: str, fail: Fail) -> bool:
    if not isinstance(value, bool):
        raise fail(key, f"expected true or false, got {show(value)}")
    return value


def _table(value: Any, f: Field, key: str, fail: Fail) -> dict:
    if not isinstance(value, dict):
        raise fail(key, f"expected a table, got {type(value).__name__}")
    return value


def _tables(value: Any, f: Field, key: str, fail: Fail) -> list[dict]:
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise fail(key, f"expected an array of tables ([[{key}]])")
    if len(value) > f.length:
        raise fail(key, f"at most {f.length} entries, got {len(value)}")
    return value


_KINDS: dict[str, Callable[[Any, Field, str, Fail], Any]] = {
    "number": number,
    "integer": integer,
    "bool": _bool,
    "string": _string,
    "choice": _choice,
    "name": lambda v, f, k, fail: check_name(v, k, fail),
    "vector": _vector,
    "points": _points,
    "pairs": _pairs,
    "ints": lambda v, f, k, fail: _list_of(v, f, k, fail, int, "wheel indices"),
    "strings": lambda v, f, k, fail: _list_of(v, f, k, fail, str, "package names"),
    "table": _table,
    "tables": _tables,
}


def validate(table: dict, schema: dict[str, Field], prefix: str, fail: Fail) -> dict[str, Any]:
    """The table's values by key, checked and converted; defaults filled; ABSENT keys left out."""
    check_keys(table, schema, prefix, fail)
    out: dict[str, Any] = {}
    for key, f in schema.items():
        if key in table:
            out[key] = _KINDS[f.kind](table[key], f, prefix + key, fail)
        elif f.default is REQUIRED:
            raise fail(prefix + key, "required key is missing")
        elif f.default is not ABSENT:
            out[key] = f.default
    return out
