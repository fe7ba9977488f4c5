"""What an [expect] table may bound.

Ensemble statistics (omnitwin/analysis/bounds.py computes them over the members of an
ensemble; ``members = N`` in the table is the ensemble size the bounds were computed for), and,
for hand-written bounds, any key of the run loop's metrics file (then the bound must hold for
every member).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from omnitwin.model.params import PARAMETER_SETS
from omnitwin.scenario.schema import ENGINES, ScenarioError

RUN_METRICS = (
    "sim_time_s",
    "wall_time_s",
    "real_time_factor",
    "min_clearance_m",
    "collisions",
    "warnings",
    "diverged",
    "contested_wheel_agreement",  # ownership of wheels under two measured footprints (omnitwin/sim/metrics.py)
)
PACKAGE_METRICS = (
    "convergence_time_s",
    "max_error_after_convergence_m",
    "rms_error_m",
    "rms_error_after_settle_m",
    "final_error_m",
    "path_rms_error_m",
    "final_path_error_m",
    "max_path_error_after_settle_m",
    "yaw_drift_rad",
    "max_slip_m_per_s",
    "time_without_wheels_s",
    # every controller, both engines (omnitwin/sim/metrics.py: yaw_and_delivery_metrics)
    "yaw_error_rms_deg",
    "yaw_error_p95_deg",
    "yaw_error_max_deg",
    "delivered",
    "path_length_ratio",
    "contact_loss_fraction",
    # allocation: driven wheels against the wheels under the true footprint (omnitwin/sim/metrics.py: wheel_agreement)
    "wheel_agreement",
)

# statistics over an ensemble's members (omnitwin/analysis/bounds.py)
RUN_STATISTICS = (
    "collision_rate",  # fraction of members with >= 1 collision
    "min_clearance_median_m",
    "min_clearance_min_m",
    "diverged_rate",
    "warnings_max",
    "contested_wheel_agreement_median",  # a lower bound; over the members that had a contested wheel
)
PACKAGE_STATISTICS = (
    "delivery_rate",  # fraction of members with final_path_error_m <= DELIVERY_TOLERANCE_M
    "convergence_time_median_s",  # a member that never converges counts as +inf
    "convergence_time_p90_s",
    "rms_error_after_settle_median_m",
    "rms_error_after_settle_p90_m",
    "final_path_error_median_m",
    "final_path_error_p90_m",
    "wheel_agreement_median",  # a lower bound: the median over members of each run's wheel_agreement
)
DELIVERY_TOLERANCE_M = 0.1
MEMBERS_KEY = "members"  # the ensemble size the table's bounds are computed for
MAX_MEMBERS = 10_000  # the largest ensemble of any command (check, suggest-expect, [expect] members)

# the range every possible outcome of a metric lies in: a bound that contains it cannot fail
FRACTIONS = frozenset(
    {"collision_rate", "diverged_rate", "delivery_rate", "delivered", "diverged", "contact_loss_fraction"}
    | {k for k in RUN_STATISTICS + PACKAGE_STATISTICS + PACKAGE_METRICS if "wheel_agreement" in k}
)
SIGNED = frozenset({"yaw_drift_rad"})  # every other metric is >= 0 (times, distances, counts, ratios)


def cannot_fail(metric: str, bound: dict) -> str | None:
    """Why `bound` is met by every possible outcome of `metric` (None: it can fail)."""
    lo, hi = bound.get("min"), bound.get("max")
    if metric in SIGNED:
        return None
    if metric in FRACTIONS and (lo is None or lo <= 0) and (hi is None or hi >= 1):
        return "a fraction is always within [0, 1]"
    if hi is None and (lo is None or lo <= 0):
        return "the metric is never negative"
    return None


def vacuous_bounds(expect: dict) -> list[tuple[str, str]]:
    """(key, reason) of every bound in an [expect] table (all engines and sets) that cannot fail."""
    out = []

    def walk(table: dict, prefix: str) -> None:
        for key, value in table.items():
            if key in ("params", "packages") or (isinstance(value, dict) and not set(value) <= {"min", "max"}):
                walk(value, f"{prefix}.{key}")
            elif isinstance(value, dict) and (reason := cannot_fail(key, value)):
                out.append((f"{prefix}.{key}", reason))

    walk(expect, "expect")
    return out


# fail(key, reason) -> the error to raise (it names the file)
Fail = Callable[[str, str], ScenarioError]


def _validate_bound(fail: Fail, bound: Any, key: str) -> None:
    if not isinstance(bound, dict) or not bound or set(bound) - {"min", "max"}:
        raise fail(key, "expected a bound { min = .., max = .. } (either or both)")
    for side, v in bound.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)):
            raise fail(f"{key}.{side}", f"expected a finite number, got {v!r}")
    if "min" in bound and "max" in bound and bound["min"] > bound["max"]:
        raise fail(key, f"min {bound['min']} is above max {bound['max']}")


def validate_expect(expect: dict, package_names: set[str], fail: Fail) -> None:
    """[expect.<engine>] bounds hold for the file's parameter set; [expect.<engine>.params.<set>]
    holds bounds for the same scenario run with another parameter set (same layout inside)."""
    for engine, table in expect.items():
        if engine not in ENGINES:
            raise fail(f"expect.{engine}", f"unknown engine; valid: {', '.join(ENGINES)}")
        if not isinstance(table, dict):
            raise fail(f"expect.{engine}", "expected a table")
        _validate_expect_table(fail, table, package_names, f"expect.{engine}", allow_params=True)
    for key, reason in vacuous_bounds(expect):
        raise fail(key, f"this bound cannot fail: {reason}; remove it or bound what the metric can miss")


def _validate_expect_table(fail: Fail, table: dict, package_names: set[str], prefix: str, allow_params: bool) -> None:
    for key, bound in table.items():
        if key == "params" and allow_params:
            if not isinstance(bound, dict):
                raise fail(f"{prefix}.params", "expected a table of parameter-set names")
            for pset, ptable in bound.items():
                if pset not in PARAMETER_SETS:
                    raise fail(f"{prefix}.params.{pset}", f"unknown parameter set; valid: {', '.join(PARAMETER_SETS)}")
                if not isinstance(ptable, dict):
                    raise fail(f"{prefix}.params.{pset}", "expected a table of bounds")
                _validate_expect_table(fail, ptable, package_names, f"{prefix}.params.{pset}", allow_params=False)
        elif key == MEMBERS_KEY:
            if isinstance(bound, bool) or not isinstance(bound, int) or not 1 <= bound <= MAX_MEMBERS:
                raise fail(f"{prefix}.{key}", f"expected the ensemble size, an integer between 1 and {MAX_MEMBERS}, got {bound!r}")
        elif key == "packages":
            if not isinstance(bound, dict):
                raise fail(f"{prefix}.packages", "expected a table of package names")
            for pname, ptable in bound.items():
                if pname not in package_names:
                    raise fail(f"{prefix}.packages.{pname}", f"no such package; packages: {', '.join(sorted(package_names))}")
                if not isinstance(ptable, dict):
                    raise fail(f"{prefix}.packages.{pname}", "expected a table of bounds")
                for metric, b in ptable.items():
                    if metric not in PACKAGE_METRICS and metric not in PACKAGE_STATISTICS:
                        valid = ", ".join(PACKAGE_STATISTICS + PACKAGE_METRICS)
                        raise fail(f"{prefix}.packages.{pname}.{metric}", f"unknown package metric; valid: {valid}")
                    _validate_bound(fail, b, f"{prefix}.packages.{pname}.{metric}")
        else:
            if key not in RUN_METRICS and key not in RUN_STATISTICS:
                raise fail(f"{prefix}.{key}", f"unknown run metric; valid: {', '.join(RUN_STATISTICS + RUN_METRICS)}")
            _validate_bound(fail, bound, f"{prefix}.{key}")
