"""Issue 17's tables: each controller on the same ensemble members, with rates and percentiles.

    python scripts/controller_ensembles.py --engine mujoco --controllers pose,fstc,pid --members 8 \
        --workers 2 --out docs/pose/twin [--duration 60] FILE...

Every tracked package of each file (and a feed's packages) is switched to each controller
(scenario.schema.with_controller) and run as ensemble members 0..N-1 (omnitwin/scenario/members.py)
through the check's executor, with the physical parameter set (or --params). The members' metrics
go to OUT/<scenario>.<engine>.<controller>.<set>.json (reused when it holds at least N members,
its first N taken; delete it to rerun); the
table has, per scenario and controller, over the N members:

* collision rate (members with any overlap) and delivery rate (packages with final path error
  <= 0.1 m over all tracked packages; for a feed, delivered over delivered + failed);
* the 95th percentile and the largest of the packages' yaw error p95 and max [deg];
* the largest contact-loss fraction (twin) and the largest slip [m/s];
* convergence: the median and largest of convergence time / time-optimal bound at mu_c g (packages
  that converge; "n/c" counts those that never do), the bound from controllers/traction.py.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from controllers.traction import GRAVITY_M_PER_S2, time_optimal_bound_s
from omnitwin.model.params import parameter_set
from omnitwin.scenario.load import load_scenario, with_controller
from omnitwin.scenario.members import member_scenario
from omnitwin.sim.ensemble import member_specs, run_members
from omnitwin.sim.pose import rim_speed_cap_m_per_s


def package_bounds(scenario, params) -> dict[str, float | None]:
    """Time-optimal bound [s] of each tracked package from its start (mu_c g, direction-aware rim cap)."""
    rim_cap = rim_speed_cap_m_per_s(scenario, params)  # the library's rule, as the pose controller plans
    a = params.friction.contact_friction * GRAVITY_M_PER_S2
    out = {}
    for p in scenario.packages:
        if p.trajectory is not None and not p.fed:
            out[p.body.name] = time_optimal_bound_s(
                np.array(p.body.start_xyyaw[:2]),
                p.trajectory.position,
                a,
                rim_cap,
                tolerance_m=scenario.convergence_tolerance_m,
                horizon_s=scenario.duration_s,
                drive_directions_xy=scenario.floor.module.drive_directions_xy,
            )
    return out


def ensemble(path: Path, engine: str, controller: str, pset: str, members: int, workers: int, duration: float | None, out: Path) -> dict:
    base = load_scenario(path, engine=engine)
    if duration is not None:
        base = base.with_overrides(duration_s=min(duration, base.duration_s))
    file = out / f"{base.name}.{engine}.{controller}.{pset}.json"
    if file.exists():  # reused: its first `members` members (a smaller table on the same runs)
        data = json.loads(file.read_text())
        if len(data["members"]) >= members and data["duration_s"] == base.duration_s:
            data["members"], data["bounds_s"] = data["members"][:members], data["bounds_s"][:members]
            return data
    scenario = with_controller(base, controller)
    params = parameter_set(pset)
    metrics = run_members(member_specs(scenario, engine, pset, range(members)), workers=workers)
    bounds = [package_bounds(member_scenario(scenario, k), params) for k in range(members)]
    data = {"scenario": base.name, "engine": engine, "controller": controller, "parameter_set": pset, "duration_s": base.duration_s}
    data.update(members=metrics, bounds_s=bounds)
    file.write_text(json.dumps(data, indent=1, default=repr))
    return data


def _pct(values: list[float], q: float) -> float | None:
    return float(np.percentile(values, q)) if values else None


def summary(data: dict) -> dict:
    members = data["members"]
    n = len(members)
    tracked = [(k, p) for k, m in enumerate(members) for p in m["packages"] if p.get("final_path_error_m") is not None]
    if any("feed" in m for m in members):
        delivered = sum(m["feed"]["delivered"] for m in members)
        total = delivered + sum(m["feed"]["failed"] for m in members)
    else:
        delivered, total = sum(bool(p["delivered"]) for _, p in tracked), len(tracked)
    ratios, never = [], 0
    for k, p in tracked:
        bound = data["bounds_s"][k].get(p["name"])
        if not bound:  # None: unreachable in the horizon; 0: the start is already within tolerance
            continue
        if p.get("convergence_time_s") is None:
            never += 1
        else:
            ratios.append(p["convergence_time_s"] / bound)
    yaw_p95 = [p["yaw_error_p95_deg"] for _, p in tracked if p.get("yaw_error_p95_deg") is not None]
    yaw_max = [p["yaw_error_max_deg"] for _, p in tracked if p.get("yaw_error_max_deg") is not None]
    loss = [p["contact_loss_fraction"] for _, p in tracked if p.get("contact_loss_fraction") is not None]
    slip = [p["max_slip_m_per_s"] for _, p in tracked if p.get("max_slip_m_per_s") is not None]
    return {
        "members": n,
        "collision_rate": sum(m["collisions"] > 0 for m in members) / n,
        "delivered": delivered,
        "to_deliver": total,
        "yaw_p95_deg_p95": _pct(yaw_p95, 95),
        "yaw_max_deg_max": max(yaw_max, default=None),
        "contact_loss_max": max(loss, default=None),
        "slip_max_m_per_s": max(slip, default=None),
        "convergence_over_bound_median": _pct(ratios, 50),
        "convergence_over_bound_max": max(ratios, default=None),
        "never_converged": never,
        "aborted": sum(bool(m.get("aborted")) for m in members),
    }


def _f(v, d=2) -> str:
    if v is None:
        return "-"
    return f"{v:.{d}f}" if isinstance(v, float) and math.isfinite(v) else str(v)


HEADER = (
    "| scenario | controller | N | collision rate | delivered | yaw p95 [deg] (p95) | yaw max [deg] | contact loss (max) | slip max [m/s] "
    "| convergence / bound (median, max) | never converged |\n" + "|---" * 11 + "|"
)


def table_row(data: dict) -> str:
    s = summary(data)
    return (
        f"| {data['scenario']} | {data['controller']} | {s['members']} | {s['collision_rate']:.2f} | {s['delivered']}/{s['to_deliver']} "
        f"| {_f(s['yaw_p95_deg_p95'])} | {_f(s['yaw_max_deg_max'])} | {_f(s['contact_loss_max'], 4)} | {_f(s['slip_max_m_per_s'], 3)} "
        f"| {_f(s['convergence_over_bound_median'])}, {_f(s['convergence_over_bound_max'])} | {s['never_converged']} |"
    )


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--engine", default="ideal", choices=("ideal", "mujoco"))
    ap.add_argument("--controllers", default="pose,fstc,pid")
    ap.add_argument("--params", default="physical")
    ap.add_argument("--members", type=int, default=8)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--duration", type=float, help="cap the simulated time [s] (the soak's first minute: 60)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    print(HEADER, flush=True)
    for f in a.files:
        for c in a.controllers.split(","):
            print(table_row(ensemble(Path(f), a.engine, c, a.params, a.members, a.workers, a.duration, out)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
