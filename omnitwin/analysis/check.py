"""Regression check: run scenarios and hold their metrics to the files' [expect] bounds."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from omnitwin.scenario.schema import Scenario


@dataclass(frozen=True)
class CheckRow:
    scenario: str
    engine: str
    parameter_set: str
    metric: str  # "collisions" or "P1.convergence_time_s"
    bound: dict
    measured: float | None
    passed: bool

    def as_dict(self) -> dict:
        return {
            "scenario": self.scenario,
            "engine": self.engine,
            "parameter_set": self.parameter_set,
            "metric": self.metric,
            "bound": self.bound,
            "measured": self.measured,
            "passed": self.passed,
        }


def _holds(value: float | None, bound: dict) -> bool:
    if value is None:
        return False
    if isinstance(value, bool):
        value = float(value)
    return ("min" not in bound or value >= bound["min"]) and ("max" not in bound or value <= bound["max"])


def expectation_table(scenario: Scenario, engine: str, parameter_set: str) -> dict | None:
    """The bounds for one engine and parameter set, or None when the file sets none."""
    table = scenario.expect.get(engine)
    if table is None:
        return None
    if parameter_set == scenario.parameter_set:
        return {k: v for k, v in table.items() if k != "params"}
    return table.get("params", {}).get(parameter_set)


def parameter_sets_expected(scenario: Scenario, engine: str) -> list[str]:
    table = scenario.expect.get(engine)
    if table is None:
        return []
    return [scenario.parameter_set] + [p for p in table.get("params", {}) if p != scenario.parameter_set]


def evaluate(scenario: Scenario, engine: str, metrics: dict, parameter_set: str | None = None) -> list[CheckRow]:
    pset = parameter_set or scenario.parameter_set
    table = expectation_table(scenario, engine, pset) or {}
    rows = []
    for key, bound in table.items():
        if key == "packages":
            continue
        rows.append(CheckRow(scenario.name, engine, pset, key, bound, metrics.get(key), _holds(metrics.get(key), bound)))
    by_name = {p["name"]: p for p in metrics["packages"]}
    for pname, ptable in table.get("packages", {}).items():
        for metric, bound in ptable.items():
            value = by_name[pname].get(metric)
            rows.append(CheckRow(scenario.name, engine, pset, f"{pname}.{metric}", bound, value, _holds(value, bound)))
    if metrics.get("diverged"):
        rows.append(CheckRow(scenario.name, engine, pset, "diverged", {"max": 0}, 1.0, False))
    return rows


def format_table(rows: list[CheckRow]) -> str:
    def fmt_bound(b: dict) -> str:
        return " ".join(f"{k}={v:g}" for k, v in b.items())

    def fmt_value(v: float | None) -> str:
        return "none" if v is None else f"{float(v):.4g}"

    header = ("scenario", "engine", "params", "metric", "bound", "measured", "result")
    body = [(r.scenario, r.engine, r.parameter_set, r.metric, fmt_bound(r.bound), fmt_value(r.measured), "pass" if r.passed else "FAIL") for r in rows]
    widths = [max(len(str(x)) for x in col) for col in zip(header, *body, strict=False)] if body else [len(h) for h in header]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(row, widths, strict=False)) for row in [header, *body]]
    return "\n".join(lines)


def default_scenarios(root: Path) -> list[Path]:
    return sorted(p for p in (root / "scenarios").rglob("*.toml"))


# Margins for suggested bounds: room for benign numerical change (BLAS, MuJoCo patch releases),
# far tighter than a regression anyone would care about.
TIME_MARGIN_S = 0.15
ERROR_MARGIN_REL = 0.25
ERROR_MARGIN_ABS_M = 0.01
CLEARANCE_KEEP = 0.5


def suggest_expectations(scenario: Scenario, engine: str, metrics: dict, parameter_set: str, date: str) -> str:
    """A TOML block of bounds from one measured run: the measured value plus the margins above.

    Where the paper makes a claim (FSTC converges within 1 s; no collision), the claim is the
    bound when the run meets it; when it does not, the bound is the measured value and the line
    says FINDING, so the disagreement stays visible in the file.
    """
    own = parameter_set == scenario.parameter_set
    head = f"[expect.{engine}]" if own else f"[expect.{engine}.params.{parameter_set}]"
    lines = [
        f"# {engine} engine, {parameter_set} parameters: measured {date}. Margins: times +{TIME_MARGIN_S:g} s, errors",
        f"# +{ERROR_MARGIN_REL:.0%} +{ERROR_MARGIN_ABS_M:g} m, clearance x{CLEARANCE_KEEP:g}: room for benign numerical change only.",
        head,
    ]
    several_bodies = len(scenario.packages) + len(scenario.obstacles) > 1
    collisions = metrics["collisions"]
    claim = "paper: no collision" if scenario.path.parent.name == "paper" else "required: FSTC + FICA deliver without collision"
    if several_bodies and collisions == 0:
        lines.append(f"collisions = {{ max = 0 }}  # {claim}")
    elif several_bodies:
        lines.append(f"collisions = {{ max = {collisions} }}  # FINDING: {claim.split(':')[0]} says none; measured {collisions}")
    else:
        lines.append("collisions = { max = 0 }")
    if metrics["min_clearance_m"] is not None:
        lines.append(f"min_clearance_m = {{ min = {round(CLEARANCE_KEEP * metrics['min_clearance_m'], 3)} }}  # measured {metrics['min_clearance_m']:.3f}")
    lines.append("diverged = { max = 0 }")
    lines.append("warnings = { max = 0 }")
    fstc_paper_case = scenario.name.startswith("fstc_case")
    for p in metrics["packages"]:
        if p.get("rms_error_m") is None:
            continue
        sub = f"{head[:-1]}.packages.{p['name']}]"
        lines += ["", sub]
        c = p["convergence_time_s"]
        if c is not None:
            if fstc_paper_case and c <= 1.0:
                lines.append(f"convergence_time_s = {{ max = 1.0 }}  # paper: FSTC converges within 1 s; measured {c:.2f}")
            elif fstc_paper_case:
                lines.append(f"convergence_time_s = {{ max = {round(c + TIME_MARGIN_S, 2)} }}  # measured {c:.2f}. FINDING: the paper claims 1 s")
            else:
                lines.append(f"convergence_time_s = {{ max = {round(c + TIME_MARGIN_S, 2)} }}  # measured {c:.2f}")
        elif fstc_paper_case:
            lines.append("# FINDING: does not converge within the run (paper: within 1 s)")
        for key in ("rms_error_after_settle_m", "final_path_error_m", "path_rms_error_m"):
            v = p.get(key)
            if v is not None:
                lines.append(f"{key} = {{ max = {round(v * (1 + ERROR_MARGIN_REL) + ERROR_MARGIN_ABS_M, 3)} }}  # measured {v:.3f}")
    return "\n".join(lines) + "\n"
