"""Issue 24's policy table: the learned Track-v0 policy beside FSTC, PID and pose on the same members.

    PYTHONPATH=. python scripts/policy_table.py --engine mujoco --members 4 --out runs/policy_table \
        [--policy examples/policies/track_ppo.npz] [--controllers policy,fstc,pid,pose] [--tasks case1,case2,h0,h1,h2]

Tasks: the paper's cases 1 and 2 (scenarios/paper/fstc_case1.toml, fstc_case2.toml) and the
generator's held-out tasks 0, 1, 2 (omnitwin/envs/tasks.py HELD_OUT_SEEDS, split "heldout"), each
with its own duration, on the parameter set --params (default physical: on the twin the paper set
loses roller contact even under FSTC, docs/results.md). Members 0..N-1 (omnitwin/scenario/members.py)
for every controller: FSTC, PID and pose through the check's ensemble runner (the task's package
switched to the controller), the policy through examples/evaluate_track.py (Track-v0, which ends an
episode at delivery); ``policy_noturn`` is the policy with its turn command zeroed (a diagnostic).
One JSON per (task, engine, set, controller) in OUT, reused when it holds N members (delete it to
rerun); then a markdown table of examples/track_policy.py's package_summary (``--combined``: one
table of both engines from OUT's JSONs, running nothing).

    PYTHONPATH=. python scripts/policy_table.py --combined --params physical --out runs/policy_table
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

from omnitwin.envs.tasks import build_task, generated_task
from omnitwin.scenario.limits import check_engine_limits
from omnitwin.scenario.load import load_scenario, with_controller
from omnitwin.sim.ensemble import member_specs, run_members

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
from evaluate_track import MEMBER_KEYS, evaluate  # noqa: E402
from track_policy import NumpyPolicy, package_summary  # noqa: E402

TASKS = {"case1": ROOT / "scenarios/paper/fstc_case1.toml", "case2": ROOT / "scenarios/paper/fstc_case2.toml", "h0": 0, "h1": 1, "h2": 2}
COLUMNS = ("delivery_rate", "at_end_rate", "rms_error_median_m", "convergence_time_median_s", "yaw_error_max_deg", "contact_loss_fraction_max")


def controller_scenario(task: Path | int, controller: str, engine: str, pset: str):
    if isinstance(task, Path):
        return replace(with_controller(load_scenario(task, engine=engine), controller), parameter_set=pset)
    data = generated_task(task, "heldout")
    data["packages"][0]["controller"] = controller
    scenario = build_task(data, Path(f"<heldout task {task}>"), None, pset)
    check_engine_limits(scenario, engine)
    return scenario


def row(name: str, task: Path | int, engine: str, pset: str, controller: str, members: int, policy: Path, out: Path) -> dict:
    file = out / f"{name}.{engine}.{pset}.{controller}.json"
    if file.exists():
        data = json.loads(file.read_text())
        if data["members"] >= members:
            return data
    if controller in ("policy", "policy_noturn"):  # policy_noturn: its turn command zeroed (diagnostic)
        kw = {"scenario": str(task)} if isinstance(task, Path) else {"heldout_seed": task}
        data = evaluate(NumpyPolicy.load(policy), engine, members, params=pset, no_turn=controller == "policy_noturn", **kw)
    else:
        scenario = controller_scenario(task, controller, engine, pset)
        metrics = run_members(member_specs(scenario, engine, pset, range(members)), workers=1)
        pkgs = [m["packages"][0] for m in metrics]
        data = {"task": name, "engine": engine, "params": pset, **package_summary(metrics)}
        data["member_runs"] = [{"member": k, **{key: p.get(key) for key in MEMBER_KEYS}} for k, p in enumerate(pkgs)]
    data["controller"] = controller
    file.write_text(json.dumps(data, indent=1, default=float))
    return data


def fmt(v) -> str:
    if v is None:
        return "-"
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def combined(out: Path, pset: str, tasks: list[str], controllers: list[str]) -> None:
    """One markdown table of both engines from OUT's JSONs: delivered (project's / at the end
    point), rms median, convergence median; twin: also yaw max, contact loss max, largest slip."""
    print(
        "| task | controller | ideal: delivered | ideal: rms med. [m] | ideal: conv. med. [s] | twin: delivered | twin: rms med. [m] "
        "| twin: conv. med. [s] | twin: yaw max [deg] | twin: contact loss max | twin: slip max [m/s] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in tasks:
        for c in controllers:
            cells = []
            for engine in ("ideal", "mujoco"):
                f = out / f"{name}.{engine}.{pset}.{c}.json"
                if not f.exists():
                    cells += ["n/r"] * (3 if engine == "ideal" else 6)
                    continue
                d = json.loads(f.read_text())
                n = d["members"]
                runs = d["member_runs"]
                ok = f"{round(d['delivery_rate'] * n)}/{n} / {round(d['at_end_rate'] * n)}/{n}"
                conv = fmt(d["convergence_time_median_s"]) + ("" if d["converged"] == n else f" ({n - d['converged']} n/c)")
                cells += [ok, fmt(d["rms_error_median_m"]), conv]
                if engine == "mujoco":
                    slips = [r["max_slip_m_per_s"] for r in runs if r.get("max_slip_m_per_s") is not None]
                    cells += [fmt(d["yaw_error_max_deg"]), fmt(d["contact_loss_fraction_max"]), fmt(max(slips)) if slips else "-"]
            print(f"| {name} | {c} | " + " | ".join(cells) + " |")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--engine", choices=("ideal", "mujoco"), default="ideal")
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--params", choices=("paper", "physical"), default="physical")
    ap.add_argument("--controllers", default="policy,fstc,pid,pose")
    ap.add_argument("--tasks", default=",".join(TASKS))
    ap.add_argument("--policy", type=Path, default=ROOT / "examples/policies/track_ppo.npz")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--combined", action="store_true", help="print one table of both engines from OUT's JSONs (runs nothing)")
    args = ap.parse_args()
    if args.combined:
        combined(args.out, args.params, args.tasks.split(","), args.controllers.split(","))
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    print(f"| task | controller | N | {' | '.join(COLUMNS)} |")
    print("|---|---|---|" + "---|" * len(COLUMNS))
    for name in args.tasks.split(","):
        for controller in args.controllers.split(","):
            d = row(name, TASKS[name], args.engine, args.params, controller, args.members, args.policy, args.out)
            print(f"| {name} | {controller} | {d['members']} | " + " | ".join(fmt(d.get(c)) for c in COLUMNS) + " |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
