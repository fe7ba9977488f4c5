"""A sweep's results: one flat row per run, journalled as runs finish, compacted to results.parquet.

The journal is a folder of one-row Parquet files, ``DIR/parts/<run_id>.parquet``, each written to a
temporary and renamed into place (omnitwin.io.atomic), so a sweep killed at any moment leaves
only whole rows: it loses the runs in flight, never a finished one. ``--resume`` skips every run
whose part exists (failed rows included: they had their retry). :func:`compact` gathers the parts
into ``DIR/results.parquet`` in the sweep's own order.

Columns: scenario (the path), engine, parameter_set, seed, member, run_id, each varied key (a list
value as JSON text), status (ok, failed, diverged), error, wall_time_s (the task, load included),
node (Ray node id), host, attempts, then every metric: run metrics by name (scenario_name,
collisions, min_clearance_m, ...), per-package metrics as ``NAME.metric`` (``P1.final_path_error_m``),
nested tables with dotted names (``feed.delivered``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from omnitwin.io.atomic import remove_stale_temporaries, write_atomic
from omnitwin.io.paths import output_path
from omnitwin.sim.executor import RunOutcome

PARTS = "parts"
RESULTS = "results.parquet"
_SPEC_METRICS = {"scenario": "scenario_name", "engine": None, "parameter_set": None, "seed": None}


def _scalar(value: Any) -> Any:
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return json.dumps(value, default=str)


def flatten_metrics(metrics: dict) -> dict[str, Any]:
    """Metrics as flat columns; see the module docstring for the names."""
    out: dict[str, Any] = {}
    for key, value in metrics.items():
        if key in _SPEC_METRICS:
            if column := _SPEC_METRICS[key]:
                out[column] = value
        elif key == "packages":
            for package in value:
                out.update({f"{package['name']}.{k}": _scalar(v) for k, v in package.items() if k != "name"})
        elif isinstance(value, dict):
            out.update({f"{key}.{k}": _scalar(v) for k, v in value.items()})
        else:
            out[key] = _scalar(value)
    if "wall_time_s" in out:
        out["run_wall_time_s"] = out.pop("wall_time_s")  # the simulation alone; wall_time_s is the task's
    return out


def outcome_row(outcome: RunOutcome, varied: list[str]) -> dict[str, Any]:
    spec, metrics = outcome.spec, outcome.metrics or {}
    row: dict[str, Any] = {
        "scenario": spec.scenario,
        "engine": spec.engine,
        "parameter_set": metrics.get("parameter_set", spec.parameter_set),
        "seed": metrics.get("seed", spec.seed),
        "member": spec.member,
        "run_id": spec.run_id,
    }
    row.update({key: _scalar(spec.overrides.get(key)) for key in varied})
    row.update(
        status=outcome.status,
        error=outcome.error,
        wall_time_s=outcome.wall_time_s,
        node=outcome.node,
        host=outcome.host,
        attempts=outcome.attempts,
    )
    row.update(flatten_metrics(metrics))
    return row


class Journal:
    """The parts folder of one sweep output folder."""

    def __init__(self, out_dir: Path) -> None:
        self.out_dir = out_dir
        self.parts = output_path(out_dir, PARTS)  # a symlink out of the folder is refused here

    def exists(self) -> bool:
        return self.parts.is_dir() and any(self.parts.glob("*.parquet"))

    def open(self) -> None:
        self.parts.mkdir(parents=True, exist_ok=True)
        remove_stale_temporaries(self.parts)  # a killed sweep's half-written part

    def done(self) -> set[str]:
        return {p.stem for p in self.parts.glob("*.parquet")} if self.parts.is_dir() else set()

    def write(self, row: dict[str, Any]) -> None:
        sink = pa.BufferOutputStream()
        pq.write_table(pa.Table.from_pylist([row]), sink)
        write_atomic(output_path(self.parts, f"{row['run_id']}.parquet"), sink.getvalue().to_pybytes())

    def compact(self, order: list[str]) -> pa.Table:
        """All parts as one table, in the order of run ids given (others after), to results.parquet."""
        tables = [pq.read_table(p) for p in sorted(self.parts.glob("*.parquet"))]
        if not tables:
            table = pa.table({"run_id": pa.array([], pa.string()), "status": pa.array([], pa.string())})
        else:
            table = pa.concat_tables(tables, promote_options="permissive")
            rank = {run_id: i for i, run_id in enumerate(order)}
            ids = table.column("run_id").to_pylist()
            table = table.take(sorted(range(len(ids)), key=lambda i: (rank.get(ids[i], len(rank)), ids[i])))
        sink = pa.BufferOutputStream()
        pq.write_table(table, sink)
        write_atomic(output_path(self.out_dir, RESULTS), sink.getvalue().to_pybytes())
        return table
