"""``omnitwin validate``: the MuJoCo twin measured against its budgets, like the model tests kept
beside MuJoCo Menagerie models. A user who edits a parameter set reruns it.

Each item is one number from :mod:`omnitwin.analysis.validate_probes` or
:mod:`omnitwin.analysis.validate_layout`, compared with a budget below (each with its reason);
docs/validation.md has the measured tables and the history of the levers.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable

from omnitwin.analysis import validate_layout, validate_probes
from omnitwin.model.params import ConveyorParams

# --- Budgets -----------------------------------------------------------------------------------
# The dcmotor current is integrated with one implicit step per physics step: ~0.4 % error at 50 ms
# with 1 ms, ~0.8 % with 2 ms (tests/test_mjcf.py::test_free_wheel_step_response_matches_eq_3_4).
MOTOR_STEP_ERROR_PCT = 1.0
# Steady no-slip speed: the ellipsoid rollers' envelope is round to 0.015 mm and a package rolls
# at 0.1 % of the no-slip speed; 5 % is the paper's own model-vs-prototype agreement.
STEADY_SPEED_ERROR_PCT = 5.0
STEADY_YAW_RATE_RAD_S = 0.05  # a box driven straight must not spin: 3 deg/s over a 0.3 s run
STEADY_RIPPLE_MM = 1.0  # height judder of a rolling box; far below the 0.2 m box, below sensing
# Transient from rest (issue 14): the twin must accelerate a box like the no-slip ODE, within 5 %,
# at every sample; and Coulomb friction must never inject energy (friction power > 1 mW).
TRANSIENT_ERROR_PCT = 5.0
TRANSIENT_POSITIVE_POWER_STEPS = 0
# Slip without lift (issue 14): a slipping box stays on the rollers: within 0.2 mm of its rest
# height (10x the rest sink), in contact in >= 99 % of steps, with the Coulomb force mu_c N
# within 10 % (the elliptic cone's friction is exact only at convergence).
SLIP_LIFT_MM = 0.2
SLIP_CONTACT_FRACTION = 0.99
SLIP_FRICTION_ERROR_PCT = 10.0
# Contact under slip measured as contact (issue 22), beside the centre height above (which also counts
# pitch): the true gap between box and nearest roller (mj_geomDistance) at most 1 mm on average, the
# height-ripple budget (below sensing), and never more than a roller radius (8 mm: clearing the
# rollers by more is hopping over them); the time-averaged normal force equals the weight by
# vertical momentum balance, within 5 % (a 0.2 m/s change of the box's vertical speed over the
# 0.4 s window); the time-averaged traction (summed |friction| of the contacts) is Coulomb's mu_c m g
# for a sliding box, within 10 %
# (the elliptic cone is exact only at convergence, as for the per-contact ratio above).
SLIP_CLEARANCE_MEAN_MM = 1.0
SLIP_CLEARANCE_MAX_MM = 8.0
SLIP_NORMAL_ERROR_PCT = 5.0
SLIP_TRACTION_ERROR_PCT = 10.0
# A box at rest at 0 V must stay put: 10 um in 5 s is 2 um/s, invisible to any controller.
DRIFT_UM = 10.0
# Transfer between modules: the smoothed speed within 10 % of the no-slip speed at every hand-over,
# and the box must really cross (> 1.2 m, three module pitches, in the 1.5 m at the no-slip speed).
TRANSFER_SPEED_DEVIATION_PCT = 10.0
TRANSFER_DISTANCE_M = 1.2
# Window vs full layout: the window's free wheels follow MuJoCo's own one-step map
# (engines/mujoco/unloaded.py), so only round-off and contact order differ (measured ~1e-13 m
# over 1.5 s; 1 um leaves room for its growth over a longer run with turns).
LAYOUT_POSE_M = 1e-6
LAYOUT_PATH_M = validate_layout.LAYOUT_PATH_M
MUJOCO_WARNINGS = 0  # any MuJoCo warning (bad qacc, contact buffer) invalidates a run


@dataclasses.dataclass(frozen=True)
class Item:
    """One validation item: measured value against its budget (at most, or at least)."""

    name: str
    measured: float
    budget: float
    unit: str
    at_least: bool = False

    @property
    def passed(self) -> bool:
        if not math.isfinite(self.measured):
            return False
        return self.measured >= self.budget if self.at_least else self.measured <= self.budget

    def as_dict(self) -> dict:
        return {**dataclasses.asdict(self), "passed": self.passed}


def _items(name: str, r: dict) -> list[Item]:
    """The items of one probe's result r."""
    if name == "motor_step":
        return [Item("motor step vs eq. 3-4, speed/current", r["error_pct"], MOTOR_STEP_ERROR_PCT, "%")]
    if name == "steady_speed":
        return [
            Item("steady speed, 6 directions", r["error_pct"], STEADY_SPEED_ERROR_PCT, "%"),
            Item("steady yaw rate", r["yaw_rate_rad_s"], STEADY_YAW_RATE_RAD_S, "rad/s"),
            Item("steady height ripple", r["ripple_mm"], STEADY_RIPPLE_MM, "mm"),
        ]
    if name == "transient":
        rows = [Item(f"transient from rest at {k}", abs(v), TRANSIENT_ERROR_PCT, "% |err|") for k, v in r["error_pct_at"].items()]
        return [*rows, Item("transient steps with friction power > 0", r["steps_positive_power"], TRANSIENT_POSITIVE_POWER_STEPS, "steps")]
    if name == "slip":
        return [
            Item("slip 0.5/1/2 m/s: lift", r["lift_max_mm"], SLIP_LIFT_MM, "mm"),
            Item("slip 0.5/1/2 m/s: roller contact", r["contact_fraction_min"], SLIP_CONTACT_FRACTION, "of steps", at_least=True),
            Item("slip 0.5/1/2 m/s: |F/(mu_c N) - 1|", r["friction_ratio_error_pct"], SLIP_FRICTION_ERROR_PCT, "%"),
            Item("slip: box-roller clearance, mean", r["clearance_mean_mm"], SLIP_CLEARANCE_MEAN_MM, "mm"),
            Item("slip: box-roller clearance, max", r["clearance_max_mm"], SLIP_CLEARANCE_MAX_MM, "mm"),
            Item("slip: mean normal force / (m g), |err|", r["normal_error_pct"], SLIP_NORMAL_ERROR_PCT, "%"),
            Item("slip: mean traction / (mu_c m g), |err|", r["traction_error_pct"], SLIP_TRACTION_ERROR_PCT, "%"),
        ]
    if name == "drift":
        return [Item("drift at rest in 5 s", r["drift_um"], DRIFT_UM, "um")]
    if name == "transfer":
        return [
            Item("transfer: speed at hand-overs", r["speed_deviation_pct"], TRANSFER_SPEED_DEVIATION_PCT, "%"),
            Item("transfer: distance", r["distance_m"], TRANSFER_DISTANCE_M, "m", at_least=True),
        ]
    if name == "layout":
        return [
            Item("window vs full layout: pose", r["pose_difference_m"], LAYOUT_POSE_M, "m"),
            Item("window vs full layout: path with turns", r["path_m"], LAYOUT_PATH_M, "m", at_least=True),
        ]
    raise KeyError(name)


PROBES: dict[str, Callable[[ConveyorParams, float], dict]] = {
    "motor_step": validate_probes.motor_step,
    "steady_speed": validate_probes.steady_speed,
    "transient": validate_probes.transient_from_rest,
    "slip": validate_probes.slip_lift,
    "drift": validate_probes.drift_at_rest,
    "transfer": validate_layout.transfer,
    "layout": validate_layout.window_vs_full,
}


@dataclasses.dataclass
class Validation:
    """Every item of one parameter set at one physics step, with the probes' raw results."""

    params: str
    step_s: float
    items: list[Item]
    results: dict[str, dict]
    seconds: dict[str, float]
    contact: str = "default"
    title: str = ""  # the table's first line, if not the physics probes' (validate --camera)

    @property
    def passed(self) -> bool:
        return all(i.passed for i in self.items)

    def as_dict(self) -> dict:
        return {
            "params": self.params,
            "contact": self.contact,
            "step_s": self.step_s,
            "passed": self.passed,
            "items": [i.as_dict() for i in self.items],
            "results": self.results,
            "seconds": self.seconds,
        }


def run_validation(params: ConveyorParams, step_s: float, progress: Callable[[str], None] | None = None) -> Validation:
    """Run every probe of PROBES on params at the physics step step_s [s]."""
    items, results, seconds = [], {}, {}
    warnings = 0
    for name, probe in PROBES.items():
        if progress is not None:
            progress(name)
        t0 = time.perf_counter()
        results[name] = r = probe(params, step_s)
        seconds[name] = time.perf_counter() - t0
        items.extend(_items(name, r))
        warnings += int(r.get("warnings", 0))
    items.append(Item("MuJoCo warnings, all runs", warnings, MUJOCO_WARNINGS, "count"))
    return Validation(params.name, step_s, items, results, seconds, params.contact)


def _fmt(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    return f"{x:.3g}" if abs(x) >= 1e-3 or x == 0 else f"{x:.2e}"


def format_table(v: Validation) -> str:
    """The items as a plain-text table: item, measured, budget, unit, PASS/FAIL."""
    head = v.title or f"validate: params {v.params}, contact {v.contact}, physics step {1e3 * v.step_s:g} ms"
    width = max(len(i.name) for i in v.items)
    lines = [head, f"{'item':<{width}}  {'measured':>10}  {'budget':>12}  {'unit':<9} result"]
    for i in v.items:
        budget = (">= " if i.at_least else "<= ") + _fmt(i.budget)
        lines.append(f"{i.name:<{width}}  {_fmt(i.measured):>10}  {budget:>12}  {i.unit:<9} {'PASS' if i.passed else 'FAIL'}")
    failed = sum(not i.passed for i in v.items)
    lines.append(f"{len(v.items) - failed} passed, {failed} failed ({sum(v.seconds.values()):.0f} s)")
    return "\n".join(lines)
