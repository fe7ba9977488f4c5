"""The comparison's Markdown: the per-scenario report, the ``--all`` summary, and where it was measured."""

from __future__ import annotations

import os
import platform
from collections.abc import Sequence
from typing import Any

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
    return [
        f"# {comparison['scenario']}: {la} vs {lb}",
        "",
        f"{scenario.description}".strip(),
        "",
        (
            f"Parameter set `{runs[la]['parameter_set']}`{other_set}, seed {comparison['seed']}, {comparison['duration_s']:g} s; "
            "same controllers and camera on both engines. "
            f"Measured {comparison.get('date', '-')} on {machine.get('cpu', '-')} ({machine.get('cores', '-')} cores)."
        ),
        "",
    ]


def _conclusions(comparison: dict, figures: dict[str, str]) -> list[str]:
    la, lb = comparison["labels"]
    runs = comparison["runs"]
    lines = ["## Does the ideal model's conclusion survive real contact?", "", verdict_sentence(comparison), ""]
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
    lines = ["## Per package", "", f"| package | metric | {la} | {lb} |", "|---|---|---:|---:|"]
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
        "## Run",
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
    lines = _header(comparison, scenario) + _conclusions(comparison, figures) + _package_table(comparison) + _run_table(comparison)
    lines += ["## Figures", ""]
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


def _survives(c: dict) -> str:
    made = [v for v in c["verdict"] if v["survives"] is not None]
    if not made:
        return "-"
    if all(v["survives"] for v in made):
        return "yes"
    return "no: " + ", ".join(f"{v['subject']} {v['claim']}" for v in made if not v["survives"])


def summary_markdown(rows: Sequence[tuple[str, dict, str]], date: str, machine: dict) -> str:
    """The ``--all`` table. rows: (parameter set, comparison, link to its report); machine: as machine_info()."""
    la, lb = rows[0][1]["labels"] if rows else DEFAULT_ENGINES
    lines = [
        "# omnitwin compare --all",
        "",
        f"Measured {date} on {machine['platform']}, CPU {machine['cpu']}, {machine['cores']} cores (Python {machine['python']}).",
        "",
        f"| scenario | params | package | conv. {la} [s] | conv. {lb} [s] | distance rms / max [m] | slip {lb} median / p95 [m/s] | "
        f"time over friction limit ({la}) | collisions {la} / {lb} | conclusions survive? | report |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---|---|",
    ]
    for pset, c, link in rows:
        la, lb = c["labels"]
        runs = c["runs"]
        survive = _survives(c)
        for pkg in c["packages"]:
            a, b = pkg[la], pkg[lb]
            lines.append(
                f"| {c['scenario']} | {pset} | {pkg['name']} | {_f(a['convergence_time_s'], 2)} | {_f(b['convergence_time_s'], 2)} | "
                f"{_f(pkg['distance_rms_m'])} / {_f(pkg['distance_max_m'])} | {_f(b['slip_median_m_per_s'])} / {_f(b['slip_p95_m_per_s'])} | "
                f"{_pct(a['traction_fraction_above_limit'])} | {_f(runs[la]['collisions'])} / {_f(runs[lb]['collisions'])} | {survive} | [report]({link}) |"
            )
    return "\n".join(lines) + "\n"
