"""run_batch gives every member exactly the run it would have alone (compared with ==)."""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from omnitwin.analysis.bench import bench, format_report, lane_packages_scenario
from omnitwin.analysis.bench_batch import lane_grid_scenario
from omnitwin.analysis.bench_twin import SideRun, side_by_side
from omnitwin.cli.main import main
from omnitwin.model.floor import Floor
from omnitwin.model.params import parameter_set
from omnitwin.scenario.load import load_scenario
from omnitwin.scenario.members import member_scenario
from omnitwin.sim.batch import run_batch
from omnitwin.sim.runner import RunResult, run_scenario

ROOT = Path(__file__).resolve().parents[1]
ARRAYS = [f.name for f in dataclasses.fields(RunResult) if f.name not in ("context", "metrics", "aborted", "wall_time_s", "diagnostics")]
WALL_CLOCK = ("wall_time_s", "real_time_factor")


def _members(name: str, duration_s: float) -> list:
    base = load_scenario(ROOT / "scenarios" / f"{name}.toml").with_overrides(duration_s=duration_s)
    moved = dataclasses.replace(
        base,
        packages=tuple(
            dataclasses.replace(p, body=dataclasses.replace(p.body, start_xyyaw=(p.body.start_xyyaw[0] + 0.3, p.body.start_xyyaw[1] + 0.2, 0.0)))
            for p in base.packages
        ),
    )
    return [base, base.with_overrides(seed=7), moved, base.with_overrides(seed=3), member_scenario(base, 2)]  # member 2: its own noise stream


def assert_same_run(batch: RunResult, single: RunResult) -> None:
    for name in ARRAYS:
        a, b = getattr(batch, name), getattr(single, name)
        assert a.dtype == b.dtype and a.shape == b.shape, name
        assert np.array_equal(a, b, equal_nan=True), name
    assert batch.diagnostics.keys() == single.diagnostics.keys()
    for name, value in single.diagnostics.items():
        assert np.array_equal(batch.diagnostics[name], value), name
    assert batch.aborted == single.aborted
    strip = lambda m: {k: v for k, v in m.items() if k not in WALL_CLOCK}  # noqa: E731
    assert strip(batch.metrics) == strip(single.metrics)


@pytest.mark.parametrize(
    ("name", "duration_s"),
    [
        ("paper/four_packages", 6.0),  # several packages + FICA
        ("paper/two_packages_noise", 4.0),  # camera noise: one generator per member
        ("paper/static_obstacle", 3.0),
        ("faults/seized_wheels", 3.0),
        ("faults/dead_wheel_per_module", 3.0),
        ("faults/drive_limits", 3.0),
        ("faults/latency_40ms_25fps", 2.0),
        ("crowding/crowd_12", 2.0),
    ],
)
def test_batch_members_equal_single_runs(name: str, duration_s: float) -> None:
    members = _members(name, duration_s)
    batch = run_batch(members)
    assert not np.array_equal(batch[0].true_xyyaw, batch[2].true_xyyaw)  # the members differ
    for scenario, result in zip(members, batch, strict=True):
        assert_same_run(result, run_scenario(scenario, "ideal"))


def test_batch_with_a_parameter_sweep_and_pid() -> None:
    members = _members("paper/pid_case1", 3.0)[:2]
    params = [parameter_set("paper"), parameter_set("physical")]
    batch = run_batch(members, params=params)
    for scenario, p, result in zip(members, params, batch, strict=True):
        assert_same_run(result, run_scenario(scenario, "ideal", params=p))


def test_batch_refuses_different_floors() -> None:
    a = load_scenario(ROOT / "scenarios" / "paper" / "two_packages.toml").with_overrides(duration_s=0.1)
    b = dataclasses.replace(a, floor=dataclasses.replace(a.floor, width_m=12.0))
    with pytest.raises(ValueError, match="floor"):
        run_batch([a, b])


def test_bench_writes_the_stable_keys() -> None:
    """`bench --json` keys that readers rely on (figures only: no timing is asserted)."""
    # a 2 x 1.5 m floor: the full-floor row compiles every module, which on the paper's 10 x 10 m
    # floor takes minutes (a benchmark's business, not a test's)
    paper = load_scenario(ROOT / "scenarios" / "paper" / "two_packages.toml")
    scenario = lane_packages_scenario(dataclasses.replace(paper, floor=Floor(2.0, 1.5)), 1).with_overrides(duration_s=0.1)
    report = bench(scenario, record=False, members=2, short_s=0.1, with_scaling=True, scaling_options={"packages": (1, 2), "areas": ((10.0, 10.0),)})
    assert isinstance(report["twin"]["real_time_factor"], float)
    assert isinstance(report["ideal"]["real_time_factor"], float)
    assert report["ideal_batch"]["members"] == 2
    assert isinstance(report["ideal_batch"]["aggregate_real_time_factor"], float)
    assert isinstance(report["twin_concurrent"]["speedup"], float)
    assert report["ensemble_batching"]["same_metrics"] is True  # batching the check changes its wall time only
    assert isinstance(report["full_floor_ratio"]["ratio"], float)
    assert report["twin"]["limit_ratio"] == report["twin_limit"]["limit_ratio"] > 0
    assert report["twin_limit"]["wheels_under_boxes"] <= report["twin_limit"]["window_slots_active"] <= report["twin_limit"]["window_slots"]
    assert report["twin_limit"]["warnings"] == 0
    assert report["twin_limit"]["carrying"]["wheels"] >= report["twin_limit"]["wheels_under_boxes"]  # under, and touching
    assert report["twin_limit"]["carrying"]["limit_ratio"] > 0
    assert [r["packages"] for r in report["scaling"]["packages"]] == [1, 2]
    assert [r["floor_m"] for r in report["scaling"]["area"]] == [[10.0, 10.0]]
    json.dumps(report)


def test_side_by_side_runs_the_parameter_set_and_controller_asked_for() -> None:
    """bench --params/--controller reach the side-by-side rows (the other tree's run as well)."""
    path = ROOT / "scenarios" / "paper" / "two_packages.toml"
    assert load_scenario(path).parameter_set == "paper"
    out = side_by_side(path, 0.05, [SideRun("here", sys.executable)], repeats=1, parameter_set="physical", controller="pose")
    assert (out["rows"][0]["parameter_set"], out["rows"][0]["controllers"]) == ("physical", ["pose"])
    plain = side_by_side(path, 0.05, [SideRun("here", sys.executable)], repeats=1)
    assert (plain["rows"][0]["parameter_set"], plain["rows"][0]["controllers"]) == ("paper", ["fstc"])


def test_a_side_by_side_row_runs_the_code_of_its_own_tree(tmp_path: Path) -> None:
    """A row with a tree imports that tree's code, also when the bench runs from this checkout's root
    (where `python -c` would find this tree's packages first), and says which code it ran."""
    for package in ("omnitwin", "controllers"):
        (tmp_path / package).symlink_to(ROOT / package, target_is_directory=True)
    (tmp_path / "sub").mkdir()
    path = ROOT / "scenarios" / "paper" / "two_packages.toml"
    other_tree = str(tmp_path / "sub" / "..")  # a tree named through "..": the row still runs, in that tree
    out = side_by_side(path, 0.05, [SideRun("here", sys.executable), SideRun("other", sys.executable, other_tree)], repeats=1)
    here, other = out["rows"]
    assert Path(here["omnitwin_file"]) == ROOT / "omnitwin" / "__init__.py"
    assert Path(other["omnitwin_file"]) == tmp_path.resolve() / "omnitwin" / "__init__.py"
    assert "commit" in other
    if (ROOT / ".git").exists():
        assert len(here["commit"]) == 40 and int(here["commit"], 16) >= 0


def test_a_report_without_batch_rows_is_printed(capsys) -> None:
    """A pose controller's bench has no ideal batch rows (it runs alone): the committed main-job run."""
    report = json.loads((ROOT / "docs" / "bench" / "issue22_main_job_2026-12-18.json").read_text())
    assert report["ideal_batch"] is None and report["ensemble_batching"] is None
    text = format_report(report)
    assert "ideal batch and ensemble check: not measured" in text and "physical set, controllers pose" in text
    assert main(["bench", "--envs", "--controller", "pose"]) == 2
    assert "--envs" in capsys.readouterr().err


def test_lane_grid_puts_two_lanes_per_row_when_rows_would_touch() -> None:
    base = load_scenario(ROOT / "scenarios" / "paper" / "four_packages.toml")
    s = lane_grid_scenario(base, 24, base.floor)
    ys = sorted({p.body.start_xyyaw[1] for p in s.packages})
    assert len(s.packages) == 24 and len(ys) == 12 and min(np.diff(ys)) >= 0.5


@pytest.mark.parametrize("value", ["nolabel", "x=/no/such/python", f"x={sys.executable}:/no/such/tree"])
def test_bench_side_by_side_rejects_bad_input_with_exit_2(value, capsys) -> None:
    assert main(["bench", "--side-by-side", value]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("omnitwin: error: --side-by-side: ")
