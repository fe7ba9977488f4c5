"""Show that a change leaves every paper scenario's metrics bit-identical on this machine.

    python scripts/same_metrics.py write BEFORE.json     # on the code before the change
    python scripts/same_metrics.py compare BEFORE.json   # on the code after it: exit 1 on any difference

Runs member 0 (the scenario exactly as written) of every file in scenarios/paper/ on both
engines with the file's own parameter set, and compares every metric except the wall-clock ones
(wall time, real-time factor) with ==, float for float. Floats are compared through repr, so
1e-17 differences count. Metrics that did not exist when BEFORE.json was written are listed,
not compared. A run that differs is printed with its largest relative difference in any metric.

Options (the same for write and compare): ``--dirs paper,extra,...`` (folders of scenarios/),
``--engines ideal,mujoco``, ``--params paper,physical`` (each run on each set, instead of the
file's own), ``--controller pose`` (every tracked package switched), ``--max-duration S`` (runs
cut to S simulated seconds, for the soak file).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

try:  # the layout after the restructure
    from omnitwin.model.params import parameter_set
    from omnitwin.scenario.load import load_scenario
    from omnitwin.scenario.schema import with_controller
    from omnitwin.sim.runner import run_scenario
except ImportError:  # the flat layout before it (without --params and --controller)
    from omnitwin.runner import run_scenario  # type: ignore[no-redef]

    from omnitwin.scenario import load_scenario  # type: ignore[no-redef]

ROOT = Path(__file__).resolve().parents[1]
WALL_CLOCK_KEYS = {"wall_time_s", "real_time_factor"}


def measure(engines=("ideal", "mujoco"), dirs=("paper",), params=(), controller="", max_duration_s=0.0) -> dict:
    out = {}
    paths = sorted(p for d in dirs for p in (ROOT / "scenarios" / d).glob("*.toml") if not p.name.endswith(".expect.toml"))
    for path in paths:
        scenario = load_scenario(path)
        if controller:
            scenario = with_controller(scenario, controller)
        if max_duration_s and scenario.duration_s > max_duration_s:
            scenario = scenario.with_overrides(duration_s=max_duration_s)
        for engine in engines:
            for name in params or (None,):
                kwargs = {"params": parameter_set(name)} if name else {}
                metrics = run_scenario(scenario, engine, **kwargs).metrics
                key = ("" if dirs == ("paper",) else f"{path.parent.name}/") + f"{scenario.name}.{engine}" + (f".{name}" if name else "")
                out[key] = {k: v for k, v in metrics.items() if k not in WALL_CLOCK_KEYS}
                print(f"measured {key}", file=sys.stderr)
    return json.loads(json.dumps(out, default=repr))


def largest_difference(before, now, key: str = "") -> tuple[float, str]:
    """The largest relative difference |a - b| / max(|a|, |b|) between two floats of the same place, and where."""
    if isinstance(before, dict) and isinstance(now, dict):
        return max((largest_difference(before[k], now[k], f"{key}.{k}") for k in before.keys() & now.keys()), default=(0.0, ""))
    if isinstance(before, list) and isinstance(now, list) and len(before) == len(now):
        return max((largest_difference(b, n, f"{key}[{i}]") for i, (b, n) in enumerate(zip(before, now, strict=True))), default=(0.0, ""))
    if isinstance(before, float) and isinstance(now, float) and before != now:
        if not (math.isfinite(before) and math.isfinite(now)):
            return math.inf, key
        return abs(before - now) / max(abs(before), abs(now)), key
    return (0.0, "") if before == now else (math.inf, key)


def _common(before, now):
    """now restricted to the keys before has (metrics added later are not a difference)."""
    if isinstance(before, dict) and isinstance(now, dict):
        return {k: _common(v, now[k]) if k in now else object() for k, v in before.items()}
    if isinstance(before, list) and isinstance(now, list) and len(before) == len(now):
        return [_common(b, n) for b, n in zip(before, now, strict=True)]
    return now


def _added(before, now, prefix: str = "") -> set[str]:
    if isinstance(before, dict) and isinstance(now, dict):
        out = {prefix + k for k in now if k not in before}
        for k in before.keys() & now.keys():
            out |= _added(before[k], now[k], prefix + k + ".")
        return out
    if isinstance(before, list) and isinstance(now, list):
        return set().union(*(_added(b, n, prefix) for b, n in zip(before, now, strict=False))) if before else set()
    return set()


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(usage=__doc__)
    ap.add_argument("mode", choices=("write", "compare"))
    ap.add_argument("file")
    ap.add_argument("--dirs", default="paper")
    ap.add_argument("--engines", default="ideal,mujoco")
    ap.add_argument("--params", default="")
    ap.add_argument("--controller", default="")
    ap.add_argument("--max-duration", type=float, default=0.0)
    args = ap.parse_args(argv)
    split = lambda text: tuple(t for t in text.split(",") if t)  # noqa: E731
    now = measure(split(args.engines), split(args.dirs), split(args.params), args.controller, args.max_duration)
    if args.mode == "write":
        Path(args.file).write_text(json.dumps(now, indent=1, sort_keys=True))
        return 0
    before = json.loads(Path(args.file).read_text())
    differ = [k for k in sorted(set(before) | set(now)) if k not in before or k not in now or _common(before[k], now[k]) != before[k]]
    for k in differ:
        size, where = largest_difference(before[k], now[k]) if k in before and k in now else (math.inf, "")
        print(f"DIFFERS: {k} (largest relative difference {size:.2g}{' at ' + where if where else ''})")
    added = sorted({f"{key}" for k in set(before) & set(now) for key in _added(before[k], now[k])})
    if added:
        print(f"metrics added since (not compared): {', '.join(added)}")
    print(f"{len(now) - len(differ)} of {len(now)} runs bit-identical")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
