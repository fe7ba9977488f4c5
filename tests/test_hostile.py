"""Hostile input: every case is exit 0, 1 or 2 with at most one stderr line, no traceback, no file
outside --out and no stray file inside it (README "Reliability"; the limits are scenario/keys.py).

The CLI runs in-process (omnitwin.cli.main.main) on the ideal engine with runs of a few control
steps; only the signal cases start a subprocess.
"""

from __future__ import annotations

import copy
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from omnitwin.cli.main import main
from omnitwin.io.atomic import remove_stale_temporaries, write_atomic
from omnitwin.io.paths import OutputPathError, output_path
from omnitwin.io.recording import RrdFile
from omnitwin.scenario.keys import SECTIONS
from omnitwin.scenario.load import load_scenario

from .conftest import ROOT

BASE = {
    "name": "hostile",
    "duration_s": 0.05,
    "control_period_s": 0.01,
    "physics_step_s": 0.002,
    "floor": {"width_m": 4.0, "height_m": 4.0},
    "packages": [
        {
            "name": "P1",
            "size_m": [0.8, 0.4, 0.2],
            "mass_kg": 2.0,
            "start": [1.0, 1.0, 0.0],
            "trajectory": [[1.0, 1.0], [3.0, 3.0]],
            "trajectory_duration_s": 5.0,
            "controller": "fstc",
        }
    ],
    "obstacles": [{"name": "O1", "size_m": [0.4, 0.4, 0.2], "pose": [3.0, 1.0, 0.0]}],
}
FEED = {"pool": 2, "interval_s": 1.0, "speed_m_per_s": 0.5, "lanes": [[[0.5, 3.0], [3.5, 3.0]]]}
OUTPUT_FILE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*\.(metrics\.json|rrd)$")


# --- a minimal TOML writer (inline tables and arrays: enough for any value TOML can hold) ---------
def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def to_toml(data: dict) -> str:
    return "".join(f"{json.dumps(k)} = {_toml_value(v)}\n" for k, v in data.items())


def _set(data: dict, dotted: str, value: object) -> None:
    *parents, last = dotted.split(".")
    node = data
    for p in parents:
        node = node[int(p)] if isinstance(node, list) else node.setdefault(p, {})
    if isinstance(node, list):
        node[int(last)] = value
    elif value is DELETE:
        node.pop(last, None)
    else:
        node[last] = value


def variant(*changes: tuple[str, object]) -> dict:
    """BASE with dotted keys set ("packages.0.name"); the value DELETE removes the key."""
    data = copy.deepcopy(BASE)
    for dotted, value in changes:
        _set(data, dotted, value if value is DELETE else copy.deepcopy(value))
    return data


DELETE = object()
HUGE = 10**400
BEZIER_1200 = [[1.0 + 2.0 * k / 1199, 1.0 + 2.0 * k / 1199] for k in range(1200)]
BEZIER_30 = [[1.0 + 2.0 * k / 29, 1.0 + 2.0 * k / 29] for k in range(30)]


def _packages(n: int) -> list[dict]:
    side = math.ceil(math.sqrt(n))
    return [
        {"name": f"Q{k}", "size_m": [0.4, 0.2, 0.2], "start": [0.5 + (k % side) * 0.6, 0.5 + (k // side) * 0.6, 0.0], "controller": "none"} for k in range(n)
    ]


# id -> (scenario dict or raw TOML text, extra argv, engine, exit code, text the stderr line holds)
CASES: dict[str, tuple[object, list[str], str, int, str]] = {
    # names are names
    "name_dotdot": (variant(("name", "../../x")), [], "ideal", 2, "must match"),
    "name_absolute": (variant(("name", "/some/dir/x")), [], "ideal", 2, "must match"),
    "name_subdir_no_record": (variant(("name", "sub/dir/x")), [], "ideal", 2, "must match"),
    "name_300_chars": (variant(("name", "a" * 300)), [], "ideal", 2, "must match"),
    "name_65_chars": (variant(("name", "a" * 65)), [], "ideal", 2, "must match"),
    "name_64_chars_ok": (variant(("name", "a" * 64)), [], "ideal", 0, ""),
    "name_nul": (variant(("name", "a\0b")), [], "ideal", 2, "must match"),
    "name_empty": (variant(("name", "")), [], "ideal", 2, "must match"),
    "name_dot_hidden": (variant(("name", ".ideal")), [], "ideal", 2, "must match"),
    "name_dot": (variant(("name", ".")), [], "ideal", 2, "must match"),
    "name_space": (variant(("name", "a b")), [], "ideal", 2, "must match"),
    "name_newline": (variant(("name", "a\nb")), [], "ideal", 2, "must match"),
    "name_unicode": (variant(("name", "päckage")), [], "ideal", 2, "must match"),
    "name_not_string": (variant(("name", 3)), [], "ideal", 2, "expected a string"),
    "package_name_dotdot": (variant(("packages.0.name", "../p")), [], "ideal", 2, "packages[0].name"),
    "package_name_empty": (variant(("packages.0.name", "")), [], "ideal", 2, "packages[0].name"),
    "package_name_slash": (variant(("packages.0.name", "x/y")), [], "ideal", 2, "packages[0].name"),
    "obstacle_name_absolute": (variant(("obstacles.0.name", "/etc/x")), [], "ideal", 2, "obstacles[0].name"),
    "newline_in_key": (variant(("bad\nkey", 1)), [], "ideal", 2, "bad\\nkey"),
    # 400-digit integers anywhere
    "huge_int_duration": (variant(("duration_s", HUGE)), [], "ideal", 2, "duration_s"),
    "huge_int_seed": (variant(("seed", HUGE)), [], "ideal", 2, "seed"),
    "huge_int_floor": (variant(("floor.width_m", HUGE)), [], "ideal", 2, "floor.width_m"),
    "huge_int_mass": (variant(("packages.0.mass_kg", HUGE)), [], "ideal", 2, "packages[0].mass_kg"),
    "huge_int_expect": (variant(("expect", {"ideal": {"collisions": {"max": HUGE}}})), [], "ideal", 2, "expect.ideal.collisions.max"),
    "huge_int_wheel": (variant(("faults", {"dead_wheels": [HUGE]})), [], "ideal", 2, "faults.dead_wheels[0]"),
    "huge_int_pool": (variant(("feed", {**FEED, "pool": HUGE})), [], "ideal", 2, "feed.pool"),
    "huge_int_start": (variant(("packages.0.start", [HUGE, 1, 0])), [], "ideal", 2, "packages[0].start[0]"),
    "huge_negative_int": (variant(("packages.0.start", [-HUGE, 1, 0])), [], "ideal", 2, "packages[0].start[0]"),
    # physical and size limits
    "bezier_1200_points": (variant(("packages.0.trajectory", BEZIER_1200)), [], "ideal", 2, "2 to 30"),
    "bezier_31_points": (variant(("packages.0.trajectory", [*BEZIER_30, [3.0, 3.0]])), [], "ideal", 2, "2 to 30"),
    "bezier_30_points_ok": (variant(("packages.0.trajectory", BEZIER_30)), [], "ideal", 0, ""),
    "bezier_huge_point": (variant(("packages.0.trajectory", [[1.0, 1.0], [1e300, 1.0]])), [], "ideal", 2, "trajectory[1][0]"),
    "floor_1e12": (variant(("floor", {"width_m": 1e12, "height_m": 1e12})), [], "ideal", 2, "floor.width_m"),
    "floor_tiny": (variant(("floor.width_m", 1e-300)), [], "ideal", 2, "floor.width_m"),
    "margin_1e308": (variant(("floor.margin_m", 1e308)), [], "ideal", 2, "floor.margin_m"),
    "pool_1e9": (variant(("feed", {**FEED, "pool": 1_000_000_000})), [], "ideal", 2, "feed.pool"),
    "pool_zero": (variant(("feed", {**FEED, "pool": 0})), [], "ideal", 2, "feed.pool"),
    "feed_ok": (variant(("feed", FEED)), [], "ideal", 0, ""),
    "duration_1e9": (variant(("duration_s", 1e9)), [], "ideal", 2, "duration_s"),
    "duration_1e300": (variant(("duration_s", 1e300)), [], "ideal", 2, "duration_s"),
    "duration_flag_1e300": (variant(), ["--duration", "1e300"], "ideal", 2, "duration_s"),
    "duration_flag_1e7": (variant(), ["--duration", "1e7"], "ideal", 2, "control steps"),
    "run_log_too_large": (
        variant(("packages", _packages(900)), ("obstacles", []), ("floor", {"width_m": 20.0, "height_m": 20.0})),
        ["--duration", "30000"],
        "ideal",
        2,
        "GiB",
    ),
    "control_period_1e-9": (variant(("control_period_s", 1e-9)), [], "ideal", 2, "control_period_s"),
    "noise_1e200": (variant(("sensing", {"noise_std_m": 1e200})), [], "ideal", 2, "sensing.noise_std_m"),
    "noise_1e308": (variant(("sensing", {"noise_std_m": 1e308})), [], "ideal", 2, "sensing.noise_std_m"),
    "latency_huge": (variant(("sensing", {"latency_s": 1e300})), [], "ideal", 2, "sensing.latency_s"),
    "dropouts_huge": (variant(("sensing", {"dropouts": [[0.0, 1e300]]})), [], "ideal", 2, "sensing.dropouts[0][1]"),
    "traj_duration_1e-300_ff": (
        variant(("packages.0.trajectory_duration_s", 1e-300), ("packages.0.feedforward", True)),
        [],
        "ideal",
        2,
        "trajectory_duration_s",
    ),
    "traj_too_fast": (variant(("packages.0.trajectory", [[0.1, 0.1], [3.9, 3.9]]), ("packages.0.trajectory_duration_s", 0.1)), [], "ideal", 2, "m/s"),
    "physics_step_0.005_mujoco": (variant(("physics_step_s", 0.005), ("control_period_s", 0.01)), [], "mujoco", 2, "mujoco engine"),
    "physics_step_1e-300_mujoco": (variant(("physics_step_s", 1e-300)), [], "mujoco", 2, "physics_step_s"),
    "ideal_step_1e-300": (variant(("ideal_step_s", 1e-300)), [], "ideal", 2, "ideal_step_s"),
    "ideal_step_too_many": (variant(("ideal_step_s", 1e-5), ("control_period_s", 0.1), ("duration_s", 0.2)), [], "ideal", 2, "steps per control period"),
    "mass_1e-300": (variant(("packages.0.mass_kg", 1e-300)), [], "ideal", 2, "packages[0].mass_kg"),
    "mass_1e-300_mujoco": (variant(("packages.0.mass_kg", 1e-300)), [], "mujoco", 2, "packages[0].mass_kg"),
    "box_1e-300": (variant(("packages.0.size_m", [1e-300, 1e-300, 1e-300])), [], "ideal", 2, "packages[0].size_m[0]"),
    "obstacle_box_1e-300": (variant(("obstacles.0.size_m", [0.4, 0.4, 1e-300])), [], "mujoco", 2, "obstacles[0].size_m[2]"),
    "mass_huge": (variant(("packages.0.mass_kg", 1e30)), [], "ideal", 2, "packages[0].mass_kg"),
    "too_many_packages": (variant(("packages", _packages(1001))), [], "ideal", 2, "at most 1000"),
    "wheel_list_huge": (variant(("faults", {"dead_wheels": [0] * 1_100_000})), [], "ideal", 2, "at most 1000000"),
    "limits_huge": (variant(("limits", {"max_voltage_v": 1e300})), [], "ideal", 2, "limits.max_voltage_v"),
    "fstc_huge": (variant(("fstc", {"surface_gain_a_per_s0": 1e300})), [], "ideal", 2, "fstc.surface_gain_a_per_s0"),
    "pid_tiny_ok": (variant(("pid", {"closed_loop_time_constant_s": 1e-3})), [], "ideal", 0, ""),
    "seed_max_ok": (variant(("seed", 2**63 - 1)), [], "ideal", 0, ""),
    "yaw_huge": (variant(("packages.0.start", [1.0, 1.0, 1e300])), [], "ideal", 2, "packages[0].start[2]"),
    "description_1mb": (variant(("description", "x" * 2**20)), [], "ideal", 2, "description"),
    "string_for_table": (variant(("floor", "big")), [], "ideal", 2, "floor"),
    "bad_toml": ("name = = 1\n", [], "ideal", 2, "not valid TOML"),
    "deep_nesting": ("x = " + "[" * 5000 + "]" * 5000 + "\n", [], "ideal", 2, "(file)"),
}


def _files(root: Path) -> set[Path]:
    return {p for p in root.rglob("*")}


def _check_run(tmp_path: Path, capsys, scenario_file: Path, argv_extra: list[str], engine: str, code: int, needle: str, record: bool = False):
    out = tmp_path / "deep" / "er" / "out"
    before = _files(tmp_path)
    rc = main(["run", str(scenario_file), "--engine", engine, "--out", str(out), *([] if record else ["--no-record"]), *argv_extra])
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert rc == code, captured.err
    assert "Traceback" not in captured.err
    assert len(lines) <= 1, lines
    if code != 0:
        assert len(lines) == 1 and lines[0].startswith("omnitwin: ") and needle in lines[0], lines
    new = _files(tmp_path) - before
    assert all(p == out or out in p.parents or p in out.parents for p in new), new  # nothing outside --out
    if out.exists():
        assert all(OUTPUT_FILE.match(p.name) for p in out.iterdir()), list(out.iterdir())  # nothing stray inside
    if code == 2:
        assert not out.exists() or not any(out.iterdir())
    return rc, out


@pytest.mark.parametrize("case", sorted(CASES))
def test_hostile_scenario(tmp_path, capsys, monkeypatch, case):
    data, extra, engine, code, needle = CASES[case]
    monkeypatch.chdir(tmp_path)  # a stray write to the working directory shows up below
    scenario_file = tmp_path / "scenario.toml"
    scenario_file.write_text(data if isinstance(data, str) else to_toml(data))
    _check_run(tmp_path, capsys, scenario_file, extra, engine, code, needle)


def _symlink_loop(tmp: Path) -> Path:
    (tmp / "a.toml").symlink_to(tmp / "b.toml")
    (tmp / "b.toml").symlink_to(tmp / "a.toml")
    return tmp / "a.toml"


def _fifo(tmp: Path) -> Path:
    os.mkfifo(tmp / "fifo.toml")
    return tmp / "fifo.toml"


def _newline_name(tmp: Path) -> Path:
    p = tmp / "bad\nname.toml"
    p.write_text(to_toml(variant(("name", DELETE))))
    return p


FILE_CASES = {
    "symlink_loop": (_symlink_loop, "cannot be read"),
    "name_too_long": (lambda tmp: tmp / ("x" * 300 + ".toml"), "cannot be read"),
    "nul_in_path": (lambda tmp: Path(str(tmp) + "/a\0b.toml"), "not a usable path"),
    "fifo": (_fifo, "not a regular file"),
    "dev_null": (lambda tmp: Path("/dev/null"), "not a regular file"),
    "directory": (lambda tmp: tmp, "is a directory"),
    "missing": (lambda tmp: tmp / "nope.toml", "no such file"),
    "newline_in_file_name": (_newline_name, "bad\\nname"),  # the stem is not a valid name: escaped, one line
}


@pytest.mark.parametrize("case", sorted(FILE_CASES))
def test_hostile_scenario_path(tmp_path, capsys, monkeypatch, case):
    make, needle = FILE_CASES[case]
    monkeypatch.chdir(tmp_path)
    _check_run(tmp_path, capsys, make(tmp_path), [], "ideal", 2, needle)


OUT_CASES = {
    "out_under_a_file": lambda tmp: (tmp / "file").write_text("x") and tmp / "file" / "sub",
    "out_with_nul": lambda tmp: Path(str(tmp) + "/o\0ut"),
}


@pytest.mark.parametrize("case", sorted(OUT_CASES))
def test_hostile_output_folder(tmp_path, capsys, case):
    out = OUT_CASES[case](tmp_path)
    scenario_file = tmp_path / "s.toml"
    scenario_file.write_text(to_toml(BASE))
    assert main(["run", str(scenario_file), "--engine", "ideal", "--out", str(out), "--no-record"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not writable" in err[0]


def test_recorded_run_leaves_only_its_files(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scenario_file = tmp_path / "s.toml"
    scenario_file.write_text(to_toml(BASE))
    _, out = _check_run(tmp_path, capsys, scenario_file, [], "ideal", 0, "", record=True)
    assert sorted(p.name for p in out.iterdir()) == ["hostile.ideal.metrics.json", "hostile.ideal.rrd"]


def test_every_command_uses_output_path(tmp_path, capsys):
    """check writes check.json through the helper; a bad name never reaches compare or check."""
    good = tmp_path / "good.toml"
    good.write_text(to_toml(variant(("expect", {"ideal": {"collisions": {"max": 0}}}))))
    out = tmp_path / "out"
    assert main(["check", str(good), "--engine", "ideal", "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["check.json"]
    bad = tmp_path / "bad.toml"
    bad.write_text(to_toml(variant(("name", "../../x"))))
    for argv in (["compare", str(bad), "--engines", "ideal,ideal"], ["check", str(bad), "--engine", "ideal"]):
        assert main([*argv, "--out", str(tmp_path / "o2")]) == 2
        assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not (tmp_path / "o2").exists()


@pytest.mark.parametrize(
    ("parts", "ok"),
    [
        (("a.json",), True),
        (("../a",), False),
        (("/abs",), False),
        (("",), False),
        ((".",), False),
        (("a/b",), False),
        (("a\0",), False),
        (("x" * 300,), False),
        (("sub", "a"), True),
    ],
)
def test_output_path(tmp_path, parts, ok):
    if ok:
        assert tmp_path.resolve() in output_path(tmp_path, *parts).parents
    else:
        with pytest.raises(OutputPathError):
            output_path(tmp_path, *parts)


def test_output_path_through_a_symlink_out_of_the_folder(tmp_path):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "link.json").symlink_to(tmp_path / "elsewhere.json")
    with pytest.raises(OutputPathError):
        output_path(tmp_path / "out", "link.json")


def test_thousand_packages_load_once_quickly(tmp_path):
    p = tmp_path / "many.toml"
    p.write_text(to_toml(variant(("packages", _packages(1000)), ("obstacles", []), ("floor", {"width_m": 20.0, "height_m": 20.0}))))
    start = time.perf_counter()
    assert len(load_scenario(p).packages) == 1000
    assert time.perf_counter() - start < 5.0  # was 92 s with the pairwise loop


def test_overlap_still_found_among_many(tmp_path):
    pk = _packages(400)
    pk[399]["start"] = [pk[0]["start"][0] + 0.1, pk[0]["start"][1], 0.0]
    p = tmp_path / "many.toml"
    p.write_text(to_toml(variant(("packages", pk), ("obstacles", []), ("floor", {"width_m": 20.0, "height_m": 20.0}))))
    from omnitwin.scenario.load import ScenarioError  # noqa: PLC0415  (the loader's error type, here only)

    with pytest.raises(ScenarioError, match="overlaps 'Q0'"):
        load_scenario(p)


# --- divergence: any non-physical state -----------------------------------------------------------
@pytest.mark.parametrize(
    ("attr", "value", "needle"),
    [
        ("package_poses", np.array([[30.0, 1.0, 0.0]]), "off the floor"),
        ("package_poses", np.array([[np.inf, 1.0, 0.0]]), "NaN or inf"),
        ("package_velocities", np.array([[60.0, 0.0]]), "speed"),
        ("package_velocities", np.array([[np.nan, 0.0]]), "speed"),
    ],
)
def test_non_physical_state_stops_the_run(tmp_path, capsys, monkeypatch, attr, value, needle):
    from omnitwin.engines.ideal import IdealPlant  # noqa: PLC0415  (patched only in this test: what the run loop reads of the ideal engine, once a step for all members)

    original = getattr(IdealPlant, attr)
    calls = {"n": 0}

    def late(self, *a, **k):
        calls["n"] += 1
        return value[None] if calls["n"] > 2 else original(self, *a, **k)  # (members, packages, ...)

    monkeypatch.setattr(IdealPlant, attr, late)
    scenario_file = tmp_path / "s.toml"
    scenario_file.write_text(to_toml(BASE))
    out = tmp_path / "out"
    assert main(["run", str(scenario_file), "--engine", "ideal", "--out", str(out), "--no-record"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "diverged at" in err[0] and needle in err[0], err
    metrics = json.loads((out / "hostile.ideal.metrics.json").read_text())
    assert metrics["diverged"] is True and needle in metrics["aborted"]


def test_parked_feed_slots_are_not_divergence(tmp_path, capsys):
    scenario_file = tmp_path / "s.toml"
    scenario_file.write_text(to_toml(variant(("feed", FEED))))
    assert main(["run", str(scenario_file), "--engine", "ideal", "--out", str(tmp_path / "o"), "--no-record", "--duration", "0.1"]) == 0


def test_voltage_beyond_bounds_stops_the_run(tmp_path, capsys, monkeypatch):
    from omnitwin.sim import drive  # noqa: PLC0415  (patched only in this test)

    monkeypatch.setattr(drive.Drive, "apply", lambda self, v, members=None: np.full_like(v, 2e4))
    scenario_file = tmp_path / "s.toml"
    scenario_file.write_text(to_toml(BASE))
    assert main(["run", str(scenario_file), "--engine", "ideal", "--out", str(tmp_path / "o"), "--no-record"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "V beyond" in err[0]


# --- one boundary for unexpected errors ----------------------------------------------------------
@pytest.mark.parametrize("debug", [False, True])
def test_unexpected_error_is_one_line_exit_1(tmp_path, capsys, monkeypatch, debug):
    from omnitwin.cli import run as cli_run  # noqa: PLC0415  (patched only in this test)

    def boom(*a, **k):
        raise RuntimeError("boom\nsecond line")

    monkeypatch.setattr(cli_run, "run_scenario", boom)
    scenario_file = tmp_path / "s.toml"
    scenario_file.write_text(to_toml(BASE))
    argv = ["run", str(scenario_file), "--engine", "ideal", "--out", str(tmp_path / "o"), "--no-record"]
    assert main(["--debug", *argv] if debug else argv) == 1
    err = capsys.readouterr().err
    assert err.strip().splitlines()[-1] == "omnitwin: error: RuntimeError: boom\\nsecond line"
    assert ("Traceback" in err) == debug
    assert not [p for p in (tmp_path / "o").iterdir()]


def test_stale_temporaries_of_dead_writers_are_removed(tmp_path, capsys):
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        out = tmp_path / "out"
        out.mkdir()
        dead_pid = 2**22 + 12345  # above Linux's pid_max: no such process
        (out / f".x.metrics.json.pid{dead_pid}.abc123.tmp").write_text("half")
        (out / f".x.rrd.pid{live.pid}.def456.tmp").write_text("writing")
        (out / "keep.txt").write_text("user file")
        scenario_file = tmp_path / "s.toml"
        scenario_file.write_text(to_toml(BASE))
        assert main(["run", str(scenario_file), "--engine", "ideal", "--out", str(out), "--no-record"]) == 0
        names = sorted(p.name for p in out.iterdir())
        assert names == sorted([f".x.rrd.pid{live.pid}.def456.tmp", "hostile.ideal.metrics.json", "keep.txt"])
    finally:
        live.kill()
        live.wait()
    assert remove_stale_temporaries(out) == [out / f".x.rrd.pid{live.pid}.def456.tmp"]


def test_write_atomic_leaves_no_temporary_on_failure(tmp_path):
    with pytest.raises(FileNotFoundError):
        write_atomic(tmp_path / "missing" / "x.json", b"{}")
    assert not list(tmp_path.rglob("*.tmp"))


def test_rrd_close_after_the_folder_was_deleted(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    rrd = RrdFile(folder / "x.rrd", "rid")
    assert ".pid" in rrd._tmp.name
    shutil.rmtree(folder)
    rrd.close()  # no traceback
    assert not folder.exists()


# --- signals (subprocesses) ----------------------------------------------------------------------
def _start_run(tmp_path: Path, duration: str) -> tuple[subprocess.Popen, Path]:
    scenario_file = tmp_path / "s.toml"
    scenario_file.write_text(to_toml(variant(("duration_s", 600.0))))
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "omnitwin.cli.main", "run", str(scenario_file), "--engine", "ideal", "--out", str(out), "--duration", duration],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    while not (out.exists() and list(out.glob(".hostile.ideal.rrd.pid*.tmp"))):  # the recording is open
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    # then the run loop starts polling: within 0.05 s on an idle 2-core machine (a Ctrl-C at once
    # lands before it, at 0.05 s and later in it, measured 2026-12-17); 1 s leaves room for a loaded one
    time.sleep(1.0)
    return proc, out


def test_double_ctrl_c_exits_130(tmp_path):
    proc, out = _start_run(tmp_path, "600")
    proc.send_signal(signal.SIGINT)
    time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    assert not list(out.glob("*.tmp")) and (out / "hostile.ideal.metrics.json").exists()


CTRL_C_DURING_IMPORTS = """
import builtins, runpy
real_import = builtins.__import__
def interrupted(name, *args, **kwargs):
    if name == "omnitwin.cli" and args and args[2] and "main" in args[2]:
        raise KeyboardInterrupt  # as a Ctrl-C lands while the command's modules load
    return real_import(name, *args, **kwargs)
builtins.__import__ = interrupted
from omnitwin.cli.entry import entry_point
entry_point()
"""


def test_ctrl_c_while_the_modules_load_is_exit_130_and_one_line():
    proc = subprocess.run([sys.executable, "-c", CTRL_C_DURING_IMPORTS], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 130 and proc.stderr == "omnitwin: interrupted\n", proc.stderr


def test_the_console_script_enters_through_the_guard():
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts["omnitwin"] == "omnitwin.cli.entry:entry_point"


def test_kill_9_leftovers_are_cleared_by_the_next_run(tmp_path, capsys):
    proc, out = _start_run(tmp_path, "600")
    proc.kill()
    proc.communicate(timeout=30)
    assert list(out.glob("*.tmp"))  # kill -9 cannot be caught: its temporary stays ...
    scenario_file = tmp_path / "s2.toml"
    scenario_file.write_text(to_toml(BASE))
    assert main(["run", str(scenario_file), "--engine", "ideal", "--out", str(out), "--no-record"]) == 0
    assert not list(out.glob("*.tmp"))  # ... until the next run in that folder


# --- property: random TOML values into every key --------------------------------------------------
def _all_keys() -> list[str]:
    keys = []
    for prefix, table in SECTIONS.items():
        dotted = {"packages[i].": "packages.0.", "obstacles[i].": "obstacles.0."}.get(prefix, prefix)
        keys += [dotted + k for k in table]
    return keys


SCALARS = st.one_of(
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.just(HUGE),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 1e-9, 1e-3, 0.002, 0.01, 1.0, 1e3, 1e9, 1e300]),
    st.text(max_size=12),
    st.sampled_from(["", "..", "/x", "B1", "fstc", "none", "pid", "hold", "paper"]),
)
VALUES = st.recursive(SCALARS, lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=3), max_leaves=8)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(key=st.sampled_from(_all_keys()), value=VALUES, feed=st.booleans())
def test_random_values_in_every_key(tmp_path_factory, key, value, feed):
    tmp = tmp_path_factory.mktemp("prop")
    data = variant(("feed", FEED)) if feed or key.startswith("feed.") else variant()
    _set(data, key, value)
    (tmp / "s.toml").write_text(to_toml(data))
    err_file = tmp / "stderr"
    with open(err_file, "w") as err:
        old, sys.stderr = sys.stderr, err
        try:
            rc = main(["run", str(tmp / "s.toml"), "--engine", "ideal", "--out", str(tmp / "out"), "--no-record", "--duration", "0.03"])
        finally:
            sys.stderr = old
    text = err_file.read_text()
    assert rc in (0, 1, 2), text
    assert "Traceback" not in text and len(text.strip().splitlines()) <= 1, text
    if (tmp / "out").exists():
        assert all(OUTPUT_FILE.match(p.name) for p in (tmp / "out").iterdir())
