"""Regression check: run scenarios and hold their metrics to the files' [expect] bounds."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from omnitwin.scenario import Scenario


@dataclass(frozen=True)
class CheckRow:
    scenario: str
    engine: str
    metric: str  # "collisions" or "P1.convergence_time_s"
    bound: dict
    measured: float | None
    passed: bool

    def as_dict(self) -> dict:
        return {"scenario": self.scenario, "engine": self.engine, "metric": self.metric, "bound": self.bound, "measured": self.measured, "passed": self.passed}


def _holds(value: float | None, bound: dict) -> bool:
    if value is None:
        return False
    if isinstance(value, bool):
        value = float(value)
    return ("min" not in bound or value >= bound["min"]) and ("max" not in bound or value <= bound["max"])


def evaluate(scenario: Scenario, engine: str, metrics: dict) -> list[CheckRow]:
    table = scenario.expect.get(engine, {})
    rows = []
    for key, bound in table.items():
        if key == "packages":
            continue
        rows.append(CheckRow(scenario.name, engine, key, bound, metrics.get(key), _holds(metrics.get(key), bound)))
    by_name = {p["name"]: p for p in metrics["packages"]}
    for pname, ptable in table.get("packages", {}).items():
        for metric, bound in ptable.items():
            value = by_name[pname].get(metric)
            rows.append(CheckRow(scenario.name, engine, f"{pname}.{metric}", bound, value, _holds(value, bound)))
    if metrics.get("diverged"):
        rows.append(CheckRow(scenario.name, engine, "diverged", {"max": 0}, 1.0, False))
    return rows


def format_table(rows: list[CheckRow]) -> str:
    def fmt_bound(b: dict) -> str:
        return " ".join(f"{k}={v:g}" for k, v in b.items())

    def fmt_value(v: float | None) -> str:
        return "none" if v is None else f"{float(v):.4g}"

    header = ("scenario", "engine", "metric", "bound", "measured", "result")
    body = [(r.scenario, r.engine, r.metric, fmt_bound(r.bound), fmt_value(r.measured), "pass" if r.passed else "FAIL") for r in rows]
    widths = [max(len(str(x)) for x in col) for col in zip(header, *body)] if body else [len(h) for h in header]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(row, widths)) for row in [header, *body]]
    return "\n".join(lines)


def default_scenarios(root: Path) -> list[Path]:
    return sorted(p for p in (root / "scenarios").rglob("*.toml"))
