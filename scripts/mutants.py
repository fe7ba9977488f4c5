"""Mutation testing of the CI gate: does `omnitwin check` catch realistic regressions?

    python scripts/mutants.py [--engine ideal|mujoco] [--json FILE] [--workers N] [--only ID,ID]

Each mutant is one small edit of the source, the kind of regression a change could bring in:
controller gains and filters, the FICA sets, allocation and wheel ownership, sensing latency, the
plant's constants, drive limits. Each is applied to a temporary copy of the package, and the copy
runs the same check CI runs (tests/test_check.py): every checked scenario (scenarios/ except soak/
and extra/) on the ideal engine with both parameter sets, or the paper and fault scenarios on the
twin with the physical set, each at the ensemble size its bounds are for. A mutant is detected when
the check fails (exit 1: rows outside their bounds) or cannot run (any other exit; CI fails too,
reported as "crashed"). The scenario files run one at a time, cheapest first, and a mutant stops at
the first file that fails (CI would be red); a missed mutant runs them all. First the unmutated
copy runs the same check: it must pass, or the detections mean nothing and the script stops.

The JSON holds every mutant's result, its failing rows, and `detection_rate` (detected / mutants).
The mutants here are what the gate was designed against; a gate tuned to them proves little, so
judge it also on edits that are not in this list.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("omnitwin", "controllers")


@dataclass(frozen=True)
class Mutant:
    id: str
    what: str
    file: str
    old: str
    new: str


MUTANTS = (
    Mutant(
        "fstc_gain_a_half",
        "FSTC surface gain a 3.0 -> 1.5 /s",
        "controllers/fstc.py",
        "surface_gain_a_per_s0: float = 3.0",
        "surface_gain_a_per_s0: float = 1.5",
    ),
    Mutant("fstc_gain_b_double", "FSTC surface gain b 0.2 -> 0.4 s", "controllers/fstc.py", "surface_gain_b_s: float = 0.2", "surface_gain_b_s: float = 0.4"),
    Mutant(
        "fstc_filter_100ms",
        "FSTC derivative low-pass 50 -> 100 ms",
        "controllers/fstc.py",
        "derivative_filter_s: float = 0.05",
        "derivative_filter_s: float = 0.1",
    ),
    Mutant(
        "fstc_singleton_ps",
        "FSTC output singletons PS/NS 3 -> 2 V",
        "controllers/fstc.py",
        "(-10.0, -8.0, -3.0, 0.0, 3.0, 8.0, 10.0)",
        "(-10.0, -8.0, -2.0, 0.0, 2.0, 8.0, 10.0)",
    ),
    Mutant(
        "fica_near_0p2", "FICA Near set 0.3 -> 0.2 m", "controllers/fica.py", "(0.3, 0.3, 0.7),  # N (left shoulder)", "(0.2, 0.2, 0.7),  # N (left shoulder)"
    ),
    Mutant(
        "fica_far_1p0",
        "FICA Far set starts at 1.3 -> 1.0 m",
        "controllers/fica.py",
        "(0.7, 1.3, 1.3),  # F (right shoulder)",
        "(0.7, 1.0, 1.0),  # F (right shoulder)",
    ),
    Mutant(
        "owner_farther",
        "a wheel under two footprints goes to the farther package",
        "omnitwin/model/geometry.py",
        "order = np.lexsort((package, dist.reshape(-1)[entry], wheels))",
        "order = np.lexsort((package, -dist.reshape(-1)[entry], wheels))",
    ),
    Mutant(
        "allocation_half_wheels",
        "allocation drives only the wheels of even index under a package",
        "controllers/allocation.py",
        "    voltages[member, wheel] = np.sum(",
        "    member, wheel, package = member[wheel % 2 == 0], wheel[wheel % 2 == 0], package[wheel % 2 == 0]\n    voltages[member, wheel] = np.sum(",
    ),
    Mutant(
        "sensing_one_frame_late",
        "the camera delivers frames one control period older than its latency",
        "omnitwin/sim/sensing.py",
        "cutoff = t_s - self.latency_s + self._eps",
        "cutoff = t_s - self.latency_s - 0.01 + self._eps",
    ),
    Mutant(
        "plant_viscous_plus20",
        "package viscous friction mu 98 -> 118 N s/m",
        "omnitwin/model/params.py",
        "package_viscous_n_s_per_m: float = 98.0",
        "package_viscous_n_s_per_m: float = 118.0",
    ),
    Mutant(
        "plant_back_emf_plus10",
        "motor back-EMF constant 0.045 -> 0.0495 V s/rad",
        "omnitwin/model/params.py",
        "back_emf_v_s_per_rad: float = 0.045",
        "back_emf_v_s_per_rad: float = 0.0495",
    ),
    Mutant(
        "drive_cap_80",
        "the drive caps every wheel at 80 % of its voltage limit",
        "omnitwin/sim/drive.py",
        "self.cap_v[b] = voltage_cap_v(limits, k_v)",
        "self.cap_v[b] = 0.8 * voltage_cap_v(limits, k_v)",
    ),
    Mutant(
        "drive_slew_half",
        "the drive's rim acceleration limit halved",
        "omnitwin/sim/drive.py",
        "self.max_step_v[b] = limits.max_rim_accel_m_per_s2 / k_v * self.period_s",
        "self.max_step_v[b] = 0.5 * limits.max_rim_accel_m_per_s2 / k_v * self.period_s",
    ),
    Mutant(
        "pid_integral_double",
        "PID integral time Ti halved (Ki doubled)",
        "controllers/pid.py",
        "return cls(kp_v_per_m=kp, ki_v_per_m_s=kp / ti, kd_v_s_per_m=kp * lag_s)",
        "return cls(kp_v_per_m=kp, ki_v_per_m_s=2 * kp / ti, kd_v_s_per_m=kp * lag_s)",
    ),
)


def checked_scenarios(root: Path, engine: str, subset: str = "ci") -> tuple[list[Path], list[str]]:
    """The scenario files and extra flags of CI's check on this engine (tests/test_check.py);
    subset "paper": only scenarios/paper/ (a subset of CI's rows: what it detects, CI detects)."""
    files = sorted(p for p in (root / "scenarios").rglob("*.toml") if not p.name.endswith(".expect.toml") and p.parent.name not in ("soak", "extra"))
    if subset == "paper":
        files = [p for p in files if p.parent.name == "paper"]
    if engine == "mujoco":
        return [p for p in files if p.parent.name in ("paper", "faults")], ["--params", "physical"]
    return files, []


def snapshot(pristine: Path) -> None:
    """The tree as it is now (packages and scenarios with their sidecars): edits made while the
    mutants run do not leak into them."""
    for name in (*PACKAGES, "scenarios"):
        shutil.copytree(ROOT / name, pristine / name, ignore=shutil.ignore_patterns("__pycache__"))


def apply(pristine: Path, copy: Path, mutant: Mutant | None) -> None:
    for name in (*PACKAGES, "scenarios"):
        shutil.rmtree(copy / name, ignore_errors=True)
        shutil.copytree(pristine / name, copy / name)
    if not (copy / "models").exists():  # data the package finds beside itself (the MJCF assets)
        (copy / "models").symlink_to(ROOT / "models")
    if mutant is None:
        return
    path = copy / mutant.file
    text = path.read_text()
    if text.count(mutant.old) != 1:
        raise SystemExit(f"mutants.py: error: {mutant.id}: {mutant.file} holds {text.count(mutant.old)} copies of the text to replace (expected 1)")
    path.write_text(text.replace(mutant.old, mutant.new))


# cheapest first: a mutant is detected as soon as one file fails, as CI fails on its first red row
COST_ORDER = ("fstc_case1", "fstc_case2", "pid_case1", "pid_case2", "two_packages", "two_packages_noise", "shared_wheels", "static_obstacle")


def _order(files: list[Path]) -> list[Path]:
    rank = {name: i for i, name in enumerate(COST_ORDER)}
    return sorted(files, key=lambda p: (rank.get(p.stem, len(rank)), p.name))


def _check_files(copy: Path, files: list[Path], engine: str, workers: int, out: Path, extra: list[str]) -> tuple[int, dict, str]:
    shutil.rmtree(out, ignore_errors=True)
    env = {**os.environ, "PYTHONPATH": str(copy)}
    cmd = [sys.executable, "-m", "omnitwin", "check", *map(str, files), "--engine", engine, "--out", str(out), "--workers", str(workers), "--quiet", *extra]
    proc = subprocess.Popen(cmd, cwd=copy, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        _, stderr = proc.communicate()
    except BaseException:  # Ctrl-C or SIGTERM (main): the check stops with us, its temporary copy is removed after
        proc.terminate()
        try:
            proc.communicate(timeout=30)  # reads its pipe: a child blocked on a full pipe still exits
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.communicate()
        raise
    report = json.loads((out / "check.json").read_text()) if (out / "check.json").exists() else {}
    return proc.returncode, report, (stderr.strip().splitlines() or [""])[-1]


def run_check(copy: Path, engine: str, workers: int, out: Path, subset: str, stop_early: bool = True) -> dict:
    """CI's check on the copy, one scenario file at a time (cheapest first); with stop_early, up to
    the first file that fails (CI fails then too)."""
    files, extra = checked_scenarios(copy, engine, subset)
    t0 = time.perf_counter()
    failed, rows, code, tail = [], 0, 0, ""
    for path in _order(files):
        code, report, tail = _check_files(copy, [path], engine, workers, out, extra)
        rows += len(report.get("rows", []))
        failed += [
            f"{r['scenario']}/{r['parameter_set']}: {r['metric']} = {r['measured']} outside {r['bound']}" for r in report.get("rows", []) if not r["passed"]
        ]
        if code != 0 and stop_early:
            break
    status = {0: "missed", 1: "detected"}.get(code, "crashed")
    return {
        "status": status,
        "exit": code,
        "failed_rows": failed,
        "rows": rows,
        "seconds": round(time.perf_counter() - t0, 1),
        "stderr": tail if code not in (0, 1) else "",
    }


def _stop(signum, frame) -> None:
    raise KeyboardInterrupt


def main() -> int:
    signal.signal(signal.SIGTERM, _stop)  # as Ctrl-C: the running check is stopped and the temporary copy removed
    try:
        return _main()
    except KeyboardInterrupt:
        print("mutants.py: interrupted; the running check was stopped and the temporary copy removed", file=sys.stderr)
        return 130


def _main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--engine", choices=("ideal", "mujoco"), default="ideal")
    parser.add_argument("--json", help="write the results here")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--only", help="comma-separated mutant ids (default: all)")
    parser.add_argument("--no-baseline", action="store_true", help="skip the unmutated run (only when it was just shown to pass: say so)")
    parser.add_argument(
        "--subset",
        choices=("ci", "paper"),
        default="ci",
        help="ci: every scenario CI checks (default); paper: scenarios/paper only (cheaper; a lower bound on CI's detections)",
    )
    args = parser.parse_args()
    chosen = [m for m in MUTANTS if not args.only or m.id in args.only.split(",")]
    results = []
    with tempfile.TemporaryDirectory(prefix="omnitwin-mutants-") as tmp:
        pristine, copy, out = Path(tmp) / "pristine", Path(tmp) / "src", Path(tmp) / "out"
        snapshot(pristine)
        copy.mkdir()
        apply(pristine, copy, None)
        baseline = {"status": "skipped"} if args.no_baseline else run_check(copy, args.engine, args.workers, out, args.subset)
        print(f"baseline: {baseline['status']} ({baseline.get('rows')} rows, {baseline.get('seconds')} s)", flush=True)
        if baseline["status"] not in ("missed", "skipped"):
            print("mutants.py: the unmutated copy fails the check:", *baseline["failed_rows"][:10], baseline["stderr"], sep="\n  ", file=sys.stderr)
            return 1
        for mutant in chosen:
            apply(pristine, copy, mutant)
            r = {"id": mutant.id, "what": mutant.what, "file": mutant.file, **run_check(copy, args.engine, args.workers, out, args.subset)}
            results.append(r)
            rows = "; ".join(r["failed_rows"][:3]) + (f" (+{len(r['failed_rows']) - 3} more)" if len(r["failed_rows"]) > 3 else "")
            print(f"{mutant.id:24s} {r['status']:8s} {r['seconds']:7.1f} s  {rows or r['stderr']}", flush=True)
    detected = sum(1 for r in results if r["status"] != "missed")
    rate = detected / len(results) if results else 0.0
    print(f"detected {detected} of {len(results)} ({100 * rate:.0f} %) on the {args.engine} engine, {args.subset} scenarios")
    if args.json:
        Path(args.json).write_text(
            json.dumps(
                {"engine": args.engine, "subset": args.subset, "baseline": baseline, "mutants": results, "detected": detected, "detection_rate": rate}, indent=1
            )
            + "\n"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
