"""The comparison's Markdown: the per-scenario report, the ``--all`` summary, and where it was measured."""

from __future__ import annotations

import os
import platform
from collections.abc import Sequence
from typing import Any

from omnitwin.analysis.bounds import P90_MIN_MEMBERS
from omnitwin.analysis.claims import DISTANCE_FIGURES, ENGINE_FIGURES, INTERVAL, SURVIVE_RULE, ensemble_sentence
from omnitwin.analysis.fidelity import DEFAULT_ENGINES
from omnitwin.analysis.verdict import verdict_sentence
from omnitwin.scenario.schema import Scenario

_PACKAGE_ROWS = (
    ("convergence time [s]", "convergence_time_s", 2),
    ("rms tracking error [m]", "rms_error_m", 3),
    ("final error [m]", "final_error_m", 3),
    ("rms path error [m]", "path_rms_error_m", 3),
    ("yaw drift [rad]", "yaw_drift_rad", 3),
    ("time with no wheel under it [s]", "time_without_wheels_s", 2),
    ("slip median [m/s]", "slip_median_m_per_s", 3),
    ("slip 95th percentile [m/s]", "slip_p95_m_per_s", 3),
    ("traction demand median [N]", "traction_median_n", 1),
    ("traction demand peak / limit [-]", "traction_peak_ratio", 2),
)
_FIGURE_TITLES = {
    "distance_rms_m": "distance between the engines, rms [m]",
    "distance_max_m": "distance between the engines, max [m]",
    "distance_final_m": "distance between the engines, final [m]",
    "convergence_time_s": "convergence time [s] (never: +inf)",
    "final_error_m": "final error [m]",
    "slip_median_m_per_s": "slip median [m/s]",
    "slip_p95_m_per_s": "slip 95th percentile [m/s]",
    "traction_median_n": "traction demand median [N]",
    "traction_peak_ratio": "traction demand peak / limit [-]",
    "traction_fraction_above_limit": "time above the friction limit [-]",
}
_CAPTIONS = {
    "paths": "XY paths of both engines over the planned trajectory (dashed).",
    "error": "Tracking error against time (and clearance, when there are bodies to collide).",
    "slip": "Slip against time (left) and traction demand over the friction limit mu_c m g (right).",
}


def machine_info() -> dict:
    """Where the numbers were measured: platform, CPU model (/proc/cpuinfo), core count."""
    cpu = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.lower().startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"platform": platform.platform(), "python": platform.python_version(), "cpu": cpu, "cores": os.cpu_count()}


def _f(v: Any, digits: int = 3) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{100 * v:.0f}%"


def _header(comparison: dict, scenario: Scenario) -> list[str]:
    la, lb = comparison["labels"]
    runs = comparison["runs"]
    machine = comparison.get("machine", {})
    other_set = f" on {la}, `{runs[lb]['parameter_set']}` on {lb}" if runs[lb]["parameter_set"] != runs[la]["parameter_set"] else ""
    mem = comparison["members"]
    return [
        f"# {comparison['scenario']}: {la} vs {lb}",
        "",
        f"{scenario.description}".strip(),
        "",
        (
            f"Parameter set `{runs[la]['parameter_set']}`{other_set}, seed {comparison['seed']}, {comparison['duration_s']:g} s, "
            f"{_member_range(mem)} (n = {mem['n']}, omnitwin/scenario/members.py); "
            "same controllers, camera and members on both engines. "
            f"Measured {comparison.get('date', '-')} on {machine.get('cpu', '-')} ({machine.get('cores', '-')} cores)."
        ),
        "",
    ]


def _shown(comparison: dict) -> int:
    """The illustration member: the one whose runs, figures and recording the comparison keeps."""
    return comparison["runs"][comparison["labels"][0]].get("member", 0)


def _member_range(mem: dict) -> str:
    first, last = mem["list"][0], mem["list"][-1]
    return f"member {first}" if first == last else f"members {first}-{last}"


def _rate(r: dict) -> str:
    return f"{r['k']}/{r['n']} = {r['rate']:.2f} [{r['low']:.2f}, {r['high']:.2f}]"


def _claims_table(comparison: dict) -> list[str]:
    """The ensemble's claims: each engine's rate with its interval, survives, the members the twin lost it on."""
    la, lb = comparison["labels"]
    ens = comparison["ensemble"]
    lines = [
        "## Does the ideal model's conclusion survive real contact?",
        "",
        ensemble_sentence(ens, (la, lb)),
        "",
        f"Rates: members reaching the claim of n = {ens['n']}, {INTERVAL} interval. Rule: {SURVIVE_RULE} (omnitwin/analysis/claims.py).",
        "",
        f"| claim | {la} rate [interval] | {lb} rate [interval] | survives | {lb} lost it on members |",
        "|---|---:|---:|---|---|",
    ]
    for c in ens["claims"]:
        status = "not claimed" if c["survives"] is None else ("yes" if c["survives"] else "**no**")
        lost = ", ".join(str(m) for m in c["lost_on_members"]) or "-"
        lines.append(f"| {c['subject']} {c['claim']} | {_rate(c[la])} | {_rate(c[lb])} | {status} | {lost} |")
    return [*lines, ""]


def _stat(s: dict, key: str, digits: int, which: str) -> str:
    v = s[which]
    if which == "p90" and v is None and s["n"] < P90_MIN_MEMBERS:
        return f"n < {P90_MIN_MEMBERS}"
    if v is None and key == "convergence_time_s" and s["n"]:
        return "never"
    return _f(v, digits)


def _figures_table(comparison: dict) -> list[str]:
    """Medians and p90 over members of the distance between the engines and of each engine's figures."""
    la, lb = comparison["labels"]
    ens = comparison["ensemble"]
    lines = [
        f"## Over the members (median, p90; n = {ens['n']})",
        "",
        f"| package | figure | {la} median | {la} p90 | {lb} median | {lb} p90 |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for pkg in ens["packages"]:
        for key in DISTANCE_FIGURES:
            s = pkg[key]
            lines.append(f"| {pkg['name']} | {_FIGURE_TITLES[key]} | {_stat(s, key, 3, 'median')} | {_stat(s, key, 3, 'p90')} | (same) | (same) |")
        for key in ENGINE_FIGURES:
            a, b = pkg[la][key], pkg[lb][key]
            cells = [_stat(x, key, 3, which) for x in (a, b) for which in ("median", "p90")]
            lines.append(f"| {pkg['name']} | {_FIGURE_TITLES[key]} | " + " | ".join(cells) + " |")
    return [*lines, ""]


def _conclusions(comparison: dict, figures: dict[str, str]) -> list[str]:
    la, lb = comparison["labels"]
    runs = comparison["runs"]
    lines = [f"## Member {_shown(comparison)}, the illustration (n = 1)", "", verdict_sentence(comparison), ""]
    for c in comparison["verdict"]:
        status = "not claimed by the ideal run" if c["survives"] is None else ("survives" if c["survives"] else "**does not survive**")
        fig = figures.get(c["figure"])
        lines.append(f"- {c['subject']} {c['claim']}: {status}. {c['text']}." + (f" See [{c['figure']}]({fig})." if fig else ""))
    for label in (la, lb):
        if runs[label].get("aborted"):
            lines.append(f"- The {label} run stopped: {runs[label]['aborted']}.")
    lines.append("")
    for pkg in comparison["packages"]:
        a, b = pkg[la], pkg[lb]
        why = (
            f"{pkg['name']}: the {la} run asks the wheels for more force than friction can give (mu_c m g = {a['traction_limit_n']:.1f} N) "
            f"{_pct(a['traction_fraction_above_limit'])} of the time (peak {_f(a['traction_peak_ratio'], 1)}x); "
            f"on {lb} the package slips by {_f(b['slip_median_m_per_s'])} m/s (median), {_f(b['slip_p95_m_per_s'])} m/s (95th percentile), "
            f"and the two engines' positions differ by {_f(pkg['distance_rms_m'])} m RMS, {_f(pkg['distance_max_m'])} m at most."
        )
        lines += [why + (f" See [slip]({figures['slip']})." if "slip" in figures else ""), ""]
    return lines


def _package_table(comparison: dict) -> list[str]:
    la, lb = comparison["labels"]
    lines = [f"## Per package, member {_shown(comparison)}", "", f"| package | metric | {la} | {lb} |", "|---|---|---:|---:|"]
    for pkg in comparison["packages"]:
        a, b, name = pkg[la], pkg[lb], pkg["name"]
        lines.append(f"| {name} | distance between the two runs [m] | rms {_f(pkg['distance_rms_m'])} | max {_f(pkg['distance_max_m'])} |")
        lines += [f"| {name} | {title} | {_f(a.get(key), digits)} | {_f(b.get(key), digits)} |" for title, key, digits in _PACKAGE_ROWS]
        lines.append(f"| {name} | time above the friction limit | {_pct(a['traction_fraction_above_limit'])} | {_pct(b['traction_fraction_above_limit'])} |")
        if "traction_wheel_side_fraction_above_limit" in a:
            wa, wb = a.get("traction_wheel_side_fraction_above_limit"), b.get("traction_wheel_side_fraction_above_limit")
            lines.append(f"| {name} | same, force from wheel currents (eq. 3) | {_pct(wa)} | {_pct(wb)} |")
    return lines


def _run_table(comparison: dict) -> list[str]:
    la, lb = comparison["labels"]
    ra, rb = comparison["runs"][la], comparison["runs"][lb]
    return [
        "",
        f"## Run, member {_shown(comparison)}",
        "",
        f"| metric | {la} | {lb} |",
        "|---|---:|---:|",
        f"| min clearance [m] | {_f(ra['min_clearance_m'])} | {_f(rb['min_clearance_m'])} |",
        f"| collisions | {_f(ra['collisions'])} | {_f(rb['collisions'])} |",
        f"| wall time [s] | {_f(ra['metrics'].get('wall_time_s'), 2)} | {_f(rb['metrics'].get('wall_time_s'), 2)} |",
        f"| stopped | {ra['aborted'] or 'no'} | {rb['aborted'] or 'no'} |",
        "",
    ]


def report_markdown(comparison: dict, figures: dict[str, str], scenario: Scenario) -> str:
    """The per-scenario report: comparison (from compare_results), figures {key: file name}, the scenario run."""
    lb = comparison["labels"][1]
    lines = _header(comparison, scenario) + _claims_table(comparison) + _figures_table(comparison)
    lines += _conclusions(comparison, figures) + _package_table(comparison) + _run_table(comparison)
    lines += [f"## Figures, member {_shown(comparison)}", ""]
    for key, fig in figures.items():
        lines += [f"{_CAPTIONS.get(key, key)}", "", f"![{key}]({fig})", ""]
    slip_sources = sorted({pkg[lb]["slip_source"] for pkg in comparison["packages"]})
    lines += [
        "## How the numbers are made",
        "",
        (
            f"Slip on {lb}: {', '.join(slip_sources)}. Traction demand: |m a + mu v + roller drag| of the true motion, "
            "against mu_c m g (see omnitwin/analysis/fidelity.py). Distance: between the two engines' true package centres at the same control steps."
        ),
        "",
    ]
    return "\n".join(lines)


def _med(s: dict, key: str, digits: int) -> str:
    """Median, with the p90 in brackets where there is one."""
    text = _stat(s, key, digits, "median")
    return text if s["p90"] is None else f"{text} ({_stat(s, key, digits, 'p90')})"


def _sizes(rows: Sequence[tuple[str, dict, str]]) -> str:
    found = dict.fromkeys((pset, c["members"]["n"], _member_range(c["members"])) for pset, c, _ in rows)  # first-seen order
    return "; ".join(f"{pset}: {r} (n = {n})" for pset, n, r in found) or "no members"


def summary_markdown(rows: Sequence[tuple[str, dict, str]], date: str, machine: dict) -> str:
    """The ``--all`` tables. rows: (parameter set, comparison, link to its report); machine: as machine_info()."""
    la, lb = rows[0][1]["labels"] if rows else DEFAULT_ENGINES
    lines = [
        "# omnitwin compare --all",
        "",
        f"Measured {date} on {machine['platform']}, CPU {machine['cpu']}, {machine['cores']} cores (Python {machine['python']}); "
        f"{_sizes(rows)} of each scenario, the same on both engines.",
        "",
        "## Claims",
        "",
        f"Rates: members reaching the claim, {INTERVAL} interval. Rule: {SURVIVE_RULE} (omnitwin/analysis/claims.py).",
        "",
        f"| scenario | params | claim | {la} rate [interval] | {lb} rate [interval] | survives | report |",
        "|---|---|---|---:|---:|---|---|",
    ]
    for pset, c, link in rows:
        for claim in c["ensemble"]["claims"]:
            status = "not claimed" if claim["survives"] is None else ("yes" if claim["survives"] else "**no**")
            lines.append(
                f"| {c['scenario']} | {pset} | {claim['subject']} {claim['claim']} | {_rate(claim[la])} | {_rate(claim[lb])} | {status} | [report]({link}) |"
            )
    lines += [
        "",
        f"## Per package: median over the members (p90 in brackets where n >= {P90_MIN_MEMBERS})",
        "",
        f"| scenario | params | package | n | conv. {la} [s] | conv. {lb} [s] | distance rms [m] | distance max [m] | slip {lb} median [m/s] | "
        f"time over friction limit ({la}) | report |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for pset, c, link in rows:
        for pkg in c["ensemble"]["packages"]:
            a, b = pkg[la], pkg[lb]
            lines.append(
                f"| {c['scenario']} | {pset} | {pkg['name']} | {c['ensemble']['n']} | {_med(a['convergence_time_s'], 'convergence_time_s', 2)} | "
                f"{_med(b['convergence_time_s'], 'convergence_time_s', 2)} | {_med(pkg['distance_rms_m'], '', 3)} | {_med(pkg['distance_max_m'], '', 3)} | "
                f"{_med(b['slip_median_m_per_s'], '', 3)} | {_med(a['traction_fraction_above_limit'], '', 2)} | [report]({link}) |"
            )
    return "\n".join(lines) + "\n"
