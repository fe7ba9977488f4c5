"""Show that a change leaves every paper scenario's metrics bit-identical on this machine.

    python scripts/same_metrics.py write BEFORE.json     # on the code before the change
    python scripts/same_metrics.py compare BEFORE.json   # on the code after it: exit 1 on any difference

Runs member 0 (the scenario exactly as written) of every file in scenarios/paper/ on both
engines with the file's own parameter set, and compares every metric except the wall-clock ones
(wall time, real-time factor) with ==, float for float. Floats are compared through repr, so
1e-17 differences count. Metrics that did not exist when BEFORE.json was written are listed,
not compared.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

try:  # the layout after the restructure
    from omnitwin.scenario.load import load_scenario
    from omnitwin.sim.runner import run_scenario
except ImportError:  # the flat layout before it
    from omnitwin.runner import run_scenario  # type: ignore[no-redef]

    from omnitwin.scenario import load_scenario  # type: ignore[no-redef]

ROOT = Path(__file__).resolve().parents[1]
WALL_CLOCK_KEYS = {"wall_time_s", "real_time_factor"}


def measure(engines: tuple[str, ...] = ("ideal", "mujoco")) -> dict:
    out = {}
    for path in sorted(p for p in (ROOT / "scenarios" / "paper").glob("*.toml") if not p.name.endswith(".expect.toml")):
        scenario = load_scenario(path)
        for engine in engines:
            metrics = run_scenario(scenario, engine).metrics
            out[f"{scenario.name}.{engine}"] = {k: v for k, v in metrics.items() if k not in WALL_CLOCK_KEYS}
            print(f"measured {scenario.name} on {engine}", file=sys.stderr)
    return json.loads(json.dumps(out, default=repr))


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
    if len(argv) != 2 or argv[0] not in ("write", "compare"):
        print(__doc__, file=sys.stderr)
        return 2
    mode, file = argv
    now = measure()
    if mode == "write":
        Path(file).write_text(json.dumps(now, indent=1, sort_keys=True))
        return 0
    before = json.loads(Path(file).read_text())
    differ = [k for k in sorted(set(before) | set(now)) if k not in before or k not in now or _common(before[k], now[k]) != before[k]]
    for k in differ:
        print(f"DIFFERS: {k}")
    added = sorted({f"{key}" for k in set(before) & set(now) for key in _added(before[k], now[k])})
    if added:
        print(f"metrics added since (not compared): {', '.join(added)}")
    print(f"{len(now) - len(differ)} of {len(now)} runs bit-identical")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
