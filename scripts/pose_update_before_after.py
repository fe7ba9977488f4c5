"""The pose controller's update alone, another checkout's controllers/pose.py against this one's,
alternating step by step in one process on one replayed sequence of measured poses (four_packages,
physical set, the ideal engine's run with pose), so both see the same inputs and the same machine.

    python scripts/pose_update_before_after.py OLD_CHECKOUT/controllers/pose.py [--repeats 5] [--json OUT]

The other file is loaded as its own module; it imports this checkout's other controllers modules.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
import time
from pathlib import Path

from omnitwin.model.params import parameter_set
from omnitwin.scenario.load import load_scenario
from omnitwin.scenario.schema import with_controller
from omnitwin.sim.pose import build_pose_controller
from omnitwin.sim.runner import run_scenario

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old_pose_py")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json")
    args = ap.parse_args()
    spec = importlib.util.spec_from_file_location("pose_before", args.old_pose_py)
    assert spec is not None and spec.loader is not None
    before = importlib.util.module_from_spec(spec)
    sys.modules["pose_before"] = before  # dataclasses look their module up
    spec.loader.exec_module(before)
    params = parameter_set("physical")
    scenario = with_controller(load_scenario(ROOT / "scenarios" / "paper" / "four_packages.toml", engine="ideal"), "pose")
    run = run_scenario(scenario, "ideal", params=params)
    ms: dict[str, list[float]] = {"before": [], "after": []}
    for _ in range(args.repeats):
        after = build_pose_controller(scenario, params)
        controllers = {"after": after, "before": before.PoseController(after.packages, after.floor, after.settings)}
        total = dict.fromkeys(controllers, 0.0)
        for k, t in enumerate(run.t_s):
            for name in sorted(controllers, reverse=bool(k % 2)):  # who goes first alternates
                start = time.perf_counter()
                controllers[name].update(float(t), run.measured_xyyaw[k])
                total[name] += time.perf_counter() - start
        for name in ms:
            ms[name].append(1e3 * total[name] / len(run.t_s))
    out = {"ms_per_update": ms, "after_over_before": [a / b for a, b in zip(ms["after"], ms["before"], strict=True)], "updates": len(run.t_s)}
    print(json.dumps(out))
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
