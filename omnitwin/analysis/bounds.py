"""Statistics over an ensemble's members, and the rule that turns a large fitted ensemble into
bounds for the (small) ensemble that CI runs.

Why ensembles: every run is deterministic on one machine, but floating-point rounding differs
between CPUs (BLAS kernels), and multi-package runs and the twin amplify a last-bit difference
until outcomes change (a FICA manoeuvre switches sides, a wheel loses traction, a package misses
the time budget). A bound on one run's value plus a margin is an expectation about rounding. The
members (omnitwin/scenario/members.py: starts moved within +-2 mm and +-1 degree, own noise
streams) sample that spread on purpose, and the bounds hold statistics over them.

The bound rule (stated once here, summarised in each generated block). Fitted: m members (>= 32
on both engines; FIT_MEMBERS). Checked: an ensemble of n members (the table's ``members = n``,
CI_MEMBERS by default: 4 on both engines). ALPHA = 1e-3 is the probability, per statistic, that a
healthy build's n-member ensemble falls outside its bound.

* Only statistics that n members can estimate are bounded: rates and medians; a p90 (and the
  clearance minimum) only when n >= P90_MIN_MEMBERS (10). A p90 of 4 members is their maximum.
* Rates (collision, divergence, delivery): the fitted rate k/m gets its Wilson 95 % interval
  [p_lo, p_hi]; the bound is the binomial ALPHA-quantile of the rate of n members at that end.
* The median of n (and a p90 or minimum) is an order statistic: rank r of n, the outer one where
  it interpolates (the median of 4 is bounded through its 3rd member from below, or its 2nd for a
  lower bound). Its bound is the more lenient of
  (a) distribution-free: the smallest fitted order statistic Y(k) of m with
      P(X(r:n) > Y(k:m)) <= ALPHA; for exchangeable members that probability is exact for any
      continuous distribution (the number of the n new members below Y(k:m) is
      beta-binomial(n, k, m + 1 - k)), and so it carries the fitted ensemble's own sampling error.
      When no k <= m reaches ALPHA (the median of 4 needs m > 100), Y(m), the fitted maximum;
  (b) a normal with the fitted mean and the standard deviation at its 95 % upper confidence limit
      (chi-square, m - 1 degrees of freedom): the ALPHA-quantile of its rank-r order statistic;
  plus an absolute slack: SLACK_S for times, SLACK_M for errors, CLEARANCE_SLACK_M for clearance.
  Each generated line states the distribution-free false-alarm probability of its bound
  ("df-risk"): what remains if the normal model is wrong.
* A member that never converges counts as +inf. If the fitted members make the checked statistic
  +inf with probability > ALPHA (binomial, point estimate of the fraction that never converge),
  the statistic carries no bound (the file says so).
* No bound that cannot fail: a rate bound that every outcome meets (min 0, max 1), or a clearance
  bound <= 0, is left out and the file says why (omnitwin/scenario/expect.py: cannot_fail).
* Power: each line states the smallest shift of the statistic (every member's value moved by the
  same amount; for a rate, the member probability moved) that n members detect with probability
  >= 1 - ALPHA, under the same models.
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

ALPHA = 1e-3
CONFIDENCE = 0.95  # of the fitted ensemble's rate intervals and standard deviations
SLACK_S = 0.05
SLACK_M = 0.01
CLEARANCE_SLACK_M = 0.005
FIT_MEMBERS = {"ideal": 32, "mujoco": 32}  # minimum sizes of fitted ensembles (suggest-expect's default)
CI_MEMBERS = {"ideal": 4, "mujoco": 4}  # default sizes of the checked ensembles (tests, CI)
P90_MIN_MEMBERS = 10  # a p90 (and the clearance minimum) is bounded only over at least this many members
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
    contested = [m["contested_wheel_agreement"] for m in members if m.get("contested_wheel_agreement") is not None]
    return {
        "collision_rate": sum(1 for m in members if m["collisions"] >= 1) / n,
        "min_clearance_median_m": percentile(clear, 50) if clear else None,
        "min_clearance_min_m": min(clear) if clear else None,
        "diverged_rate": sum(1 for m in members if m.get("diverged")) / n,
        "warnings_max": float(max(m.get("warnings", 0) for m in members)),
        "contested_wheel_agreement_median": percentile(contested, 50) if contested else None,
    }


def package_values(members: Sequence[dict], name: str) -> dict[str, list[float]]:
    """Per member (in order): convergence time, rms error after settling, final path error (+inf when missing)."""
    rows = [next(p for p in m["packages"] if p["name"] == name) for m in members]
    return {
        "convergence_time_s": [_or_inf(p.get("convergence_time_s")) for p in rows],
        "rms_error_after_settle_m": [_or_inf(p.get("rms_error_after_settle_m")) for p in rows],
        "final_path_error_m": [_or_inf(p.get("final_path_error_m")) for p in rows],
    }


def package_agreement(members: Sequence[dict], name: str) -> list[float] | None:
    """Per member (in order): the package's wheel_agreement; None when a member lacks it."""
    rows = [next(p for p in m["packages"] if p["name"] == name) for m in members]
    values = [p.get("wheel_agreement") for p in rows]
    return None if any(v is None for v in values) else [float(v) for v in values]


def package_statistics(members: Sequence[dict], name: str) -> dict[str, float]:
    v = package_values(members, name)
    out = {"delivery_rate": sum(1 for e in v["final_path_error_m"] if e <= DELIVERY_TOLERANCE_M) / len(members)}
    for metric, values in v.items():
        stem, unit = metric.rsplit("_", 1)
        out[f"{stem}_median_{unit}"] = percentile(values, 50)
        out[f"{stem}_p90_{unit}"] = percentile(values, 90)
    agreement = package_agreement(members, name)
    out["wheel_agreement_median"] = percentile(agreement, 50) if agreement is not None else math.nan
    return out


# --- bounds ---------------------------------------------------------------------------------------
def estimable(n: int) -> tuple[str, ...]:
    """The order statistics an n-member ensemble can estimate (and so may be bounded)."""
    return ("median", "p90") if n >= P90_MIN_MEMBERS else ("median",)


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


def df_risk_above(k: int, m: int, n: int, rank: int) -> float:
    """P(the rank-th smallest of n new members exceeds the k-th smallest of m fitted ones), for
    exchangeable members of any continuous distribution (fewer than `rank` new members lie below
    Y(k:m); that count is beta-binomial(n, k, m + 1 - k)). k = 0: 1."""
    return 1.0 if k <= 0 else float(stats.betabinom.cdf(rank - 1, n, k, m + 1 - k))


def df_risk_below(k: int, m: int, n: int, rank: int) -> float:
    """P(the rank-th smallest of n new members lies below the k-th largest of m fitted ones)."""
    return 1.0 if k <= 0 else df_risk_above(k, m, n, n + 1 - rank)


def order_statistic_max(values: Sequence[float], rank: int, n: int) -> float | None:
    """Upper bound (before slack) of the rank-th order statistic of n members drawn like `values`:
    the more lenient of the distribution-free order statistic and the normal model (module
    docstring); None: +inf too likely."""
    m = len(values)
    finite = np.sort(np.array([v for v in values if math.isfinite(v)]))
    k_inf = m - len(finite)
    if k_inf and stats.binom.sf(n - rank, n, k_inf / m) > ALPHA:  # P(>= n - rank + 1 of n members are +inf)
        return None
    if not len(finite):
        return None
    k = next((k for k in range(1, len(finite) + 1) if df_risk_above(k, m, n, rank) <= ALPHA), len(finite))
    empirical = float(finite[k - 1])
    normal = float(np.mean(finite)) + _sd_upper(finite) * stats.norm.ppf(stats.beta.ppf(1 - ALPHA, rank, n - rank + 1))
    return max(empirical, normal)


def order_statistic_min(values: Sequence[float], rank: int, n: int) -> float:
    """Lower bound (before slack) of the rank-th order statistic of n members drawn like `values`
    (finite): the more lenient of the distribution-free order statistic and the normal model."""
    x = np.sort(np.asarray(values, dtype=float))
    m = len(x)
    k = next((k for k in range(1, m + 1) if df_risk_below(k, m, n, rank) <= ALPHA), m)
    empirical = float(x[m - k])
    normal = float(np.mean(x)) + _sd_upper(x) * stats.norm.ppf(stats.beta.ppf(ALPHA, rank, n - rank + 1))
    return min(empirical, normal)


def df_risk_of_max_bound(values: Sequence[float], bound: float, rank: int, n: int) -> float:
    """The distribution-free false-alarm probability of an upper bound on the rank-th of n."""
    return df_risk_above(sum(1 for v in values if v <= bound), len(values), n, rank)


def df_risk_of_min_bound(values: Sequence[float], bound: float, rank: int, n: int) -> float:
    """The distribution-free false-alarm probability of a lower bound on the rank-th of n."""
    return df_risk_below(sum(1 for v in values if v >= bound), len(values), n, rank)


# --- power ----------------------------------------------------------------------------------------
def shift_detected_above(values: Sequence[float], bound: float, n: int) -> float:
    """Smallest shift d such that n members, each value moved up by d, put their median above an
    upper `bound` with probability >= 1 - ALPHA (the median of n exceeds the bound when its lower
    middle member does; the same models as the bound, at the other end)."""
    finite = [v for v in values if math.isfinite(v)]
    return max(0.0, bound - order_statistic_min(finite, order_rank("median", n, upper=False), n)) if finite else 0.0


def shift_detected_below(values: Sequence[float], bound: float, n: int) -> float:
    """Smallest shift d such that n members, each value moved down by d, put their median below a
    lower `bound` with probability >= 1 - ALPHA."""
    top = order_statistic_max(values, order_rank("median", n, upper=True), n)
    return math.inf if top is None else max(0.0, top - bound)


def _solve_rate(f, lo: float, hi: float) -> float:
    """The p in [lo, hi] where the increasing function f crosses 0 (bisection)."""
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    return (lo + hi) / 2


def rate_detected_below(bound: float, n: int) -> float:
    """The largest member probability at which n members fall below a rate's lower bound with
    probability >= 1 - ALPHA."""
    j = round(bound * n)  # failing: fewer than j of n
    return _solve_rate(lambda p: (1 - ALPHA) - stats.binom.cdf(j - 1, n, p), 0.0, 1.0)


def rate_detected_above(bound: float, n: int) -> float:
    """The smallest member probability at which n members exceed a rate's upper bound with
    probability >= 1 - ALPHA."""
    j = round(bound * n)  # failing: more than j of n
    return _solve_rate(lambda p: stats.binom.sf(j, n, p) - (1 - ALPHA), 0.0, 1.0)
