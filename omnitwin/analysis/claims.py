"""The comparison over members: each claim as a rate on each engine, and the rule that says whether it survives.

``omnitwin compare --members N`` runs the same N members (omnitwin/scenario/members.py) on both
engines. Each member's own verdict (omnitwin/analysis/verdict.py) says, per claim (a package
*converges*, *delivers*; the run *avoids* collisions), whether each engine reached it. Here:

* Rate: k of n members reach the claim; its interval is the Wilson score 95 % interval
  (omnitwin/analysis/bounds.py: ``wilson``, the check's), with the ends pinned to exactly 0 and 1
  at k = 0 and k = n (floating point gives 0.9999999999999999 at some n).
* The survive rule (SURVIVE_RULE, implemented once in :func:`survives`): a claim the ideal engine
  makes (rate > 0) *survives* real contact when the upper end of the twin's 95 % interval is at or
  above the ideal rate's point estimate. It is the one-sided test, at 2.5 %, of "the twin reaches
  the claim at least as often as the ideal model says": the ideal rate is the claim under test, so
  it is taken as given, and the test is defined for any n, where with n = 1 it is the single-run
  verdict (1 of 1 survives; 0 of 1 has upper end 0.79 < 1 and does not).
* Continuous figures over members (distance between the engines, slip, traction demand,
  convergence time, final error): median, and p90 only when n >= P90_MIN_MEMBERS (10), the
  project's rule; with fewer members the p90 is None and the report says "n < 10".
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from omnitwin.analysis.bounds import P90_MIN_MEMBERS, percentile, wilson

INTERVAL = "Wilson score 95 %"
SURVIVE_RULE = (
    "a claim the ideal engine makes (ideal rate > 0) survives when the upper end of the twin's Wilson 95 % interval "
    "is at or above the ideal rate (one-sided, 2.5 %); with n = 1 this is the single run's verdict"
)
# Per package, for each engine: the figures summarised over members (median, p90), from fidelity.py's entries.
ENGINE_FIGURES = (
    "convergence_time_s",
    "final_error_m",
    "slip_median_m_per_s",
    "slip_p95_m_per_s",
    "traction_median_n",
    "traction_peak_ratio",
    "traction_fraction_above_limit",
)
DISTANCE_FIGURES = ("distance_rms_m", "distance_max_m", "distance_final_m")
NEVER = ("convergence_time_s",)  # None in a member means "never": +inf in the order statistics


def rate_interval(k: int, n: int) -> dict:
    """k of n members reach a claim: {"k", "n", "rate", "low", "high"}, the Wilson score 95 % interval."""
    if not 0 <= k <= n or n < 1:
        raise ValueError(f"a rate needs 0 <= k <= n and n >= 1, got k = {k}, n = {n}")
    low, high = wilson(k, n)
    return {"k": k, "n": n, "rate": k / n, "low": 0.0 if k == 0 else float(low), "high": 1.0 if k == n else float(high)}


def survives(ideal: dict, twin: dict) -> bool | None:
    """SURVIVE_RULE on two rate_interval results: None when the ideal engine never makes the claim."""
    if ideal["k"] == 0:
        return None
    return twin["high"] >= ideal["rate"]


def summary_of(values: Sequence[float | None], never_is_inf: bool = False) -> dict:
    """Median and p90 (None when fewer than P90_MIN_MEMBERS values) over members; None values are
    left out, or count as +inf (never_is_inf: a convergence that never happens)."""
    x = [math.inf if v is None else float(v) for v in values] if never_is_inf else [float(v) for v in values if v is not None]
    out: dict = {"n": len(x), "median": percentile(x, 50) if x else None}
    out["p90"] = percentile(x, 90) if len(x) >= P90_MIN_MEMBERS else None
    return out


def ensemble_claims(records: Sequence[dict], labels: Sequence[str]) -> list[dict]:
    """Per claim (in the first member's order): both engines' rates, survives, and the members the twin lost it on."""
    la, lb = labels
    keys: dict[tuple[str, str], dict] = {}
    for rec in records:
        for c in rec["verdict"]:
            entry = keys.setdefault((c["claim"], c["subject"]), {"claim": c["claim"], "subject": c["subject"], "hits": ([], []), "members": []})
            entry["members"].append(rec["member"])
            for hits, label in zip(entry["hits"], labels, strict=True):
                hits.append(bool(c[label]))
    out = []
    for entry in keys.values():
        hits_a, hits_b = entry["hits"]
        ra, rb = rate_interval(sum(hits_a), len(hits_a)), rate_interval(sum(hits_b), len(hits_b))
        lost = [m for m, a, b in zip(entry["members"], hits_a, hits_b, strict=True) if a and not b]
        out.append({"claim": entry["claim"], "subject": entry["subject"], la: ra, lb: rb, "survives": survives(ra, rb), "lost_on_members": lost})
    return out


def ensemble_packages(records: Sequence[dict], labels: Sequence[str]) -> list[dict]:
    """Per package: median and p90 over members of the distance between the engines and of each engine's figures."""
    out = []
    for i, first in enumerate(records[0]["packages"]):
        rows = [rec["packages"][i] for rec in records]
        pkg: dict = {"name": first["name"]}
        pkg |= {key: summary_of([r[key] for r in rows]) for key in DISTANCE_FIGURES}
        for label in labels:
            pkg[label] = {key: summary_of([r[label].get(key) for r in rows], key in NEVER) for key in ENGINE_FIGURES}
        out.append(pkg)
    return out


def ensemble(records: Sequence[dict], labels: Sequence[str]) -> dict:
    """The JSON's "ensemble": the rule, the interval, the claims' rates and the packages' medians/p90."""
    return {
        "n": len(records),
        "interval": INTERVAL,
        "survive_rule": SURVIVE_RULE,
        "p90_rule": f"p90 only over at least {P90_MIN_MEMBERS} members",
        "claims": ensemble_claims(records, labels),
        "packages": ensemble_packages(records, labels),
    }


def ensemble_sentence(ens: dict, labels: Sequence[str]) -> str:
    """One plain sentence on which of the ideal model's claims survive, with n."""
    la, lb = labels
    n = ens["n"]
    made = [c for c in ens["claims"] if c["survives"] is not None]
    if not made:
        return f"The {la} engine makes none of the claims checked (converges, delivers, avoids) on any of n = {n} members: nothing for {lb} to confirm."
    lost = [c for c in made if not c["survives"]]
    if not lost:
        return f"Yes (n = {n}): every claim of the {la} model ({', '.join(sorted({c['claim'] for c in made}))}) survives on {lb}."
    return f"No (n = {n}): " + "; ".join(f"{_what(c)} on {c[lb]['k']}/{c[lb]['n']} members on {lb}, {c[la]['k']}/{c[la]['n']} on {la}" for c in lost) + "."


def _what(claim: dict) -> str:
    return "the run avoids collisions" if claim["subject"] == "run" else f"{claim['subject']} {claim['claim']}"
