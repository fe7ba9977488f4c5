"""docs/results.md's side-by-side table from scripts/controller_ensembles.py's files: each controller on
the same members, the ideal engine and the twin in one cell ("ideal / twin").

    python scripts/controller_tables.py --ideal DIR --twin DIR [--members 4] FILE...

A row per scenario and controller; members 0..N-1 of both engines (the first N of each file).
Metrics as in controller_ensembles.summary; "-" where an engine has no such figure (the ideal
engine has no yaw dynamics and no contact) or the file is missing.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from controller_ensembles import _f, summary

from omnitwin.scenario.load import load_scenario

COLUMNS = (
    ("collision rate", "collision_rate", 2),
    ("delivered", None, 0),
    ("yaw p95 [deg]", "yaw_p95_deg_p95", 2),
    ("yaw max [deg]", "yaw_max_deg_max", 2),
    ("contact loss (max)", "contact_loss_max", 4),
    ("slip max [m/s]", "slip_max_m_per_s", 3),
    ("convergence / bound (median)", "convergence_over_bound_median", 2),
)


def _load(folder: Path, name: str, engine: str, controller: str, members: int) -> dict | None:
    file = folder / f"{name}.{engine}.{controller}.physical.json"
    if not file.exists():
        return None
    data = json.loads(file.read_text())
    if len(data["members"]) < members:
        return None
    data["members"], data["bounds_s"] = data["members"][:members], data["bounds_s"][:members]
    return summary(data)


def _cell(s: dict | None, key: str | None, digits: int) -> str:
    if s is None:
        return "-"
    if key is None:
        return f"{s['delivered']}/{s['to_deliver']}"
    return _f(s[key], digits) if s[key] is not None else "-"


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--ideal", required=True)
    ap.add_argument("--twin", required=True)
    ap.add_argument("--members", type=int, default=4)
    ap.add_argument("--controllers", default="pose,fstc,pid")
    a = ap.parse_args(argv)
    print("| scenario | controller | " + " | ".join(c[0] + " (ideal / twin)" for c in COLUMNS) + " |")
    print("|---" * (2 + len(COLUMNS)) + "|")
    for f in a.files:
        name = load_scenario(f).name
        for c in a.controllers.split(","):
            ideal = _load(Path(a.ideal), name, "ideal", c, a.members)
            twin = _load(Path(a.twin), name, "mujoco", c, a.members)
            cells = [f"{_cell(ideal, key, d)} / {_cell(twin, key, d)}" for _, key, d in COLUMNS]
            print(f"| {name} | {c} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
