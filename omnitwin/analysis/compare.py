"""Fidelity comparison: the same scenario, seed and controllers on the ideal and the MuJoCo engine.

``omnitwin compare SCENARIO`` runs both engines and writes, into ``--out``:

* ``<scenario>.compare.json``: the numbers (each run's own metrics unchanged, plus the
  comparison metrics of :mod:`omnitwin.analysis.fidelity`);
* ``<scenario>.compare.md``: a report saying in plain words whether the ideal model's conclusions
  (converges, avoids, delivers) survive real contact (:mod:`~omnitwin.analysis.verdict`,
  :mod:`~omnitwin.analysis.report`), with the figure that shows it;
* ``<scenario>.compare.paths.png`` / ``.error.png`` / ``.slip.png``: XY paths over the plan,
  tracking error (and clearance) against time, slip and traction demand against time
  (:mod:`~omnitwin.analysis.figures`);
* ``<scenario>.compare.rrd``: both runs in one recording, under ``/ideal`` and ``/mujoco``.

``omnitwin compare --all`` does this for every scenario in ``scenarios/paper/`` with both
parameter sets (``DIR/<parameter set>/...``) and writes ``DIR/summary.md``.

This module runs the two engines and writes the files. It re-exports the names callers used
from it before the split (``machine_info``, ``summary_markdown``, ``verdict_sentence``,
``DEFAULT_ENGINES``; omnitwin/analysis/bench.py imports ``machine_info`` from here).
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omnitwin.analysis.capture import ContactCapture
from omnitwin.analysis.fidelity import DEFAULT_ENGINES, compare_results, engine_series, run_labels
from omnitwin.analysis.figures import figure_error, figure_paths, figure_slip, png_bytes
from omnitwin.analysis.report import machine_info, report_markdown, summary_markdown
from omnitwin.analysis.verdict import verdict_sentence
from omnitwin.io.atomic import write_atomic, write_json_atomic
from omnitwin.io.recording import RerunRecorder, RrdFile, default_blueprint, recording_id
from omnitwin.model.params import parameter_set
from omnitwin.scenario.schema import Scenario
from omnitwin.scenario.sidecar import scenario_files
from omnitwin.sim.runner import run_scenario

__all__ = [
    "DEFAULT_ENGINES",
    "ComparisonFiles",
    "compare_scenario",
    "machine_info",
    "paper_scenarios",
    "summary_markdown",
    "verdict_sentence",
]


@dataclass
class ComparisonFiles:
    """The paths compare_scenario wrote: figures by key ("paths", "error", "slip"); rrd None without a recording."""

    json: Path
    markdown: Path
    figures: dict[str, Path]
    rrd: Path | None


def _run_both(
    scenario: Scenario,
    out_path: Path,
    engines: tuple[str, str],
    params: tuple[Any, Any],
    labels: tuple[str, str],
    record: bool,
    record_hz: float,
    progress: Any,
    stop_requested: Any,
) -> tuple[list[Any], list[ContactCapture], Path | None]:
    """Both runs, each with a ContactCapture and (record) a RerunRecorder into one .rrd at out_path."""
    rrd = None
    recorders: tuple[list[Any], list[Any]] = ([], [])
    if record:
        prefixes = tuple(f"/{x}" for x in labels)
        rrd = RrdFile(
            out_path,
            recording_id(scenario.name, "+".join(labels), scenario.seed),
            default_blueprint(scenario, prefixes),
            f"{scenario.name}: {labels[0]} vs {labels[1]}, seed {scenario.seed}",
        )
        for recs, prefix in zip(recorders, prefixes, strict=True):
            recs.append(RerunRecorder(rrd.path, record_hz, prefix, file=rrd))
    captures = [ContactCapture(), ContactCapture()]
    try:
        results = []
        for engine, p, cap, recs, label in zip(engines, params, captures, recorders, labels, strict=True):
            prog = progress(f"{scenario.name}/{label}") if progress is not None else None
            results.append(run_scenario(scenario, engine, (cap, *recs), progress=prog, params=p, stop_requested=stop_requested))
        if rrd is not None:
            rrd.close()
    except BaseException:
        if rrd is not None:
            rrd.discard()
        raise
    return results, captures, rrd.path if rrd is not None else None


def compare_scenario(
    scenario: Scenario,
    out_dir: Path,
    params_name: str | None = None,
    engines: tuple[str, str] = DEFAULT_ENGINES,
    record: bool = True,
    record_hz: float = 50.0,
    params: tuple[Any, Any] | None = None,
    progress: Any = None,
    stop_requested: Any = None,
) -> tuple[dict, ComparisonFiles]:
    """Run the scenario on both engines (same seed, same controllers) and write every output file.

    params_name: parameter set for both runs (default: the scenario's own); params: explicit
    (ConveyorParams, ConveyorParams) per run instead (tests: a different set stands in for
    MuJoCo); record_hz: rate of the .rrd recording [Hz]; progress: factory of a progress reporter
    per run (name -> reporter) or None; stop_requested: () -> bool, polled by the runner.
    Returns the comparison dict and the paths written.
    """
    if params is None:
        p = parameter_set(params_name or scenario.parameter_set)
        params = (p, p)
    labels = run_labels(engines[0], engines[1], params[0].name, params[1].name)
    stem = f"{scenario.name}.compare"
    (result_a, result_b), (cap_a, cap_b), rrd_path = _run_both(
        scenario, out_dir / f"{stem}.rrd", engines, params, labels, record, record_hz, progress, stop_requested
    )
    comparison = compare_results(result_a, result_b, cap_a, cap_b, labels)
    comparison["date"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    comparison["machine"] = machine_info()
    sa, sb = engine_series(result_a, cap_a), engine_series(result_b, cap_b)
    figures = {
        "paths": figure_paths(result_a, result_b, labels),
        "error": figure_error(result_a, result_b, sa, sb, labels),
        "slip": figure_slip(result_a, sa, sb, labels),
    }
    figure_files = {}
    for key, fig in figures.items():
        figure_files[key] = out_dir / f"{stem}.{key}.png"
        write_atomic(figure_files[key], png_bytes(fig))
    comparison["figures"] = {k: v.name for k, v in figure_files.items()}
    if rrd_path is not None:
        comparison["recording"] = rrd_path.name
    json_path, md_path = out_dir / f"{stem}.json", out_dir / f"{stem}.md"
    write_json_atomic(json_path, comparison)
    write_atomic(md_path, report_markdown(comparison, comparison["figures"], scenario).encode())
    return comparison, ComparisonFiles(json_path, md_path, figure_files, rrd_path)


def paper_scenarios(root: Path) -> list[Path]:
    """The scenario files of ``--all``: root/scenarios/paper/*.toml, sorted."""
    return scenario_files(root / "scenarios" / "paper", recursive=False)
