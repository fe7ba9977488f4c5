"""Fault break points on the twin: how large a fault FSTC + FICA survive.

`python -m omnitwin.analysis.reliability [--engine mujoco] [--params physical] [--workers N] [--address A] [--out FILE.md]`
runs the two-package crossing (scenarios/paper/two_packages.toml) under growing faults and prints a
markdown table. A case *survives* when no box collides and every package ends within
SURVIVAL_TOLERANCE_M of its trajectory's end point at t = 20 s. The break point is the largest
fault before the first that fails (the table stops there).

Every case is a run spec (scenario overrides as dotted keys) run through the one executor,
omnitwin.sim.many.run_many, as `omnitwin sweep` runs (ideal-engine runs batched): all sizes at once, on local Ray or a
cluster; a run that fails counts as not surviving, with its error as the detail.
"""

from __future__ import annotations

import argparse
import datetime
from pathlib import Path

from omnitwin.io.atomic import write_atomic
from omnitwin.scenario.overrides import load_with_overrides
from omnitwin.sim.executor import RunOutcome, RunSpec
from omnitwin.sim.faults import wheel_faults
from omnitwin.sim.many import run_many

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "scenarios" / "paper" / "two_packages.toml"
NOISE = ROOT / "scenarios" / "paper" / "two_packages_noise.toml"
SURVIVAL_TOLERANCE_M = 0.3  # "survives": every package within this of its end point at the end, and no collision


def survives(metrics: dict) -> tuple[bool, str]:
    worst = max(p["final_error_m"] for p in metrics["packages"])
    ok = metrics["collisions"] == 0 and worst <= SURVIVAL_TOLERANCE_M and not metrics["diverged"]
    return ok, f"collisions {metrics['collisions']}, min clearance {metrics['min_clearance_m']:.3f} m, worst final error {worst:.3f} m"


def dropout_case(length_s: float) -> dict:
    return {"sensing.dropouts": [[t, length_s] for t in range(2, 20, 2)], "sensing.dropout_policy": "hold"}


def latency_case(latency_s: float) -> dict:
    return {"sensing.rate_hz": 25.0, "sensing.latency_s": latency_s}


def dead_wheel_case(per_module: int) -> dict:
    """per_module dead wheels (1 to 3) in every module along both paths."""
    along = {"faults.dead_wheel_per_module_along": ["P1", "P2"]}
    if per_module == 1:
        return along
    dead = wheel_faults(load_with_overrides(BASE, along)).dead.copy()
    for m in sorted(set(int(k) // 3 for k in dead.nonzero()[0])):
        dead[3 * m : 3 * m + per_module] = True
    return {"faults.dead_wheels": [int(k) for k in dead.nonzero()[0]]}


SWEEPS = {
    "camera dropout every 2 s [s]": (dropout_case, [0.1, 0.2, 0.5, 1.0, 1.5]),
    "latency at 25 fps [s]": (latency_case, [0.04, 0.08, 0.16, 0.32, 0.64]),
    "dead wheels per module along both paths": (dead_wheel_case, [1, 2, 3]),
}


def _verdict(outcome: RunOutcome) -> tuple[bool, str]:
    if outcome.metrics is None:
        return False, f"run failed: {outcome.error}"
    return survives(outcome.metrics)


def run_sweeps(engine: str, params_name: str, workers: int = 1, address: str | None = None) -> list[dict]:
    cases = [(name, value) for name, (_, values) in SWEEPS.items() for value in values]
    specs = [RunSpec(str(BASE), engine, params_name, overrides=SWEEPS[name][0](value)) for name, value in cases]
    verdicts = dict(zip(cases, (_verdict(o) for o in run_many(specs, "ray", workers, address)), strict=True))
    rows = []
    for name, (_, values) in SWEEPS.items():
        survived = None
        for value in values:
            ok, detail = verdicts[(name, value)]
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


def noise_seed_sweep(engine: str, stds_m: tuple[float, ...] = (0.1**0.5, 0.1), seeds: int = 10, workers: int = 1, address: str | None = None) -> str:
    """Collisions of two_packages_noise for each noise reading (std 0.316 m = variance 0.1 m^2,
    or std 0.1 m) over seeds 0..seeds-1, as markdown."""
    specs = [RunSpec(str(NOISE), engine, seed=k, overrides={"sensing.noise_std_m": std}) for std in stds_m for k in range(seeds)]
    outcomes = run_many(specs, "ray", workers, address)
    lines = [
        f"two_packages_noise on {engine}, {load_with_overrides(NOISE, {}).parameter_set} parameters, seeds 0-{seeds - 1}:",
        "",
        "| noise std [m] | collisions per seed | min clearance [m] |",
        "|---|---|---|",
    ]
    for i, std in enumerate(stds_m):
        runs = [o.metrics or {"collisions": "failed", "min_clearance_m": float("nan")} for o in outcomes[i * seeds : (i + 1) * seeds]]
        clear = [m["min_clearance_m"] for m in runs]
        lines.append(f"| {std:.3f} | {[m['collisions'] for m in runs]} | {min(clear):.3f} to {max(clear):.3f} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--engine", choices=("ideal", "mujoco"), default="mujoco")
    parser.add_argument("--params", choices=("paper", "physical"), default="physical")
    parser.add_argument("--out")
    parser.add_argument("--workers", type=int, default=1, help="runs at once (one Ray task each)")
    parser.add_argument("--address", help="join a running Ray cluster (auto or HOST:PORT) instead of starting a local Ray")
    parser.add_argument("--noise-seeds", action="store_true", help="instead: collisions of the noise scenario over seeds, both noise readings")
    args = parser.parse_args(argv)
    if args.noise_seeds:
        text = noise_seed_sweep(args.engine, workers=args.workers, address=args.address)
    else:
        text = markdown(run_sweeps(args.engine, args.params, args.workers, args.address), args.engine, args.params)
    print(text, end="")
    if args.out:
        write_atomic(args.out, text.encode())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
