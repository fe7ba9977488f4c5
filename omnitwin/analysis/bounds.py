"""Statistics over an ensemble's members, and the rule that turns a large fitted ensemble into
bounds for the (small) ensemble that CI runs.

Why ensembles: every run is deterministic on one machine, but floating-point rounding differs
between CPUs (BLAS kernels), and multi-package runs and the twin amplify a last-bit difference
until outcomes change (a FICA manoeuvre switches sides, a wheel loses traction, a package misses
the time budget). A bound on one run's value plus a margin is an expectation about rounding. The
members (omnitwin/scenario/members.py: starts moved within +-2 mm and +-1 degree, own noise
streams) sample that spread on purpose, and the bounds hold statistics over them.

The bound rule (stated once here, repeated in the generated file comments). Fitted: m members
(>= 32 on the ideal engine, >= 8 on the twin). Checked: an ensemble of n members (the table's
``members = n``, CI_MEMBERS by default). ALPHA = 1e-3 is the probability, per statistic, that a
healthy build's n-member ensemble falls outside its bound.

* Rates (collision rate, delivery rate): the fitted rate k/m gets its Wilson 95 % interval
  [p_lo, p_hi]; the bound is the binomial ALPHA-quantile of the rate of n members at that end
  (delivery: the largest j/n with P(X >= j | n, p_lo) >= 1 - ALPHA; collisions: the smallest j/n
  with P(X <= j | n, p_hi) >= 1 - ALPHA).
* Median, p90 (and the minimum) over n members are order statistics: the bound is that order
  statistic's (1 - ALPHA)-quantile at n (ALPHA-quantile for lower bounds: clearance), under the
  fitted members' distribution, taking the more lenient of (a) their empirical distribution and
  (b) a normal with their mean and their standard deviation raised to its 95 % upper confidence
  limit (chi-square, m - 1 degrees of freedom; the fitted ensemble's own sampling error), plus an
  absolute slack: SLACK_S for times, SLACK_M for errors, CLEARANCE_SLACK_M for clearance. Of a
  p90 or median that interpolates between two order statistics, the outer one is bounded.
* A member that never converges counts as +inf. If the fitted members make the checked
  statistic +inf with probability > ALPHA (point estimate of the fraction that never converge),
  the statistic carries no bound (the file says so); otherwise the bound is computed on the
  members that converge. An outcome never seen among m fitted members cannot be resolved below
  about 1/m: the rates' intervals carry that uncertainty, the percentiles do not.
* Claims of the paper stay claims: collision rate max 0 where the fitted members never collide
  (paper scenarios: "paper: no collision"), FSTC converges within 1 s (fstc_case*) where the
  fitted statistic meets it. Where the fitted statistic misses a claim, the bound is the rule's
  bound and the line says FINDING.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy import stats

from omnitwin.scenario.expect import DELIVERY_TOLERANCE_M
from omnitwin.scenario.schema import Scenario

ALPHA = 1e-3
CONFIDENCE = 0.95  # of the fitted ensemble's rate intervals and standard deviations
SLACK_S = 0.05
SLACK_M = 0.01
CLEARANCE_SLACK_M = 0.005
FIT_MEMBERS = {"ideal": 32, "mujoco": 8}  # minimum sizes of fitted ensembles
CI_MEMBERS = {"ideal": 4, "mujoco": 2}  # default sizes of the checked ensembles (tests, CI)
FSTC_CLAIM_S = 1.0

_QUANTILE = {"median": 0.5, "p90": 0.9, "min": 0.0}


# --- statistics -----------------------------------------------------------------------------------
def percentile(values: Sequence[float], q: float) -> float:
    """The q-th percentile (0-100), linear between order statistics (numpy's default); +inf aware."""
    x = sorted(float(v) for v in values)
    if not x:
        return math.nan
    h = q / 100.0 * (len(x) - 1)
    lo, hi = math.floor(h), math.ceil(h)
    frac = h - lo
    if frac == 0.0 or x[lo] == x[hi]:
        return x[lo]
    if math.isinf(x[hi]) or math.isinf(x[lo]):
        return math.inf
    return x[lo] + frac * (x[hi] - x[lo])


def _or_inf(v: float | None) -> float:
    return math.inf if v is None else float(v)


def run_statistics(members: Sequence[dict]) -> dict[str, float | None]:
    n = len(members)
    clear = [m["min_clearance_m"] for m in members if m.get("min_clearance_m") is not None]
    return {
        "collision_rate": sum(1 for m in members if m["collisions"] >= 1) / n,
        "min_clearance_median_m": percentile(clear, 50) if clear else None,
        "min_clearance_min_m": min(clear) if clear else None,
        "diverged_rate": sum(1 for m in members if m.get("diverged")) / n,
        "warnings_max": float(max(m.get("warnings", 0) for m in members)),
    }


def package_values(members: Sequence[dict], name: str) -> dict[str, list[float]]:
    """Per member (in order): convergence time, rms error after settling, final path error (+inf when missing)."""
    rows = [next(p for p in m["packages"] if p["name"] == name) for m in members]
    return {
        "convergence_time_s": [_or_inf(p.get("convergence_time_s")) for p in rows],
        "rms_error_after_settle_m": [_or_inf(p.get("rms_error_after_settle_m")) for p in rows],
        "final_path_error_m": [_or_inf(p.get("final_path_error_m")) for p in rows],
    }


def package_statistics(members: Sequence[dict], name: str) -> dict[str, float]:
    v = package_values(members, name)
    out = {"delivery_rate": sum(1 for e in v["final_path_error_m"] if e <= DELIVERY_TOLERANCE_M) / len(members)}
    for metric, values in v.items():
        stem, unit = metric.rsplit("_", 1)
        out[f"{stem}_median_{unit}"] = percentile(values, 50)
        out[f"{stem}_p90_{unit}"] = percentile(values, 90)
    return out


# --- bounds ---------------------------------------------------------------------------------------
def order_rank(statistic: str, n: int, upper: bool) -> int:
    """1-based rank of the order statistic that bounds `statistic` over n members (the outer one)."""
    h = _QUANTILE[statistic] * (n - 1)
    return (math.ceil(h) if upper else math.floor(h)) + 1


def wilson(k: int, m: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    z = stats.norm.ppf(0.5 + confidence / 2)
    p = k / m
    denom = 1 + z * z / m
    centre = (p + z * z / (2 * m)) / denom
    half = z * math.sqrt(p * (1 - p) / m + z * z / (4 * m * m)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


def rate_min_bound(k: int, m: int, n: int) -> float:
    """Lower bound for a rate over n members, from k of m fitted."""
    p_lo, _ = wilson(k, m)
    best = 0
    for j in range(n + 1):
        if stats.binom.sf(j - 1, n, p_lo) >= 1 - ALPHA:
            best = j
    return best / n


def rate_max_bound(k: int, m: int, n: int) -> float:
    """Upper bound for a rate over n members, from k of m fitted."""
    _, p_hi = wilson(k, m)
    for j in range(n + 1):
        if stats.binom.cdf(j, n, p_hi) >= 1 - ALPHA:
            return j / n
    return 1.0


def _sd_upper(x: np.ndarray) -> float:
    if len(x) < 2:
        return 0.0
    dof = len(x) - 1
    return float(np.std(x, ddof=1)) * math.sqrt(dof / stats.chi2.ppf(1 - CONFIDENCE, dof))


def order_statistic_max(values: Sequence[float], rank: int, n: int) -> float | None:
    """(1 - ALPHA)-quantile of the rank-th order statistic of n members drawn like `values`
    (the more lenient of the empirical and the normal model), before slack; None: +inf too likely."""
    m = len(values)
    finite = np.sort(np.array([v for v in values if math.isfinite(v)]))
    k_inf = m - len(finite)
    if k_inf and stats.binom.sf(n - rank, n, k_inf / m) > ALPHA:  # P(>= n - rank + 1 of n members are +inf)
        return None
    if not len(finite):
        return None
    empirical = float(finite[-1])
    for x in np.unique(finite):
        if stats.binom.sf(rank - 1, n, np.count_nonzero(finite <= x) / m) >= 1 - ALPHA:
            empirical = float(x)
            break
    normal = float(np.mean(finite)) + _sd_upper(finite) * stats.norm.ppf(stats.beta.ppf(1 - ALPHA, rank, n - rank + 1))
    return max(empirical, normal)


def order_statistic_min(values: Sequence[float], rank: int, n: int) -> float:
    """ALPHA-quantile of the rank-th order statistic of n members drawn like `values` (finite), before slack."""
    x = np.sort(np.asarray(values, dtype=float))
    m = len(x)
    empirical = float(x[0])
    for v in np.unique(x)[::-1]:
        if stats.binom.cdf(rank - 1, n, np.count_nonzero(x < v) / m) >= 1 - ALPHA:
            empirical = float(v)
            break
    normal = float(np.mean(x)) + _sd_upper(x) * stats.norm.ppf(stats.beta.ppf(ALPHA, rank, n - rank + 1))
    return min(empirical, normal)


def _ceil3(x: float) -> float:
    return math.ceil(round(x * 1000, 6)) / 1000


def _floor3(x: float) -> float:
    return max(0.0, math.floor(round(x * 1000, 6)) / 1000)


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


def suggest_block(scenario: Scenario, engine: str, parameter_set: str, members: Sequence[dict], n_ci: int, date: str) -> str:
    """A TOML block of bounds for an n_ci-member ensemble, fitted on `members` (metrics dicts)."""
    m = len(members)
    first, last = members[0].get("member", 0), members[-1].get("member", m - 1)
    own = parameter_set == scenario.parameter_set
    head = f"expect.{engine}" if own else f"expect.{engine}.params.{parameter_set}"
    lines = [
        f"# {engine} engine, {parameter_set} parameters: fitted on {m} members ({first}..{last}), {date}; bounds for an ensemble of",
        f"# `members` members. Rule (omnitwin/analysis/bounds.py): rates: Wilson 95 % interval, then the binomial {ALPHA:g}",
        f"# quantile at `members`; median/p90/min: that order statistic's {ALPHA:g} quantile at `members` (empirical or normal",
        f"# with the 95 % upper sd, the more lenient) + {SLACK_S:g} s / {SLACK_M:g} m / clearance {CLEARANCE_SLACK_M:g} m. Claims stay claims.",
        f"[{head}]",
        f"members = {n_ci}",
    ]
    several_bodies = len(scenario.packages) + len(scenario.obstacles) > 1
    k_coll = sum(1 for x in members if x["collisions"] >= 1)
    claim = "paper: no collision" if scenario.path.parent.name == "paper" else "required: FSTC + FICA deliver without collision"
    if not several_bodies or k_coll == 0:
        lines.append("collision_rate = { max = 0 }" + (f"  # {claim}; {k_coll} of {m} members collide" if several_bodies else ""))
    else:
        who = claim.split(":")[0]
        lines.append(f"collision_rate = {{ max = {rate_max_bound(k_coll, m, n_ci):g} }}  # FINDING: {who} says none; {k_coll} of {m} members collide")
    clear = [x["min_clearance_m"] for x in members if x.get("min_clearance_m") is not None]
    if clear:
        med = _floor3(order_statistic_min(clear, order_rank("median", n_ci, upper=False), n_ci) - CLEARANCE_SLACK_M)
        low = _floor3(order_statistic_min(clear, 1, n_ci) - CLEARANCE_SLACK_M)
        lines.append(f"min_clearance_median_m = {{ min = {med:g} }}  # fitted {_summary(clear)}")
        lines.append(f"min_clearance_min_m = {{ min = {low:g} }}")
    k_div = sum(1 for x in members if x.get("diverged"))
    lines.append(
        "diverged_rate = { max = 0 }" if not k_div else f"diverged_rate = {{ max = {rate_max_bound(k_div, m, n_ci):g} }}  # FINDING: {k_div} of {m} diverge"
    )
    worst_warnings = max(x.get("warnings", 0) for x in members)
    lines.append("warnings_max = { max = 0 }" if not worst_warnings else f"warnings_max = {{ max = {worst_warnings} }}  # FINDING: fitted maximum")
    fstc_paper_case = scenario.name.startswith("fstc_case")
    for spec in scenario.packages:
        name = spec.body.name
        if any(p.get("rms_error_m") is None for x in members for p in x["packages"] if p["name"] == name):
            continue  # a parked feed slot: nothing to bound
        values = package_values(members, name)
        lines += ["", f"[{head}.packages.{name}]"]
        delivered = sum(1 for e in values["final_path_error_m"] if e <= DELIVERY_TOLERANCE_M)
        lines.append(
            f"delivery_rate = {{ min = {rate_min_bound(delivered, m, n_ci):g} }}"
            f"  # {delivered} of {m} members deliver (final path error <= {DELIVERY_TOLERANCE_M:g} m)"
        )
        for metric, slack in (("convergence_time_s", SLACK_S), ("rms_error_after_settle_m", SLACK_M), ("final_path_error_m", SLACK_M)):
            stem, unit = metric.rsplit("_", 1)
            v = values[metric]
            for stat in ("median", "p90"):
                key = f"{stem}_{stat}_{unit}"
                fitted = f"fitted {_summary(v)}" if stat == "median" else ""
                raw = order_statistic_max(v, order_rank(stat, n_ci, upper=True), n_ci)
                claim_here = fstc_paper_case and metric == "convergence_time_s"
                if raw is None:
                    never = sum(1 for x in v if math.isinf(x))
                    note = f"# {key}: not bounded, {never} of {m} members never converge" + (" (FINDING: the paper claims within 1 s)" if claim_here else "")
                    lines.append(note + (f"; {fitted}" if fitted and never < m else ""))
                    continue
                bound = _ceil3(raw + slack)
                fitted_stat = percentile(v, 50 if stat == "median" else 90)
                if claim_here and fitted_stat <= FSTC_CLAIM_S:
                    rule = "" if bound <= FSTC_CLAIM_S else f" (the rule alone would give {bound:g})"
                    lines.append(f"{key} = {{ max = {FSTC_CLAIM_S:g} }}  # paper: FSTC converges within 1 s{rule}" + (f"; {fitted}" if fitted else ""))
                elif claim_here:
                    lines.append(f"{key} = {{ max = {bound:g} }}  # FINDING: the paper claims 1 s" + (f"; {fitted}" if fitted else ""))
                else:
                    lines.append(f"{key} = {{ max = {bound:g} }}" + (f"  # {fitted}" if fitted else ""))
    return "\n".join(lines) + "\n"
