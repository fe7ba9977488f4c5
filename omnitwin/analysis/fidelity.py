"""Comparison metrics of two runs of one scenario: distance, slip and traction demand per package.

Run A is the reference (the ideal engine), run B the one under test (the MuJoCo twin). Slip is
the engine's own ``diagnostics()["slip_m_per_s"]`` when it reports one, else the one computed from
a :class:`~omnitwin.analysis.capture.ContactCapture`; both come from
:func:`omnitwin.model.kinematics.no_slip_twist`, so both sides use one estimator. Traction demand
is the horizontal force the wheels must put on the package to produce its motion, against the
friction limit mu_c m g.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from omnitwin.analysis.capture import ContactCapture
from omnitwin.analysis.verdict import verdict
from omnitwin.scenario.schema import Scenario

# Standard gravity for the friction limit mu_c m g; model/params.py has no such constant yet.
GRAVITY_M_PER_S2 = 9.81
DEFAULT_ENGINES = ("ideal", "mujoco")


def json_ready(v: Any) -> Any:
    """JSON-safe: NaN and inf become None, numpy scalars become Python numbers."""
    if isinstance(v, dict):
        return {k: json_ready(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_ready(x) for x in v]
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _percentiles(x: np.ndarray) -> tuple[float | None, float | None, float | None]:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return None, None, None
    return float(np.median(x)), float(np.percentile(x, 95)), float(x.max())


@dataclass
class EngineSeries:
    """Per-step signals of one run derived for the comparison; arrays (T, n) unless noted."""

    t_s: np.ndarray  # (T,)
    error_m: np.ndarray  # |B(t) - true|
    slip_m_per_s: np.ndarray
    slip_source: str
    traction_n: np.ndarray  # package side |m a + mu v + roller drag|
    traction_wheel_side_n: np.ndarray | None  # |sum_k d_k F_k| from currents and speeds
    traction_limit_n: np.ndarray  # (n,) mu_c m g
    no_wheels: np.ndarray  # bool


def engine_series(result: Any, capture: ContactCapture | None = None) -> EngineSeries:
    """Slip, traction demand and error of every package at every step of one run.

    result: a RunResult; capture: the ContactCapture that ran with it (optional: without it slip
    comes only from the engine's diagnostics and the wheel-side traction is None).
    """
    s: Scenario = result.context.scenario
    params = result.context.params
    t = np.asarray(result.t_s, dtype=float)
    n = len(s.packages)
    error = np.linalg.norm(result.reference_xy - result.true_xyyaw[..., :2], axis=-1)
    vel = np.asarray(result.velocity_xy, dtype=float).reshape(len(t), n, 2)
    cap = capture.arrays() if capture is not None and len(capture.wheel_count) == len(t) else None
    slip_diag = result.diagnostics.get("slip_m_per_s")
    if slip_diag is not None and np.shape(slip_diag) == (len(t), n):
        slip, source = np.asarray(slip_diag, dtype=float), "engine diagnostics slip_m_per_s"
    elif cap is not None:
        slip = np.linalg.norm(vel - cap["noslip_velocity_xy"], axis=-1)
        source = "rim-speed fit of the wheels under the true footprint (model.kinematics.no_slip_twist)"
    else:
        slip, source = np.full((len(t), n), np.nan), "unavailable"
    mass = np.array([p.body.mass_kg for p in s.packages], dtype=float)
    acc = np.gradient(vel, t, axis=0) if len(t) >= 2 else np.zeros_like(vel)
    force = mass[None, :, None] * acc + params.friction.package_viscous_n_s_per_m * vel
    if cap is not None:
        force = force + params.wheel.roller_drag_n_s_per_m * np.einsum("tnij,tnj->tni", cap["axle_outer"], vel)
    traction = np.linalg.norm(force, axis=-1)
    wheel_side = np.linalg.norm(cap["wheel_force_xy"], axis=-1) if cap is not None else None
    limit = params.friction.contact_friction * mass * GRAVITY_M_PER_S2
    under = result.diagnostics.get("wheels_under_count")
    if under is not None and np.shape(under) == (len(t), n):
        no_wheels = np.asarray(under) == 0
    elif cap is not None:
        no_wheels = cap["wheel_count"] == 0
    else:
        no_wheels = np.asarray(result.wheels_under) == 0
    return EngineSeries(t, error, slip, source, traction, wheel_side, limit, no_wheels)


_OWN_METRICS = ("convergence_time_s", "rms_error_m", "final_error_m", "path_rms_error_m", "final_path_error_m", "yaw_drift_rad", "time_without_wheels_s")


def _package_summary(series: EngineSeries, i: int, metrics: dict) -> dict:
    """One engine's numbers for package i: its own metrics plus slip and traction."""
    own = metrics["packages"][i]
    med, p95, smax = _percentiles(series.slip_m_per_s[:, i][~series.no_wheels[:, i]])
    ratio = series.traction_n[:, i] / series.traction_limit_n[i]
    out = {key: own.get(key) for key in _OWN_METRICS}
    out |= {
        "slip_median_m_per_s": med,
        "slip_p95_m_per_s": p95,
        "slip_max_m_per_s": smax,
        "slip_source": series.slip_source,
        "traction_limit_n": float(series.traction_limit_n[i]),
        "traction_peak_n": float(np.max(series.traction_n[:, i])) if len(ratio) else None,
        "traction_peak_ratio": float(np.max(ratio)) if len(ratio) else None,
        "traction_fraction_above_limit": float(np.mean(ratio > 1.0)) if len(ratio) else None,
    }
    if series.traction_wheel_side_n is not None:
        w_ratio = series.traction_wheel_side_n[:, i] / series.traction_limit_n[i]
        out["traction_wheel_side_fraction_above_limit"] = float(np.mean(w_ratio > 1.0)) if len(w_ratio) else None
        out["traction_wheel_side_median_n"] = float(np.median(series.traction_wheel_side_n[:, i])) if len(w_ratio) else None
    out["traction_median_n"] = float(np.median(series.traction_n[:, i])) if len(ratio) else None
    return out


def position_distance(result_a: Any, result_b: Any) -> tuple[np.ndarray, np.ndarray]:
    """(t (T,) [s], distance (T, n) [m]) between the two runs' true positions over their common time span.

    Run B is linearly interpolated onto run A's steps (identical grids in practice: both runs
    step at the scenario's control period), so a run compared with itself gives exactly 0.
    """
    ta, tb = np.asarray(result_a.t_s, dtype=float), np.asarray(result_b.t_s, dtype=float)
    if len(ta) == 0 or len(tb) == 0:
        return np.zeros(0), np.zeros((0, result_a.true_xyyaw.shape[1] if result_a.true_xyyaw.ndim == 3 else 0))
    keep = ta <= tb[-1] + 1e-9
    t = ta[keep]
    xa = result_a.true_xyyaw[keep, :, :2]
    if len(ta) == len(tb) and np.array_equal(ta, tb):
        xb = result_b.true_xyyaw[:, :, :2]
    else:
        xb = np.stack([np.stack([np.interp(t, tb, result_b.true_xyyaw[:, i, k]) for k in range(2)], axis=-1) for i in range(xa.shape[1])], axis=1)
    return t, np.linalg.norm(xa - xb, axis=-1)


def run_labels(engine_a: str, engine_b: str, params_a: str, params_b: str) -> tuple[str, str]:
    """Names of the two runs in outputs and .rrd prefixes: the engine names, made distinct."""
    if engine_a != engine_b:
        return engine_a, engine_b
    if params_a != params_b:
        return f"{engine_a}_{params_a}", f"{engine_b}_{params_b}"
    return f"{engine_a}_a", f"{engine_b}_b"


def _run_entry(result: Any) -> dict:
    m = result.metrics
    return {
        "engine": result.context.engine,
        "parameter_set": result.context.params.name,
        "seed": result.context.seed,
        "member": result.context.scenario.member,
        "starts_xyyaw": [list(p.body.start_xyyaw) for p in result.context.scenario.packages],
        "min_clearance_m": m.get("min_clearance_m"),
        "collisions": m.get("collisions"),
        "aborted": m.get("aborted"),
        "diverged": m.get("diverged"),
        "metrics": m,
    }


def compare_results(
    result_a: Any,
    result_b: Any,
    capture_a: ContactCapture | None = None,
    capture_b: ContactCapture | None = None,
    labels: tuple[str, str] | None = None,
) -> dict:
    """Comparison metrics of two runs of one scenario (A is the reference: the ideal engine).

    result_a, result_b: RunResult of the same scenario; capture_a/b: the ContactCapture recorders
    that ran with them (optional: without them slip comes only from engine diagnostics and the
    wheel-side traction is missing). labels: names of the runs in the output (default: engine
    names, made distinct). Returns a JSON-ready dict (see docs/compare.md).
    """
    s: Scenario = result_a.context.scenario
    if [p.body.name for p in result_b.context.scenario.packages] != [p.body.name for p in s.packages]:
        raise ValueError("the two results are not runs of the same scenario (packages differ)")
    ca, cb = result_a.context, result_b.context
    la, lb = labels or run_labels(ca.engine, cb.engine, ca.params.name, cb.params.name)
    if la == lb:
        raise ValueError(f"the two runs need distinct labels, got {la!r} twice")
    sa, sb = engine_series(result_a, capture_a), engine_series(result_b, capture_b)
    t_d, dist = position_distance(result_a, result_b)
    packages = []
    for i, spec in enumerate(s.packages):
        d = dist[:, i] if dist.size else np.zeros(0)
        packages.append(
            {
                "name": spec.body.name,
                "controller": spec.controller,
                "distance_rms_m": float(np.sqrt(np.mean(d**2))) if d.size else None,
                "distance_max_m": float(d.max()) if d.size else None,
                "distance_final_m": float(d[-1]) if d.size else None,
                la: _package_summary(sa, i, result_a.metrics),
                lb: _package_summary(sb, i, result_b.metrics),
            }
        )
    out = {
        "scenario": s.name,
        "labels": [la, lb],
        "seed": ca.seed,
        "duration_s": s.duration_s,
        "compared_time_s": float(t_d[-1]) if len(t_d) else 0.0,
        "runs": {la: _run_entry(result_a), lb: _run_entry(result_b)},
        "packages": packages,
    }
    out["verdict"] = verdict(out, s)
    return json_ready(out)
