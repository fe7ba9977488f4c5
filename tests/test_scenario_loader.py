"""Every loader error names the file, the key and the reason; the CLI turns it into exit 2."""

import math
import os
import tomllib
from pathlib import Path

import pytest

from omnitwin.cli.main import main
from omnitwin.scenario.expect import cannot_fail, vacuous_bounds
from omnitwin.scenario.load import ScenarioError, load_scenario
from omnitwin.scenario.sidecar import scenario_files, sidecar_path

from .conftest import PAPER_SCENARIOS, ROOT

BASE = (ROOT / "scenarios" / "paper" / "two_packages.toml").read_text()


def _write(tmp_path: Path, text: str, name: str = "bad.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def _replace(old: str, new: str) -> str:
    assert old in BASE, old
    return BASE.replace(old, new, 1)


BAD_CASES = {
    "unknown_top_key": (BASE.replace("seed = 0", "sede = 0"), "sede", "valid keys"),
    "unknown_package_key": (_replace('controller = "fstc"', 'controler = "fstc"'), "packages[0].controler", "valid keys"),
    "unknown_floor_key": (_replace("width_m = 10.0", "widht_m = 10.0"), "floor.widht_m", "valid keys"),
    "wrong_type_duration": (_replace("duration_s = 20.0", 'duration_s = "20"'), "duration_s", "expected a number"),
    "nan_duration": (_replace("duration_s = 20.0", "duration_s = nan"), "duration_s", "finite"),
    "inf_noise": (_replace("noise_std_m = 0.0", "noise_std_m = inf"), "sensing.noise_std_m", "finite"),
    "negative_noise": (_replace("noise_std_m = 0.0", "noise_std_m = -0.1"), "sensing.noise_std_m", ">= 0"),
    "zero_duration": (_replace("duration_s = 20.0", "duration_s = 0.0"), "duration_s", "> 0"),
    "negative_mass": (_replace("mass_kg = 2.0", "mass_kg = -2.0"), "packages[0].mass_kg", "> 0"),
    "zero_size": (_replace("size_m = [0.8, 0.4, 0.2]", "size_m = [0.8, 0.0, 0.2]"), "packages[0].size_m[1]", "> 0"),
    "size_not_list": (_replace("size_m = [0.8, 0.4, 0.2]", "size_m = 0.8"), "packages[0].size_m", "list of 3"),
    "start_off_floor": (_replace("start = [0.0, 4.0, 0.0]", "start = [-1.0, 4.0, 0.0]"), "packages[0].start", "off the"),
    "overlapping_starts": (_replace("start = [7.0, 0.0, 0.0]", "start = [0.3, 4.0, 0.0]"), "packages[1].start", "overlaps"),
    "package_larger_than_floor": (_replace("size_m = [0.8, 0.4, 0.2]", "size_m = [12.0, 0.4, 0.2]"), "packages[0].size_m", "larger than the floor"),
    "trajectory_leaves_floor": (
        _replace('trajectory = "B1"', "trajectory = [[1.0, 1.0], [14.0, 5.0], [9.0, 9.0]]"),
        "packages[0].trajectory",
        "leaves the floor",
    ),
    "unknown_curve": (_replace('trajectory = "B1"', 'trajectory = "B3"'), "packages[0].trajectory", "unknown curve"),
    "unknown_controller": (_replace('controller = "fstc"', 'controller = "lqr"'), "packages[0].controller", "unknown controller"),
    "seed_not_integer": (_replace("seed = 0", "seed = 1.5"), "seed", "integer"),
    "seed_negative": (_replace("seed = 0", "seed = -3"), "seed", "integer"),
    "unknown_parameter_set": (_replace('parameter_set = "paper"', 'parameter_set = "fast"'), "parameter_set", "unknown parameter set"),
    "physics_step_not_dividing": (_replace("physics_step_s = 0.002", "physics_step_s = 0.003"), "physics_step_s", "whole number"),
    "control_period_negative": (_replace("control_period_s = 0.01", "control_period_s = -0.01"), "control_period_s", "> 0"),
    "fica_not_bool": (_replace("fica = true", 'fica = "yes"'), "packages[0].fica", "true or false"),
    "duplicate_name": (_replace('name = "P2"', 'name = "P1"'), "packages[1].name", "duplicate"),
    "no_packages": ("duration_s = 5.0\n", "packages", "at least one"),
    "expect_unknown_engine": (BASE + "\n[expect.gazebo]\ncollisions = { max = 0 }\n", "expect.gazebo", "unknown engine"),
    "expect_unknown_metric": (BASE + "\n[expect.ideal]\ncolisions = { max = 0 }\n", "expect.ideal.colisions", "unknown run metric"),
    "expect_bad_bound": (BASE + "\n[expect.ideal]\nreal_time_factor = 0\n", "expect.ideal.real_time_factor", "expected a bound"),
    "expect_unknown_package": (BASE + "\n[expect.ideal.packages.P9]\nrms_error_m = { max = 1 }\n", "expect.ideal.packages.P9", "no such package"),
    "fstc_unknown_gain": (BASE + "\n[fstc]\ngain_a = 3.0\n", "fstc.gain_a", "valid keys"),
    "bad_toml": ("duration_s = = 3\n", "(file)", "not valid TOML"),
    "not_utf8": (None, "(file)", "UTF-8"),
}


@pytest.mark.parametrize("case", sorted(BAD_CASES))
def test_loader_rejects_with_file_key_and_reason(tmp_path, case):
    text, key, reason = BAD_CASES[case]
    path = tmp_path / "bad.toml"
    if text is None:
        path.write_bytes(b"\xff\xfe duration_s = 1\n")
    else:
        path.write_text(text)
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    assert err.value.key == key
    assert reason in err.value.reason
    assert str(path) in str(err.value)


def test_unknown_key_lists_the_valid_ones(tmp_path):
    with pytest.raises(ScenarioError) as err:
        load_scenario(_write(tmp_path, BASE.replace("seed = 0", "sede = 0")))
    for valid in ("seed", "duration_s", "packages", "control_period_s"):
        assert valid in err.value.reason


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario(tmp_path / "nope.toml")
    with pytest.raises(ScenarioError, match="is a directory"):
        load_scenario(tmp_path)


def test_unreadable_file(tmp_path, monkeypatch):
    p = _write(tmp_path, BASE)
    if os.geteuid() != 0:
        p.chmod(0)
    else:  # root reads any file: make the read fail the way a permission error does

        def denied(self):
            raise PermissionError(13, "Permission denied", str(self))

        monkeypatch.setattr(Path, "read_bytes", denied)
    with pytest.raises(ScenarioError, match="not readable"):
        load_scenario(p)


@pytest.mark.parametrize("path", PAPER_SCENARIOS, ids=lambda p: p.stem)
def test_every_paper_scenario_loads(path):
    s = load_scenario(path)
    assert s.name == path.stem and s.duration_s == 20.0
    assert "ideal" in s.expect
    assert tomllib.loads(path.read_text())  # plain TOML


def test_noise_case_reads_variance_as_square_metres():
    s = load_scenario(ROOT / "scenarios" / "paper" / "two_packages_noise.toml")
    assert s.sensing.noise_std_m == pytest.approx(math.sqrt(0.1))


@pytest.mark.parametrize("case", ["unknown_top_key", "nan_duration", "overlapping_starts", "bad_toml"])
def test_cli_exit_code_2_one_line_and_no_output(tmp_path, capsys, case):
    text, key, _ = BAD_CASES[case]
    path = _write(tmp_path, text)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(path) in err[0] and key in err[0]
    assert not out.exists()


@pytest.mark.parametrize(
    "flags", [["--seed", "x"], ["--seed", "-1"], ["--duration", "0"], ["--duration", "nan"], ["--record-hz", "-5"], ["--engine", "bullet"]]
)
def test_cli_flags_out_of_range_exit_2(tmp_path, capsys, flags):
    with pytest.raises(SystemExit) as exc:
        main(["run", str(PAPER_SCENARIOS[0]), "--out", str(tmp_path / "o"), *flags])
    assert exc.value.code == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_unwritable_output_dir_fails_before_simulating(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["run", str(PAPER_SCENARIOS[0]), "--out", str(blocker / "sub"), "--no-record"]) == 2
    assert "omnitwin: error" in capsys.readouterr().err


def test_every_number_key_has_a_documented_range():
    from omnitwin.scenario.keys import SECTIONS, limits_markdown  # noqa: PLC0415  (only this test needs the tables)

    table = limits_markdown()
    for prefix, keys in SECTIONS.items():
        for key, f in keys.items():
            if f.kind in ("number", "integer", "vector", "points", "pairs"):
                assert f.lo is not None and f.hi is not None, prefix + key
            assert f"`{prefix}{key}`" in table or f.kind in ("table", "tables")


def test_loader_is_a_schema_not_a_long_function():
    import ast  # noqa: PLC0415

    for module in ("load", "fields", "keys", "limits", "schema"):
        path = ROOT / "omnitwin" / "scenario" / f"{module}.py"
        tree = ast.parse(path.read_text())
        assert len(path.read_text().splitlines()) <= 500, module
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef):
                assert node.end_lineno - node.lineno < 80, f"{module}.{node.name}"


# --- the sidecar of generated bounds, and no bound that cannot fail -------------------------------
ALL_SCENARIOS = scenario_files(ROOT / "scenarios")


@pytest.mark.parametrize("path", ALL_SCENARIOS, ids=lambda p: p.stem)
def test_no_bound_of_any_scenario_can_be_met_by_every_outcome(path):
    expect = load_scenario(path).expect
    for side in (path, sidecar_path(path)):  # read raw too: the loader's own check is not what is tested here
        if side.exists():
            assert vacuous_bounds(tomllib.loads(side.read_text()).get("expect", {})) == [], side
    assert vacuous_bounds(expect) == []
    if path.parent.name not in ("soak", "extra"):  # every checked scenario has its generated bounds beside it
        assert sidecar_path(path).exists() and "[expect" not in path.read_text()


@pytest.mark.parametrize(
    ("metric", "bound", "vacuous"),
    [
        ("delivery_rate", {"min": 0}, True),
        ("collision_rate", {"max": 1}, True),
        ("collision_rate", {"min": 0, "max": 1.0}, True),
        ("min_clearance_median_m", {"min": 0}, True),
        ("min_clearance_median_m", {"min": -0.1}, True),
        ("wheel_agreement_median", {"min": 0.0}, True),
        ("delivery_rate", {"min": 0.25}, False),
        ("collision_rate", {"max": 0}, False),
        ("min_clearance_median_m", {"min": 0.001}, False),
        ("convergence_time_median_s", {"max": 30.0}, False),  # a member that never converges is +inf
        ("yaw_drift_rad", {"min": -1.0}, False),  # signed
    ],
)
def test_cannot_fail_knows_each_metrics_range(metric, bound, vacuous):
    assert (cannot_fail(metric, bound) is not None) == vacuous


def test_the_loader_rejects_a_bound_that_cannot_fail(tmp_path):
    p = _write(tmp_path, BASE + "\n[expect.ideal]\nmembers = 4\n\n[expect.ideal.packages.P1]\ndelivery_rate = { min = 0 }\n")
    with pytest.raises(ScenarioError, match=r"expect\.ideal\.packages\.P1\.delivery_rate: this bound cannot fail"):
        load_scenario(p)


def test_the_sidecar_is_merged_and_names_itself_in_errors(tmp_path):
    scenario = _write(tmp_path, BASE + "\n[expect.ideal]\ncollisions = { max = 0 }\n", "s.toml")
    side = tmp_path / "s.expect.toml"
    side.write_text(
        "[expect.ideal]\nmembers = 4\ncollision_rate = { max = 0 }\n\n[expect.mujoco.params.physical.packages.P1]\ndelivery_rate = { min = 0.25 }\n"
    )
    s = load_scenario(scenario)
    assert s.expect["ideal"] == {"collisions": {"max": 0}, "members": 4, "collision_rate": {"max": 0}}
    assert s.expect["mujoco"]["params"]["physical"]["packages"]["P1"] == {"delivery_rate": {"min": 0.25}}
    for text, key, reason in (
        ("[expect.ideal]\ncollisions = { max = 1 }\n", "expect.ideal.collisions", "also set in the scenario file"),
        ("name = 'x'\n", "name", "holds only"),
        ("[expect.ideal.packages.P9]\nrms_error_m = { max = 1 }\n", "expect.ideal.packages.P9", "no such package"),
        ("[expect.ideal\n", "(file)", "not valid TOML"),
    ):
        side.write_text(text)
        with pytest.raises(ScenarioError) as info:
            load_scenario(scenario)
        assert str(side) in str(info.value) and key in str(info.value) and reason in str(info.value)
    with pytest.raises(ScenarioError, match="a sidecar of bounds, not a scenario"):
        load_scenario(side)
