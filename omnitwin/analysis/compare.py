"""Fidelity comparison: the same scenario, seed, members and controllers on the ideal and the MuJoCo engine.

``omnitwin compare SCENARIO [--members N] [--first-member M]`` runs members M .. M+N-1 of the
scenario (omnitwin/scenario/members.py, as ``check`` does; default N = 1, M = 0: the file as
written) on both engines and writes, into ``--out``:

* ``<scenario>.compare.json``: the numbers (member M's runs' own metrics unchanged, plus the
  comparison metrics of :mod:`omnitwin.analysis.fidelity`; every member's comparison under
  ``members.records``, and under ``ensemble`` the claims' rates on each engine with their
  intervals, the survive rule and the medians/p90 over members: :mod:`omnitwin.analysis.claims`);
* ``<scenario>.compare.md``: a report saying in plain words whether the ideal model's conclusions
  (converges, avoids, delivers) survive real contact (:mod:`~omnitwin.analysis.verdict`,
  :mod:`~omnitwin.analysis.report`), with the figure that shows it;
* ``<scenario>.compare.paths.png`` / ``.error.png`` / ``.slip.png``: member M's XY paths over
  the plan, tracking error (and clearance) against time, slip and traction demand against time
  (:mod:`~omnitwin.analysis.figures`), the illustration;
* ``<scenario>.compare.rrd``: member M's two runs in one recording, under ``/ideal`` and ``/mujoco``.

Member M runs here, with its recorders; the other members go through the project's one way to
run many (omnitwin/sim/many.py: ``run_many``, inline backend, one member of both engines per
spec), each with a ContactCapture and no recording.

``omnitwin compare --all`` does this for every scenario in ``scenarios/paper/`` with both
parameter sets (``DIR/<parameter set>/...``) and writes ``DIR/summary.md``.

This module runs the two engines and writes the files. It re-exports the names callers used
from it before the split (``machine_info``, ``summary_markdown``, ``verdict_sentence``,
``DEFAULT_ENGINES``; omnitwin/analysis/bench.py imports ``machine_info`` from here).
"""

from __future__ import annotations

import datetime as _dt
import functools
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from omnitwin.analysis.capture import ContactCapture
from omnitwin.analysis.claims import ensemble
from omnitwin.analysis.fidelity import DEFAULT_ENGINES, compare_results, engine_series, json_ready, run_labels
from omnitwin.analysis.figures import figure_error, figure_paths, figure_slip, png_bytes
from omnitwin.analysis.report import machine_info, report_markdown, summary_markdown
from omnitwin.analysis.verdict import verdict_sentence
from omnitwin.io.atomic import write_atomic, write_json_atomic
from omnitwin.io.recording import RerunRecorder, RrdFile, default_blueprint, recording_id
from omnitwin.model.params import parameter_set
from omnitwin.scenario.schema import Scenario
from omnitwin.scenario.sidecar import scenario_files
from omnitwin.sim.executor import RunOutcome, RunSpec
from omnitwin.sim.many import run_many
from omnitwin.sim.runner import run_scenario

__all__ = [
    "DEFAULT_ENGINES",
    "ComparisonFiles",
    "compare_member",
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


def member_record(comparison: dict) -> dict:
    """One member's comparison as the ensemble keeps it: member, verdict, packages, runs without their full metrics."""
    la = comparison["labels"][0]
    runs = {label: {k: v for k, v in run.items() if k != "metrics"} for label, run in comparison["runs"].items()}
    return {"member": runs[la]["member"], "runs": runs, "verdict": comparison["verdict"], "packages": comparison["packages"]}


def compare_member(spec: RunSpec, engines: tuple[str, str], params: tuple[Any, Any], labels: tuple[str, str], stop_requested: Any = None) -> RunOutcome:
    """run_many's task: spec's member on both engines (each with a ContactCapture, no recording);
    the outcome's metrics are its member_record. A stop asked for before or during it fails it ("interrupted")."""
    start = time.perf_counter()

    def stopped() -> bool:
        return stop_requested is not None and bool(stop_requested())

    if stopped():
        return RunOutcome(spec, "failed", "interrupted", None, 0.0)
    try:
        results, captures = [], []
        for engine, p in zip(engines, params, strict=True):
            captures.append(ContactCapture())
            scenario = replace(spec, engine=engine).load()
            results.append(run_scenario(scenario, engine, (captures[-1],), params=p, stop_requested=stop_requested))
        record = member_record(compare_results(results[0], results[1], captures[0], captures[1], labels))
    except Exception as exc:
        return RunOutcome(spec, "failed", f"{type(exc).__name__}: {exc}", None, time.perf_counter() - start)
    if stopped():
        return RunOutcome(spec, "failed", "interrupted", None, time.perf_counter() - start)
    return RunOutcome(spec, "ok", "", record, time.perf_counter() - start)


def _other_members(
    scenario: Scenario, members: range, engines: tuple[str, str], params: tuple[Any, Any], labels: tuple[str, str], stop_requested: Any
) -> list[dict]:
    """The member_record of each member (both engines) through run_many; a member that fails twice raises
    (a rate must not stand on the members that happened to run); interrupted members are left out."""
    specs = [RunSpec(scenario, engines[0], member=m) for m in members]
    task = functools.partial(compare_member, engines=engines, params=params, labels=labels, stop_requested=stop_requested)
    outcomes = run_many(specs, backend="inline", batch=False, task=task)  # inline: the task holds the stop callback
    failed = [o for o in outcomes if o.metrics is None and o.error != "interrupted"]
    if failed:
        raise RuntimeError(f"{len(failed)} of {len(outcomes)} members failed; first: {scenario.name} member {failed[0].spec.member}: {failed[0].error}")
    return [o.metrics for o in outcomes if o.metrics is not None]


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
    members: int = 1,
    first_member: int = 0,
) -> tuple[dict, ComparisonFiles]:
    """Run members first_member .. first_member + members - 1 on both engines (same seed, same
    controllers) and write every output file; first_member is the illustration (figures, .rrd).

    params_name: parameter set for both runs (default: the scenario's own); params: explicit
    (ConveyorParams, ConveyorParams) per run instead (tests: a different set stands in for
    MuJoCo); record_hz: rate of the .rrd recording [Hz]; progress: factory of a progress reporter
    per run (name -> reporter) or None; stop_requested: () -> bool, polled by the runner.
    Returns the comparison dict (member first_member's, with "members" and "ensemble") and the paths written.
    """
    if members < 1 or first_member < 0:
        raise ValueError(f"members must be >= 1 and first_member >= 0, got {members} and {first_member}")
    if params is None:
        p = parameter_set(params_name or scenario.parameter_set)
        params = (p, p)
    labels = run_labels(engines[0], engines[1], params[0].name, params[1].name)
    stem = f"{scenario.name}.compare"
    shown = RunSpec(scenario, engines[0], member=first_member).load()
    (result_a, result_b), (cap_a, cap_b), rrd_path = _run_both(
        shown, out_dir / f"{stem}.rrd", engines, params, labels, record, record_hz, progress, stop_requested
    )
    comparison = compare_results(result_a, result_b, cap_a, cap_b, labels)
    records = [member_record(comparison)]
    if members > 1 and not (stop_requested is not None and stop_requested()):
        records += _other_members(scenario, range(first_member + 1, first_member + members), engines, params, labels, stop_requested)
    comparison["members"] = {"requested": members, "n": len(records), "first": first_member, "list": [r["member"] for r in records], "records": records}
    comparison["ensemble"] = json_ready(ensemble(records, labels))
    comparison["date"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    comparison["machine"] = machine_info()
    figure_files = _write_figures(out_dir, stem, result_a, result_b, engine_series(result_a, cap_a), engine_series(result_b, cap_b), labels)
    comparison["figures"] = {k: v.name for k, v in figure_files.items()}
    if rrd_path is not None:
        comparison["recording"] = rrd_path.name
    json_path, md_path = out_dir / f"{stem}.json", out_dir / f"{stem}.md"
    write_json_atomic(json_path, comparison)
    write_atomic(md_path, report_markdown(comparison, comparison["figures"], scenario).encode())
    return comparison, ComparisonFiles(json_path, md_path, figure_files, rrd_path)


def _write_figures(out_dir: Path, stem: str, result_a: Any, result_b: Any, sa: Any, sb: Any, labels: tuple[str, str]) -> dict[str, Path]:
    """The illustration member's three PNGs: {key: path written}."""
    figures = {
        "paths": figure_paths(result_a, result_b, labels),
        "error": figure_error(result_a, result_b, sa, sb, labels),
        "slip": figure_slip(result_a, sa, sb, labels),
    }
    files = {}
    for key, fig in figures.items():
        files[key] = out_dir / f"{stem}.{key}.png"
        write_atomic(files[key], png_bytes(fig))
    return files


def paper_scenarios(root: Path) -> list[Path]:
    """The scenario files of ``--all``: root/scenarios/paper/*.toml, sorted."""
    return scenario_files(root / "scenarios" / "paper", recursive=False)
