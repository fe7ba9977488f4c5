"""Run ensemble members one at a time and append each one's metrics to a JSON-lines file, so that a
long fit (the twin: tens of seconds per member) can be stopped and resumed, and whatever finished is
usable. Then `--merge` writes the members.json that `suggest-expect --members-from` reads.

    python scripts/fit_members.py OUT SCENARIO:ENGINE:SET:FIRST:LAST [...]   # runs, round-robin
    python scripts/fit_members.py OUT --merge                                 # *.jsonl -> *.members.json

Members already in the file are skipped. Groups are interleaved one member at a time, so every group
grows evenly when the run is cut short.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from omnitwin.scenario.load import load_scenario
from omnitwin.sim.executor import RunSpec, execute_spec


def _lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()] if path.exists() else []


def merge(out: Path) -> None:
    for path in sorted(out.glob("*.jsonl")):
        members = sorted(_lines(path), key=lambda m: m["member"])
        name, engine, pset = path.name.removesuffix(".jsonl").split(".")
        target = out / f"{name}.{engine}.{pset}.members.json"
        target.write_text(json.dumps({"scenario": name, "engine": engine, "parameter_set": pset, "members": members}, indent=1) + "\n")
        print(f"{target}: {len(members)} members ({', '.join(str(m['member']) for m in members)})")


def run(out: Path, groups: list[str]) -> None:
    queues = []
    for g in groups:
        file, engine, pset, first, last = g.rsplit(":", 4)
        scenario = load_scenario(file, engine=engine)
        path = out / f"{scenario.name}.{engine}.{pset}.jsonl"
        done = {m["member"] for m in _lines(path)}
        queues.append((scenario, engine, pset, path, [k for k in range(int(first), int(last) + 1) if k not in done]))
    while any(q[4] for q in queues):
        for scenario, engine, pset, path, todo in queues:
            if not todo:
                continue
            k = todo.pop(0)
            t0 = time.perf_counter()
            outcome = execute_spec(RunSpec(scenario, engine, pset, member=k))
            if outcome.metrics is None:  # a fit must not skip the members that failed
                raise SystemExit(f"{scenario.name} {engine} {pset} member {k}: {outcome.error}")
            metrics = outcome.metrics
            with path.open("a") as f:
                f.write(json.dumps(metrics) + "\n")
            print(f"{time.strftime('%H:%M:%S')} {scenario.name} {engine} {pset} member {k}: {time.perf_counter() - t0:.1f} s", flush=True)


if __name__ == "__main__":
    out_dir = Path(sys.argv[1])
    out_dir.mkdir(parents=True, exist_ok=True)
    if sys.argv[2:] == ["--merge"]:
        merge(out_dir)
    else:
        run(out_dir, sys.argv[2:])
