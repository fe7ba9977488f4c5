"""The comparison's conclusions in plain words: which claims of the reference run survive on the other.

A claim is made by run A (the ideal model) and checked on run B (real contact): a tracked package
*converges*, *delivers* (ends within the convergence tolerance of its plan's end), the run
*avoids* collisions. A stopped B run reaches none.
"""

from __future__ import annotations

from omnitwin.scenario.schema import Scenario


def verdict(comparison: dict, scenario: Scenario) -> list[dict]:
    """Each conclusion of run A (the ideal model) and whether run B (real contact) keeps it.

    Claims: a tracked package "converges" (its convergence time exists), "delivers" (it ends
    within the convergence tolerance of the end of its plan), the run "avoids" collisions (only
    when there are two bodies to collide). ``survives`` is None when A does not make the claim.
    """
    la, lb = comparison["labels"]
    runs = comparison["runs"]
    tol = scenario.convergence_tolerance_m
    claims = []
    b_stopped = runs[lb].get("aborted")

    def fmt_t(v: float | None) -> str:
        return "never" if v is None else f"at {v:.2f} s"

    for spec, pkg in zip(scenario.packages, comparison["packages"], strict=True):
        if spec.trajectory is None:
            continue
        a, b = pkg[la], pkg[lb]
        conv_a, conv_b = a["convergence_time_s"] is not None, b["convergence_time_s"] is not None and not b_stopped
        when_b = fmt_t(b["convergence_time_s"]) if not b_stopped else "never (run stopped)"
        claims.append(
            {
                "claim": "converges",
                "subject": pkg["name"],
                la: conv_a,
                lb: conv_b,
                "survives": (conv_b if conv_a else None),
                "text": f"{pkg['name']} converges {fmt_t(a['convergence_time_s'])} on {la}, {when_b} on {lb}",
                "figure": "error",
            }
        )
        fin_a = a["final_error_m"] is not None and a["final_error_m"] < tol
        fin_b = b["final_error_m"] is not None and b["final_error_m"] < tol and not b_stopped
        claims.append(
            {
                "claim": "delivers",
                "subject": pkg["name"],
                la: fin_a,
                lb: fin_b,
                "survives": (fin_b if fin_a else None),
                "text": f"{pkg['name']} ends {_m(a['final_error_m'])} from the end of its plan on {la}, {_m(b['final_error_m'])} on {lb} (tolerance {tol:g} m)",
                "figure": "paths",
            }
        )
    if runs[la].get("min_clearance_m") is not None:
        av_a = runs[la]["collisions"] == 0
        av_b = runs[lb]["collisions"] == 0 and not b_stopped
        claims.append(
            {
                "claim": "avoids",
                "subject": "run",
                la: av_a,
                lb: av_b,
                "survives": (av_b if av_a else None),
                "text": f"{runs[la]['collisions']} collision(s) and min clearance {_m(runs[la]['min_clearance_m'])} on {la}; "
                f"{runs[lb]['collisions']} collision(s) and min clearance {_m(runs[lb]['min_clearance_m'])} on {lb}",
                "figure": "error",
            }
        )
    return claims


def _m(v: float | None) -> str:
    return "-" if v is None else f"{v:.3f} m"


def verdict_sentence(comparison: dict) -> str:
    """One plain sentence on whether the reference run's conclusions survive."""
    la, lb = comparison["labels"]
    made = [c for c in comparison["verdict"] if c["survives"] is not None]
    lost = [c for c in made if not c["survives"]]
    if not made:
        return f"The {la} run reaches none of the conclusions checked (converges, delivers, avoids), so there is nothing for {lb} to confirm."
    if not lost:
        return f"Yes: every conclusion of the {la} model ({', '.join(sorted({c['claim'] for c in made}))}) survives on {lb}."
    kept = [c for c in made if c["survives"]]
    text = f"No: on {lb}, " + "; ".join(
        f"{c['subject']} no longer {c['claim'][:-1]}s" if c["subject"] != "run" else "the run no longer avoids collisions" for c in lost
    )
    if kept:
        text += "; still holding: " + ", ".join(f"{c['subject']} {c['claim']}" for c in kept)
    return text + "."
