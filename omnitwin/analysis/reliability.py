"""Fault break points on the twin: how large a fault FSTC + FICA survive.

`python -m omnitwin.analysis.reliability [--engine mujoco] [--params physical] [--out FILE.md]` runs the
two-package crossing (scenarios/paper/two_packages.toml) under growing faults and prints a
markdown table. A case *survives* when no box collides and every package ends within
DELIVERY_TOLERANCE_M of its trajectory's end point at t = 20 s. The break point is the largest
fault that survives (the sweep stops at the first failure, larger values are not tried).
"""

from __future__ import annotations

import argparse
import datetime
from dataclasses import replace
from pathlib import Path

from omnitwin.io.atomic import write_atomic
from omnitwin.model.params import parameter_set
from omnitwin.scenario.load import FaultSpec, Scenario, load_scenario
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.runner import run_scenario

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "scenarios" / "paper" / "two_packages.toml"
DELIVERY_TOLERANCE_M = 0.3


def survives(metrics: dict) -> tuple[bool, str]:
    worst = max(p["final_error_m"] for p in metrics["packages"])
    ok = metrics["collisions"] == 0 and worst <= DELIVERY_TOLERANCE_M and not metrics["diverged"]
    return ok, f"collisions {metrics['collisions']}, min clearance {metrics['min_clearance_m']:.3f} m, worst final error {worst:.3f} m"


def dropout_case(base: Scenario, length_s: float) -> Scenario:
    drops = tuple((t, length_s) for t in range(2, 20, 2))
    return replace(base, sensing=replace(base.sensing, dropouts_s=drops, dropout_policy="hold"))


def latency_case(base: Scenario, latency_s: float) -> Scenario:
    return replace(base, sensing=replace(base.sensing, rate_hz=25.0, latency_s=latency_s))


def dead_wheel_case(base: Scenario, per_module: int) -> Scenario:
    """per_module dead wheels (1 to 3) in every module along both paths."""
    scenario = replace(base, faults=FaultSpec(dead_wheel_per_module_along=("P1", "P2")))
    faults = wheel_faults(scenario)
    if per_module > 1:
        dead = faults.dead.copy()
        modules = sorted(set(int(k) // 3 for k in dead.nonzero()[0]))
        for m in modules:
            dead[3 * m : 3 * m + per_module] = True
        scenario = replace(scenario, faults=FaultSpec(dead_wheels=tuple(int(k) for k in dead.nonzero()[0])))
    return scenario


SWEEPS = {
    "camera dropout every 2 s [s]": (dropout_case, [0.1, 0.2, 0.5, 1.0, 1.5]),
    "latency at 25 fps [s]": (latency_case, [0.04, 0.08, 0.16, 0.32, 0.64]),
    "dead wheels per module along both paths": (dead_wheel_case, [1, 2, 3]),
}


def run_sweeps(engine: str, params_name: str) -> list[dict]:
    base = load_scenario(BASE)
    params = parameter_set(params_name)
    rows = []
    for name, (make, values) in SWEEPS.items():
        survived = None
        for value in values:
            ok, detail = survives(run_scenario(make(base, value), engine, params=params).metrics)
            rows.append({"fault": name, "value": value, "survives": ok, "detail": detail})
            if not ok:
                break
            survived = value
        rows.append({"fault": name, "value": "break point", "survives": survived, "detail": f"largest survived: {survived}"})
    return rows


def markdown(rows: list[dict], engine: str, params_name: str) -> str:
    lines = [
        f"Fault sweeps on two_packages, {engine} engine, {params_name} parameters, {datetime.date.today().isoformat()}:",
        "",
        "| fault | size | survives | measured |",
        "|---|---|---|---|",
    ]
    for r in rows:
        if r["value"] == "break point":
            lines.append(f"| **{r['fault']}** | **break point** | **{r['survives']}** | largest size that still delivers without collision |")
        else:
            lines.append(f"| {r['fault']} | {r['value']} | {'yes' if r['survives'] else 'no'} | {r['detail']} |")
    return "\n".join(lines) + "\n"


def noise_seed_sweep(engine: str, stds_m: tuple[float, ...] = (0.1**0.5, 0.1), seeds: int = 10) -> str:
    """Collisions of two_packages_noise for each noise reading (std 0.316 m = variance 0.1 m^2,
    or std 0.1 m) over seeds 0..seeds-1, as markdown."""
    base = load_scenario(ROOT / "scenarios" / "paper" / "two_packages_noise.toml")
    lines = [
        f"two_packages_noise on {engine}, {base.parameter_set} parameters, seeds 0-{seeds - 1}:",
        "",
        "| noise std [m] | collisions per seed | min clearance [m] |",
        "|---|---|---|",
    ]
    for std in stds_m:
        runs = [run_scenario(replace(base, seed=k, sensing=replace(base.sensing, noise_std_m=std)), engine).metrics for k in range(seeds)]
        clear = [m["min_clearance_m"] for m in runs]
        lines.append(f"| {std:.3f} | {[m['collisions'] for m in runs]} | {min(clear):.3f} to {max(clear):.3f} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--engine", choices=("ideal", "mujoco"), default="mujoco")
    parser.add_argument("--params", choices=("paper", "physical"), default="physical")
    parser.add_argument("--out")
    parser.add_argument("--noise-seeds", action="store_true", help="instead: collisions of the noise scenario over seeds, both noise readings")
    args = parser.parse_args(argv)
    if args.noise_seeds:
        text = noise_seed_sweep(args.engine)
    else:
        text = markdown(run_sweeps(args.engine, args.params), args.engine, args.params)
    print(text, end="")
    if args.out:
        write_atomic(args.out, text.encode())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
