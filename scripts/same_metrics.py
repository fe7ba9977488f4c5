"""Show that a change leaves every paper scenario's metrics bit-identical on this machine.

    python scripts/same_metrics.py write BEFORE.json     # on the code before the change
    python scripts/same_metrics.py compare BEFORE.json   # on the code after it: exit 1 on any difference

Runs member 0 (the scenario exactly as written) of every file in scenarios/paper/ on both
engines with the file's own parameter set, and compares every metric except the wall-clock ones
(wall time, real-time factor) with ==, float for float. Floats are compared through repr, so
1e-17 differences count. Metrics that BEFORE does not have (added since) are listed, not compared:
every metric BEFORE has must be there and equal.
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
    for path in sorted((ROOT / "scenarios" / "paper").glob("*.toml")):
        scenario = load_scenario(path)
        for engine in engines:
            metrics = run_scenario(scenario, engine).metrics
            out[f"{scenario.name}.{engine}"] = {k: v for k, v in metrics.items() if k not in WALL_CLOCK_KEYS}
            print(f"measured {scenario.name} on {engine}", file=sys.stderr)
    return json.loads(json.dumps(out, default=repr))


def _restrict(now, before, added: set[str], key: str = ""):
    """now, with the dict keys before does not have dropped (recorded in added), recursively."""
    if isinstance(now, dict) and isinstance(before, dict):
        added.update(f"{key}{k}" for k in set(now) - set(before))
        return {k: _restrict(now[k], before[k], added, f"{key}{k}.") if k in before else now[k] for k in now if k in before}
    if isinstance(now, list) and isinstance(before, list) and len(now) == len(before):
        return [_restrict(a, b, added, f"{key}[].") for a, b in zip(now, before, strict=True)]
    return now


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
    added: set[str] = set()
    now_known = {k: _restrict(now[k], before[k], added) if k in now and k in before else now.get(k) for k in set(before) | set(now)}
    differ = [k for k in sorted(set(before) | set(now)) if before.get(k) != now_known.get(k)]
    if added:
        print(f"added metrics (not compared): {', '.join(sorted(added))}")
    for k in differ:
        print(f"DIFFERS: {k}")
    print(f"{len(now) - len(differ)} of {len(now)} runs bit-identical")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
