"""The generated [expect] block: bounds for an n-member ensemble from a large fitted ensemble.

The rule is omnitwin/analysis/bounds.py's (its docstring states it in full); this module writes it
out as TOML, one line per bound, each with what it was fitted on, its distribution-free
false-alarm probability ("df-risk") and its power (the smallest shift n members detect with
probability >= 1 - ALPHA). A bound that could not fail is not written: the line says why.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from omnitwin.analysis.bounds import (
    ALPHA,
    CLEARANCE_SLACK_M,
    FSTC_CLAIM_S,
    P90_MIN_MEMBERS,
    SLACK_M,
    SLACK_S,
    df_risk_of_max_bound,
    df_risk_of_min_bound,
    estimable,
    order_rank,
    order_statistic_max,
    order_statistic_min,
    package_agreement,
    package_values,
    percentile,
    rate_detected_above,
    rate_detected_below,
    rate_max_bound,
    rate_min_bound,
    shift_detected_above,
    shift_detected_below,
)
from omnitwin.scenario.expect import DELIVERY_TOLERANCE_M, cannot_fail
from omnitwin.scenario.schema import Scenario

AGREEMENT_SLACK = 0.005  # of a wheel_agreement fraction


def _ceil3(x: float) -> float:
    return math.ceil(round(x * 1000, 6)) / 1000


def _floor3(x: float) -> float:
    return math.floor(round(x * 1000, 6)) / 1000


def _g(x: float) -> str:
    return "inf" if math.isinf(x) else f"{x:.3f}"


def _summary(values: Sequence[float]) -> str:
    finite = [v for v in values if math.isfinite(v)]
    never = len(values) - len(finite)
    text = f"median {_g(percentile(values, 50))}, p90 {_g(percentile(values, 90))}"
    if finite:
        text += f", range {min(finite):.3f}-{max(finite):.3f}"
    if never:
        text += f", {never} of {len(values)} +inf"
    return text


def _risk(p: float) -> str:
    return f"df-risk {p:.2g}"


def header(engine: str, parameter_set: str, members: Sequence[dict], n_ci: int, date: str) -> list[str]:
    m = len(members)
    first, last = members[0].get("member", 0), members[-1].get("member", m - 1)
    p90 = "" if n_ci >= P90_MIN_MEMBERS else f"; no p90 (fewer than {P90_MIN_MEMBERS} members)"
    return [
        f"# {engine} engine, {parameter_set} parameters: fitted on {m} members ({first}..{last}), {date}; bounds for {n_ci} members{p90}.",
        f"# Rule (omnitwin/analysis/bounds.py), false alarm {ALPHA:g} per statistic: rates: Wilson 95 % interval, then the binomial",
        f"# quantile at {n_ci}; median of {n_ci}: its outer order statistic's {ALPHA:g} quantile (distribution-free beta-binomial",
        "# over the fitted order statistics, or a normal with the 95 % upper sd: the more lenient)",
        f"# + {SLACK_S:g} s / {SLACK_M:g} m / clearance {CLEARANCE_SLACK_M:g} m / agreement {AGREEMENT_SLACK:g}.",
        f"# df-risk: the false-alarm probability without the normal model. power: the smallest shift {n_ci} members detect with P >= {1 - ALPHA:g}.",
    ]


def rate_line(key: str, side: str, k: int, m: int, n: int, note: str) -> str:
    """A rate bound (side "min" or "max") from k of m fitted, or why there is none."""
    bound = rate_min_bound(k, m, n) if side == "min" else rate_max_bound(k, m, n)
    if reason := cannot_fail(key, {side: bound}):
        return f"# {key}: not bounded: {note}; the rule's bound for {n} members ({side} {bound:g}) cannot fail ({reason})"
    if side == "min":
        power = f"power: fails with P >= {1 - ALPHA:g} once the member rate is <= {rate_detected_below(bound, n):.2g}"
    else:
        power = f"power: fails with P >= {1 - ALPHA:g} once the member rate is >= {rate_detected_above(bound, n):.2g}"
    return f"{key} = {{ {side} = {bound:g} }}  # {note}; {power}"


def upper_line(key: str, values: Sequence[float], n: int, slack: float, unit: str, claim: float | None = None) -> str:
    """An upper bound on the median (or p90) of n of `values`, or why there is none."""
    stat = "p90" if "_p90_" in key else "median"
    rank = order_rank(stat, n, upper=True)
    raw = order_statistic_max(values, rank, n)
    if raw is None:
        never = sum(1 for x in values if math.isinf(x))
        finding = " (FINDING: the paper claims within 1 s)" if claim is not None else ""
        return f"# {key}: not bounded, {never} of {len(values)} members never converge{finding}; fitted {_summary(values)}"
    bound = _ceil3(raw + slack)
    note = f"fitted {_summary(values)}"
    if claim is not None:
        if percentile(values, 50 if stat == "median" else 90) <= claim:
            note = f"paper: FSTC converges within 1 s{'' if bound <= claim else f' (the rule alone would give {bound:g})'}; {note}"
            bound = claim
        else:
            note = f"FINDING: the paper claims 1 s; {note}"
    risk = _risk(df_risk_of_max_bound(values, bound, rank, n))
    return f"{key} = {{ max = {bound:g} }}  # {note}; {risk}; power: +{shift_detected_above(values, bound, n):.3g} {unit}"


def lower_line(key: str, values: Sequence[float], n: int, slack: float, unit: str) -> str:
    """A lower bound on the median (or minimum) of n of `values` (finite), or why there is none."""
    rank = order_rank("min" if key.endswith("_min_m") else "median", n, upper=False)
    bound = _floor3(order_statistic_min(values, rank, n) - slack)
    fitted = f"fitted {_summary(values)}"
    if reason := cannot_fail(key, {"min": bound}):
        return f"# {key}: not bounded: the rule's bound (min {bound:g}) cannot fail ({reason}); {fitted}"
    risk = _risk(df_risk_of_min_bound(values, bound, rank, n))
    return f"{key} = {{ min = {bound:g} }}  # {fitted}; {risk}; power: -{shift_detected_below(values, bound, n):.3g}{unit}"


def clearance_lines(clear: Sequence[float], n: int) -> list[str]:
    stats_here = ("median", "min") if n >= P90_MIN_MEMBERS else ("median",)
    return [lower_line(f"min_clearance_{stat}_m", clear, n, CLEARANCE_SLACK_M, " m") for stat in stats_here]


def run_lines(scenario: Scenario, members: Sequence[dict], n: int) -> list[str]:
    m = len(members)
    lines = []
    several_bodies = len(scenario.packages) + len(scenario.obstacles) > 1
    k_coll = sum(1 for x in members if x["collisions"] >= 1)
    claim = "paper: no collision" if scenario.path.parent.name == "paper" else "required: no collision"
    if not several_bodies or k_coll == 0:
        note = f"{claim}; {k_coll} of {m} members collide" if several_bodies else "one body"
        power = f"power: fails with P >= {1 - ALPHA:g} once the member rate is >= {rate_detected_above(0, n):.2g}"
        lines.append(f"collision_rate = {{ max = 0 }}  # {note}; {power}")
    else:
        lines.append(rate_line("collision_rate", "max", k_coll, m, n, f"FINDING: {claim.split(':')[0]} says none; {k_coll} of {m} members collide"))
    clear = [x["min_clearance_m"] for x in members if x.get("min_clearance_m") is not None]
    if clear:
        lines += clearance_lines(clear, n)
    contested = [c for x in members if (c := x.get("contested_wheel_agreement")) is not None]
    if len(contested) == len(members):  # every fitted member had wheels under two measured footprints
        lines.append(lower_line("contested_wheel_agreement_median", contested, n, AGREEMENT_SLACK, ""))
    k_div = sum(1 for x in members if x.get("diverged"))
    lines.append("diverged_rate = { max = 0 }" if not k_div else rate_line("diverged_rate", "max", k_div, m, n, f"FINDING: {k_div} of {m} diverge"))
    worst_warnings = max(x.get("warnings", 0) for x in members)
    lines.append("warnings_max = { max = 0 }" if not worst_warnings else f"warnings_max = {{ max = {worst_warnings} }}  # FINDING: fitted maximum")
    return lines


def package_lines(scenario: Scenario, name: str, members: Sequence[dict], n: int) -> list[str]:
    m = len(members)
    values = package_values(members, name)
    delivered = sum(1 for e in values["final_path_error_m"] if e <= DELIVERY_TOLERANCE_M)
    note = f"{delivered} of {m} members deliver (final path error <= {DELIVERY_TOLERANCE_M:g} m)"
    lines = [rate_line("delivery_rate", "min", delivered, m, n, note)]
    fstc_paper_case = scenario.name.startswith("fstc_case")
    for metric, slack in (("convergence_time_s", SLACK_S), ("rms_error_after_settle_m", SLACK_M), ("final_path_error_m", SLACK_M)):
        stem, unit = metric.rsplit("_", 1)
        claim = FSTC_CLAIM_S if fstc_paper_case and metric == "convergence_time_s" else None
        for stat in estimable(n):
            lines.append(upper_line(f"{stem}_{stat}_{unit}", values[metric], n, slack, unit, claim))
    agreement = package_agreement(members, name)
    if agreement is not None:  # members fitted before the metric existed carry none
        lines.append(lower_line("wheel_agreement_median", agreement, n, AGREEMENT_SLACK, ""))
    return lines


def suggest_block(scenario: Scenario, engine: str, parameter_set: str, members: Sequence[dict], n_ci: int, date: str) -> str:
    """A TOML block of bounds for an n_ci-member ensemble, fitted on `members` (metrics dicts)."""
    own = parameter_set == scenario.parameter_set
    head = f"expect.{engine}" if own else f"expect.{engine}.params.{parameter_set}"
    lines = [*header(engine, parameter_set, members, n_ci, date), f"[{head}]", f"members = {n_ci}", *run_lines(scenario, members, n_ci)]
    for spec in scenario.packages:
        name = spec.body.name
        if any(p.get("rms_error_m") is None for x in members for p in x["packages"] if p["name"] == name):
            continue  # a parked feed slot: nothing to bound
        lines += ["", f"[{head}.packages.{name}]", *package_lines(scenario, name, members, n_ci)]
    return "\n".join(lines) + "\n"
