"""Issue 26's comparison: the same ensemble members under the file's (Gaussian) sensing and under
the camera model, from controller_ensembles.py's JSON files.

    python scripts/camera_table.py DIR [--gaussian GDIR] [--members N] SCENARIO.CONTROLLER...

DIR holds <scenario>.mujoco.<controller>.physical.camera.json (``controller_ensembles.py
--sensing camera``), GDIR (default DIR) the same name without .camera (the file's sensing); both
are cut to their first N members (default: the camera file's), so the rows compare the same members.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from controller_ensembles import summary  # scripts/ is the working folder's sibling: run from the repository root

HEADER = (
    "| scenario | controller | sensing | N | collision rate | delivered | min clearance [m] (min) "
    "| detection rate (min) | position error p95 [mm] (max) | yaw error p95 [deg] (max) |\n" + "|---" * 10 + "|"
)


def _row(data: dict, sensing: str) -> str:
    s = summary(data)
    members = data["members"]
    clearance = min((m["min_clearance_m"] for m in members if m.get("min_clearance_m") is not None), default=None)
    cams = [m["camera"] for m in members if "camera" in m]
    cam = "| - | - | - |"
    if cams:
        rate = min(c["detection_rate"] for c in cams)
        pos = max(c["position_error_p95_m"] for c in cams) * 1e3
        yaw = max(c["yaw_error_p95_deg"] for c in cams)
        cam = f"| {rate:.4f} | {pos:.1f} | {yaw:.2f} |"
    clear = "-" if clearance is None else f"{clearance:.3f}"
    head = f"| {data['scenario']} | {data['controller']} | {sensing} | {s['members']}"
    return f"{head} | {s['collision_rate']:.2f} | {s['delivered']}/{s['to_deliver']} | {clear} {cam}"


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("cases", nargs="+", help="scenario.controller, e.g. four_packages.pose")
    ap.add_argument("--members", type=int)
    ap.add_argument("--gaussian", help="folder of the file-sensing JSON (default: DIR)")
    a = ap.parse_args(argv)
    print(HEADER)
    for case in a.cases:
        scenario, controller = case.rsplit(".", 1)
        name = f"{scenario}.mujoco.{controller}.physical"
        base = Path(a.dir) / name
        camera = json.loads((Path(a.dir) / f"{name}.camera.json").read_text())
        gaussian = json.loads((Path(a.gaussian or a.dir) / f"{name}.json").read_text())
        n = a.members or len(camera["members"])
        for data, sensing in ((gaussian, "file (Gaussian)"), (camera, "camera")):
            if len(data["members"]) < n:
                raise SystemExit(f"{base}: {len(data['members'])} members of {sensing}, fewer than {n}")
            data["members"], data["bounds_s"] = data["members"][:n], data["bounds_s"][:n]
            print(_row(data, sensing))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
