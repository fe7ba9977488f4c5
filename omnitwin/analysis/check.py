"""Regression check: hold statistics over an ensemble of members to the files' [expect] bounds.

Ensemble statistics (omnitwin/analysis/bounds.py) are bounded as such; a hand-written bound on a
plain metric of the metrics file must hold for every member (the row shows the worst member).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

from omnitwin.analysis.bounds import package_statistics, run_statistics
from omnitwin.scenario.expect import MEMBERS_KEY, PACKAGE_STATISTICS, RUN_STATISTICS
from omnitwin.scenario.schema import Scenario
from omnitwin.scenario.sidecar import scenario_files


@dataclass(frozen=True)
class CheckRow:
    scenario: str
    engine: str
    parameter_set: str
    metric: str  # "collision_rate", "P1.convergence_p90_s", or a plain metric "P1.final_error_m"
    bound: dict
    measured: float | None
    passed: bool
    members: int = 1  # ensemble size the statistic is over

    def as_dict(self) -> dict:
        measured: float | str | None = self.measured
        if self.measured is not None and not math.isfinite(self.measured):
            measured = str(self.measured)  # JSON has no inf
        return {
            "scenario": self.scenario,
            "engine": self.engine,
            "parameter_set": self.parameter_set,
            "metric": self.metric,
            "bound": self.bound,
            "measured": measured,
            "members": self.members,
            "passed": self.passed,
        }


def _holds(value: float | None, bound: dict) -> bool:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return False
    value = float(value)
    return ("min" not in bound or value >= bound["min"]) and ("max" not in bound or value <= bound["max"])


def _worst(values: list, bound: dict) -> float | None:
    """The member that most threatens a plain-metric bound (None if any member lacks the metric)."""
    if any(v is None for v in values):
        return None
    values = [float(v) for v in values]
    if "max" in bound and ("min" not in bound or max(values) > bound["max"]):
        return max(values)
    return min(values)


def expectation_table(scenario: Scenario, engine: str, parameter_set: str) -> dict | None:
    """The bounds for one engine and parameter set, or None when the file sets none."""
    table = scenario.expect.get(engine)
    if table is None:
        return None
    if parameter_set == scenario.parameter_set:
        own = {k: v for k, v in table.items() if k != "params"}
        return own or None
    return table.get("params", {}).get(parameter_set)


def parameter_sets_expected(scenario: Scenario, engine: str) -> list[str]:
    table = scenario.expect.get(engine)
    if table is None:
        return []
    own = [scenario.parameter_set] if expectation_table(scenario, engine, scenario.parameter_set) else []
    return own + [p for p in table.get("params", {}) if p != scenario.parameter_set]


def table_members(table: dict, default: int = 1) -> int:
    """The ensemble size a table's bounds are computed for."""
    return int(table.get(MEMBERS_KEY, default))


def evaluate_ensemble(scenario: Scenario, engine: str, members: list[dict], parameter_set: str | None = None) -> list[CheckRow]:
    """Rows for every bound of the table, over the members' metrics (in member order)."""
    pset = parameter_set or scenario.parameter_set
    table = expectation_table(scenario, engine, pset) or {}
    n = len(members)
    run_stats = run_statistics(members)
    rows = []

    def row(metric: str, bound: dict, value) -> None:
        rows.append(CheckRow(scenario.name, engine, pset, metric, bound, value, _holds(value, bound), n))

    for key, bound in table.items():
        if key in ("packages", MEMBERS_KEY):
            continue
        row(key, bound, run_stats[key] if key in RUN_STATISTICS else _worst([m.get(key) for m in members], bound))
    for pname, ptable in table.get("packages", {}).items():
        pstats = package_statistics(members, pname) if any(k in PACKAGE_STATISTICS for k in ptable) else {}
        for metric, bound in ptable.items():
            if metric in PACKAGE_STATISTICS:
                value: float | None = pstats[metric]
            else:
                value = _worst([next(p for p in m["packages"] if p["name"] == pname).get(metric) for m in members], bound)
            row(f"{pname}.{metric}", bound, value)
    if any(m.get("diverged") for m in members) and "diverged_rate" not in table and "diverged" not in table:
        row("diverged_rate", {"max": 0}, run_stats["diverged_rate"])
    return rows


def evaluate(scenario: Scenario, engine: str, metrics: dict, parameter_set: str | None = None) -> list[CheckRow]:
    """One run's rows: an ensemble of one member."""
    return evaluate_ensemble(scenario, engine, [metrics], parameter_set)


def format_table(rows: list[CheckRow]) -> str:
    def fmt_bound(b: dict) -> str:
        return " ".join(f"{k}={v:g}" for k, v in b.items())

    def fmt_value(v: float | None) -> str:
        return "none" if v is None else f"{float(v):.4g}"

    header = ("scenario", "engine", "params", "n", "statistic", "bound", "measured", "result")
    body = [
        (r.scenario, r.engine, r.parameter_set, str(r.members), r.metric, fmt_bound(r.bound), fmt_value(r.measured), "pass" if r.passed else "FAIL")
        for r in rows
    ]
    widths = [max(len(str(x)) for x in col) for col in zip(header, *body, strict=True)] if body else [len(h) for h in header]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(row, widths, strict=True)) for row in [header, *body]]
    return "\n".join(lines)


def default_scenarios(root: Path) -> list[Path]:
    return scenario_files(root / "scenarios")


_HEADER = re.compile(r"^\s*\[\[?\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")


def strip_expect_blocks(text: str, engine: str | None = None, parameter_set: str | None = None, own_set: str | None = None) -> str:
    """The file's text without the [expect] tables of one engine and parameter set (engine None:
    every [expect] table), with the comment lines directly above each removed header."""
    lines = text.splitlines()
    headers = [(i, header.group(1)) for i, line in enumerate(lines) if (header := _HEADER.match(line))]

    def doomed(name: str) -> bool:
        parts = name.split(".")
        if parts[0] != "expect":
            return False
        if engine is None:
            return True
        if len(parts) < 2 or parts[1] != engine:
            return False
        if parameter_set == own_set:
            return len(parts) == 2 or parts[2] == "packages"
        return len(parts) >= 4 and parts[2] == "params" and parts[3] == parameter_set

    starts = []
    for i, _ in headers:
        s = i
        while s > 0 and lines[s - 1].lstrip().startswith("#"):
            s -= 1
        starts.append(s)
    keep = [True] * len(lines)
    for j, (_, name) in enumerate(headers):
        if doomed(name):
            end = starts[j + 1] if j + 1 < len(headers) else len(lines)
            for k in range(starts[j], end):
                keep[k] = False
    out: list[str] = []
    for line, k in zip(lines, keep, strict=True):
        if k and not (line.strip() == "" and out and out[-1].strip() == ""):
            out.append(line)
    return "\n".join(out).rstrip("\n") + "\n"
