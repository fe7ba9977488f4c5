"""Issue 17 evaluation: pose vs fstc vs pid on the same runs, beside the time-optimal bound.

    PYTHONPATH=. python scripts/pose_eval.py --engine ideal --controllers pose,fstc,pid --out DIR FILE...

Every tracked package of each file is switched to each controller (scenario.schema.with_controller)
and run with the physical parameter set (or --params). One JSON per run in DIR (reused when it
exists: delete it to rerun), then one table row per package: the run loop's metrics (issue 17's
included), the time-optimal bound (controllers/traction.py, a = mu_c g and a = 0.5 mu_c g, rim
cap direction-aware) and the first time the error to the tracked reference is below tolerance.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from controllers.traction import GRAVITY_M_PER_S2, time_optimal_bound_s
from omnitwin.model.params import parameter_set
from omnitwin.scenario.load import load_scenario, with_controller
from omnitwin.sim.pose import rim_speed_cap_m_per_s
from omnitwin.sim.runner import run_scenario


def bounds(scenario, params) -> list[dict]:
    rim_cap = rim_speed_cap_m_per_s(scenario, params)  # the library's rule, as the pose controller plans
    a = params.friction.contact_friction * GRAVITY_M_PER_S2
    out = []
    for p in scenario.packages:
        if p.trajectory is None:
            out.append({})
            continue
        kw = dict(tolerance_m=scenario.convergence_tolerance_m, horizon_s=scenario.duration_s, drive_directions_xy=scenario.floor.module.drive_directions_xy)
        start = np.array(p.body.start_xyyaw[:2])
        out.append(
            {
                "bound_s": time_optimal_bound_s(start, p.trajectory.position, a, rim_cap, **kw),
                "bound_half_s": time_optimal_bound_s(start, p.trajectory.position, 0.5 * a, rim_cap, **kw),
            }
        )
    return out


def evaluate(path: Path, engine: str, controller: str, pset: str, out_dir: Path) -> dict:
    scenario = load_scenario(path)
    file = out_dir / f"{scenario.name}.{engine}.{controller}.{pset}.json"
    if file.exists():
        return json.loads(file.read_text())
    params = parameter_set(pset)
    scenario = with_controller(scenario, controller)
    result = run_scenario(scenario, engine, params=params)
    m = result.metrics
    err = np.hypot(*(result.reference_xy - result.true_xyyaw[:, :, :2]).transpose(2, 0, 1))  # (T, n)
    for i, (pm, b) in enumerate(zip(m["packages"], bounds(scenario, params), strict=True)):
        pm.update(b)
        below = np.flatnonzero(err[:, i] < scenario.convergence_tolerance_m)
        pm["first_reach_s"] = float(result.t_s[below[0]]) if len(below) and b else None
    file.write_text(json.dumps(m, indent=1, default=repr))
    return m


def fmt(v, d=3) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "NO"
    return f"{v:.{d}f}" if isinstance(v, float) else str(v)


def row(m: dict, p: dict) -> str:
    ratio = p["first_reach_s"] / p["bound_s"] if p.get("first_reach_s") and p.get("bound_s") else None
    return (
        f"| {m['scenario']} | {m['engine']} | {p['controller']} | {p['name']} | {m['collisions']} | {fmt(m['min_clearance_m'], 2)} | {fmt(p['delivered'])} "
        f"| {fmt(p['final_path_error_m'])} | {fmt(p['path_length_ratio'], 2)} | {fmt(p['convergence_time_s'], 2)} | {fmt(p.get('first_reach_s'), 2)} "
        f"| {fmt(p.get('bound_s'), 2)} / {fmt(p.get('bound_half_s'), 2)} | {fmt(ratio, 2)} | {fmt(p['yaw_error_rms_deg'], 2)} "
        f"| {fmt(p['yaw_error_p95_deg'], 2)} "
        f"| {fmt(p['yaw_error_max_deg'], 2)} | {fmt(p['max_slip_m_per_s'])} | {fmt(p['contact_loss_fraction'], 4)} |"
    )


HEADER = (
    "| scenario | engine | ctrl | pkg | coll | min clear [m] | delivered | final path [m] | path ratio | conv [s] | first reach [s] "
    "| bound mu g / 0.5 mu g [s] | reach / bound | yaw rms [deg] | yaw p95 | yaw max | max slip [m/s] | contact loss |\n" + "|---" * 18 + "|"
)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="+")
    ap.add_argument("--engine", default="ideal")
    ap.add_argument("--controllers", default="pose,fstc,pid")
    ap.add_argument("--params", default="physical")
    ap.add_argument("--out", default="/tmp/pose_eval")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    print(HEADER)
    for f in a.files:
        for c in a.controllers.split(","):
            m = evaluate(Path(f), a.engine, c, a.params, out)
            for p in m["packages"]:
                if p.get("convergence_time_s") is not None or p.get("final_path_error_m") is not None:
                    print(row(m, p), flush=True)
            if m.get("aborted"):
                print(f"| {m['scenario']} | ABORTED: {m['aborted']} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
