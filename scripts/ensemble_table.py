"""Markdown table of the fitted ensembles (runs/ensembles/*.members.json): collision and delivery
rates per scenario, engine and parameter set, with the ensemble size and the mean wall time per run."""

import json
import sys
from pathlib import Path

from omnitwin.scenario.expect import DELIVERY_TOLERANCE_M

ORDER = ("paper", "faults", "crowding")


def main(folder: str = "runs/ensembles") -> None:
    files = sorted(Path(folder).glob("*.members.json"))
    print("| scenario | engine | set | members | collision rate | delivery rate per package | wall s/run |")
    print("|---|---|---|---|---|---|---|")
    for f in files:
        d = json.loads(f.read_text())
        ms = d["members"]
        n = len(ms)
        coll = sum(1 for m in ms if m["collisions"] >= 1)
        names = [p["name"] for p in ms[0]["packages"] if p.get("final_path_error_m") is not None]
        deliv = []
        for name in names:
            k = sum(
                1
                for m in ms
                for p in m["packages"]
                if p["name"] == name and p["final_path_error_m"] is not None and p["final_path_error_m"] <= DELIVERY_TOLERANCE_M
            )
            deliv.append(f"{name} {k}/{n}")
        wall = sum(m["wall_time_s"] for m in ms) / n
        print(f"| {d['scenario']} | {d['engine']} | {d['parameter_set']} | {n} | {coll}/{n} | {', '.join(deliv)} | {wall:.1f} |")


if __name__ == "__main__":
    main(*sys.argv[1:])
