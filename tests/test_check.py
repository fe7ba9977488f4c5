"""`omnitwin check` over ensembles of members on every scenario, and proof that it bites."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from omnitwin.analysis.check import evaluate, expectation_table, parameter_sets_expected, table_members
from omnitwin.cli.main import main
from omnitwin.scenario.load import load_scenario
from omnitwin.scenario.sidecar import scenario_files, sidecar_path
from omnitwin.sim.runner import run_scenario

from .conftest import ROOT

# every scenario with expectations, except the 10-minute soak (tests/test_reliability.py runs its first minute)
# and extra/ (the pose controller's scenarios, no [expect]: scripts/pose_eval.py, tests/test_pose_controller.py)
CHECKED = [p for p in scenario_files(ROOT / "scenarios") if p.parent.name not in ("soak", "extra")]
# the fast lane: the single-package paper cases (each member a fraction of a second)
FAST = {"fstc_case1", "fstc_case2", "pid_case1", "pid_case2"}
IDEAL_CASES = [pytest.param(p, id=p.stem, marks=() if p.stem in FAST else pytest.mark.slow) for p in CHECKED]
# the twin in CI: the paper scenarios with the physical set, at the ensemble size their bounds are for
TWIN_CASES = [pytest.param(p, id=p.stem, marks=pytest.mark.slow) for p in CHECKED if p.parent.name in ("paper", "faults")]


def _check(path, engine, tmp_path, *extra, workers=2):
    code = main(["check", str(path), "--engine", engine, "--out", str(tmp_path), "--workers", str(workers), "--quiet", *extra])
    return code, json.loads((tmp_path / "check.json").read_text())


@pytest.mark.parametrize("path", IDEAL_CASES)
def test_ideal_ensemble_holds_every_expectation(path, tmp_path, capsys):
    code, report = _check(path, "ideal", tmp_path, workers=1 if path.stem in FAST else 2)  # a pool costs more than it saves on short runs
    out = capsys.readouterr().out
    assert code == 0, out
    assert report["passed"]
    assert {r["parameter_set"] for r in report["rows"]} == {"paper", "physical"}
    scenario = load_scenario(path)
    for run in report["runs"]:  # each ensemble has the size its bounds are computed for, members 0..n-1 in order
        n = table_members(expectation_table(scenario, "ideal", run["parameter_set"]))
        assert n >= 2 and [m["member"] for m in run["members"]] == list(range(n))
    assert all(r["members"] >= 2 for r in report["rows"])
    # the collision and delivery rates are bounded, or the sidecar says why not (a bound that could not fail)
    side = sidecar_path(path).read_text()
    bounded = {r["metric"] for r in report["rows"]}
    assert "collision_rate" in bounded or "# collision_rate: not bounded" in side
    assert f"{scenario.packages[0].body.name}.delivery_rate" in bounded or "# delivery_rate: not bounded" in side


@pytest.mark.parametrize("path", TWIN_CASES)
def test_twin_ensemble_holds_every_expectation(path, tmp_path, capsys):
    scenario = load_scenario(path)
    # the paper scenarios carry twin bounds for both sets, the fault files for the physical set
    assert set(parameter_sets_expected(scenario, "mujoco")) == ({"paper", "physical"} if path.parent.name == "paper" else {"physical"})
    code, report = _check(path, "mujoco", tmp_path, "--params", "physical")
    out = capsys.readouterr().out
    assert code == 0, out
    assert report["passed"] and len(report["rows"]) >= 5
    assert [m["member"] for m in report["runs"][0]["members"]] == list(range(table_members(expectation_table(scenario, "mujoco", "physical"))))


def _with_bounds_of(path, paper_name):
    """The generated bounds of a paper scenario, beside a modified copy of it."""
    sidecar_path(path).write_text(sidecar_path(ROOT / "scenarios" / "paper" / f"{paper_name}.toml").read_text())


def test_detuned_fstc_fails_check(tmp_path, capsys):
    text = (ROOT / "scenarios" / "paper" / "fstc_case1.toml").read_text()
    bad = tmp_path / "fstc_detuned.toml"
    bad.write_text(text + "\n[fstc]\nsurface_gain_a_per_s0 = 0.3  # 10x below Table 2\n")
    _with_bounds_of(bad, "fstc_case1")
    assert main(["check", str(bad), "--engine", "ideal", "--params", "paper", "--out", str(tmp_path), "--quiet"]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "P1." in out


def test_disabled_fica_fails_on_collisions(tmp_path, capsys):
    text = (ROOT / "scenarios" / "paper" / "two_packages.toml").read_text()
    bad = tmp_path / "two_packages_no_fica.toml"
    bad.write_text(text.replace("fica = true", "fica = false"))
    _with_bounds_of(bad, "two_packages")
    assert main(["check", str(bad), "--engine", "ideal", "--params", "paper", "--members", "2", "--out", str(tmp_path), "--quiet"]) == 1
    rows = json.loads((tmp_path / "check.json").read_text())["rows"]
    failed = {r["metric"] for r in rows if not r["passed"]}
    assert "collision_rate" in failed


def test_tightened_bound_fails_with_the_metric_named(tmp_path, capsys):
    text = (ROOT / "scenarios" / "paper" / "fstc_case2.toml").read_text()
    bad = tmp_path / "tight.toml"
    bad.write_text(text + "\n[expect.ideal.packages.P1]\nfinal_error_m = { max = 0.001 }\n")  # hand-written, beside the sidecar's
    _with_bounds_of(bad, "fstc_case2")
    assert main(["check", str(bad), "--engine", "ideal", "--params", "paper", "--members", "2", "--out", str(tmp_path), "--quiet"]) == 1
    out = capsys.readouterr().out
    line = next(line for line in out.splitlines() if "P1.final_error_m" in line)
    assert "FAIL" in line and "max=0.001" in line
    header = out.splitlines()[0].split()
    assert header[:8] == ["scenario", "engine", "params", "n", "statistic", "bound", "measured", "result"]
    assert line.split()[3] == "2"  # the ensemble size


def test_fstc_beats_pid_after_settling_on_both_cases():
    # paper: FSTC's tracking errors are smaller than PID's (Fig. 8 vs Fig. 10)
    for case in ("case1", "case2"):
        fstc = run_scenario(load_scenario(ROOT / f"scenarios/paper/fstc_{case}.toml")).metrics["packages"][0]
        pid = run_scenario(load_scenario(ROOT / f"scenarios/paper/pid_{case}.toml")).metrics["packages"][0]
        assert pid["convergence_time_s"] is not None  # PID converges
        assert fstc["rms_error_after_settle_m"] < pid["rms_error_after_settle_m"]


def test_same_seed_is_bit_identical_and_other_seeds_differ():
    s = load_scenario(ROOT / "scenarios/paper/two_packages_noise.toml").with_overrides(duration_s=3.0)
    a, b = run_scenario(s), run_scenario(s)
    c = run_scenario(s.with_overrides(seed=1))
    np.testing.assert_array_equal(a.true_xyyaw, b.true_xyyaw)
    np.testing.assert_array_equal(a.measured_xyyaw, b.measured_xyyaw)
    strip = lambda m: {k: v for k, v in m.items() if k not in ("wall_time_s", "real_time_factor")}  # noqa: E731
    assert strip(a.metrics) == strip(b.metrics)
    assert not np.array_equal(a.measured_xyyaw, c.measured_xyyaw)


def test_evaluate_treats_a_missing_metric_as_failure():
    s = load_scenario(ROOT / "scenarios/paper/fstc_case1.toml")
    s = replace(s, expect={"ideal": {"members": 1, "packages": {"P1": {"convergence_time_median_s": {"max": 2.0}, "final_error_m": {"max": 1.0}}}}})
    metrics = {
        "collisions": 0,
        "diverged": False,
        "packages": [{"name": "P1", "convergence_time_s": None, "rms_error_after_settle_m": 0.0, "final_path_error_m": 0.0}],
    }
    rows = {r.metric: r for r in evaluate(s, "ideal", metrics)}
    assert rows["P1.convergence_time_median_s"].measured == math.inf  # never converges: +inf
    assert not rows["P1.convergence_time_median_s"].passed
    assert rows["P1.final_error_m"].measured is None and not rows["P1.final_error_m"].passed


def test_run_writes_metrics_json_with_the_documented_keys(tmp_path, capsys):
    assert main(["run", str(ROOT / "scenarios/paper/fstc_case2.toml"), "--engine", "ideal", "--out", str(tmp_path), "--duration", "2", "--no-record"]) == 0
    m = json.loads((tmp_path / "fstc_case2.ideal.metrics.json").read_text())
    for key in ("scenario", "engine", "seed", "member", "sim_time_s", "wall_time_s", "real_time_factor", "min_clearance_m", "collisions", "warnings"):
        assert key in m
    assert m["member"] == 0
    p = m["packages"][0]
    for key in (
        "name",
        "controller",
        "convergence_time_s",
        "max_error_after_convergence_m",
        "rms_error_m",
        "final_error_m",
        "path_rms_error_m",
        "final_path_error_m",
    ):
        assert key in p
    assert m["sim_time_s"] == pytest.approx(2.0)
    assert "fstc_case2" in capsys.readouterr().out
