"""The faults real machines have (issue 25): full disks, damaged caches, concurrent sweeps, numbers
too large to run, and signals in every phase. Each row of the issue's table is a test or a case.

Disk-full runs go through a 200 KiB tmpfs where the test can mount one (root), else they are
skipped and the same path is covered by a monkeypatched ``os.write`` that fails with ENOSPC.
"""

from __future__ import annotations

import errno
import glob
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
import pyarrow.parquet as pq
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from omnitwin.analysis.sweep_file import MAX_RUNS, MAX_SEED, SWEEP, confined_glob, load_sweep
from omnitwin.cli.main import main
from omnitwin.engines.mujoco import cache
from omnitwin.engines.plant import BoxBody
from omnitwin.io import atomic
from omnitwin.io.atomic import WriteError, write_atomic
from omnitwin.io.lock import folder_lock
from omnitwin.io.recording import RrdFile
from omnitwin.model.floor import Floor
from omnitwin.model.geometry import rectangle_clearance, rectangle_corners
from omnitwin.model.params import PAPER, PHYSICAL
from omnitwin.scenario.load import ENGINES, ScenarioError
from omnitwin.sim.metrics import candidate_pairs, clearance_series

from .conftest import ROOT, rerun_cli
from .test_hostile import BASE, VALUES, to_toml


@pytest.fixture
def full_disk(tmp_path):
    """A 200 KiB tmpfs (skipped where it cannot be mounted: not root, no tmpfs)."""
    mount = tmp_path / "small"
    mount.mkdir()
    if shutil.which("mount") is None or os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    proc = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", str(mount)], capture_output=True)
    if proc.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs: {proc.stderr.decode(errors='replace').strip()}")
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], check=False)


def _one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and "ERROR" not in err and "\x1b[" not in err, err
    return lines[0]


def _scenario(tmp_path: Path, **changes) -> Path:
    path = tmp_path / "s.toml"
    path.write_text(to_toml({**BASE, **changes}))
    return path


# --- row 3 and 4: writes under a full disk ---------------------------------------------------------
def _enospc_after(monkeypatch, budget: int, code: int = errno.ENOSPC) -> None:
    """os.write accepts `budget` bytes in all, then fails with `code` (a disk that fills up)."""
    real = os.write
    left = {"n": budget}

    def write(fd, data):
        if left["n"] <= 0:
            raise OSError(code, os.strerror(code))
        n = real(fd, bytes(data)[: left["n"]])
        left["n"] -= n
        return n

    monkeypatch.setattr(atomic.os, "write", write)


@pytest.mark.parametrize(("code", "reason"), [(errno.ENOSPC, "disk full"), (errno.EIO, "I/O error")])
def test_write_atomic_on_a_failing_disk_publishes_nothing(tmp_path, monkeypatch, code, reason):
    target = tmp_path / "x.json"
    target.write_bytes(b"old")
    _enospc_after(monkeypatch, 10, code)
    with pytest.raises(WriteError, match=f"^{reason} writing "):
        write_atomic(target, b"0123456789" * 100)
    assert target.read_bytes() == b"old"  # the old file stands
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.json"]  # the temporary is gone
    assert not atomic.LIVE_TEMPORARIES


def test_a_short_write_is_retried_not_published_short(tmp_path, monkeypatch):
    real = os.write
    monkeypatch.setattr(atomic.os, "write", lambda fd, data: real(fd, bytes(data)[:7]))  # 7 bytes a call
    write_atomic(tmp_path / "x.bin", bytes(range(256)) * 4)
    assert (tmp_path / "x.bin").read_bytes() == bytes(range(256)) * 4


def test_publish_refuses_a_file_of_the_wrong_size(tmp_path):
    tmp = atomic.make_temp(tmp_path / "x.bin")
    tmp.write_bytes(b"short")
    with pytest.raises(WriteError):
        atomic.publish(tmp, tmp_path / "x.bin", size=100)
    assert not list(tmp_path.iterdir())


def test_metrics_json_on_a_failing_disk_is_one_line_exit_1(tmp_path, monkeypatch, capsys):
    _enospc_after(monkeypatch, 0)
    out = tmp_path / "out"
    out.mkdir()
    assert main(["run", str(_scenario(tmp_path)), "--engine", "ideal", "--out", str(out), "--no-record"]) == 1
    assert _one_error_line(capsys.readouterr().err) == f"omnitwin: error: disk full writing {out / 'hostile.ideal.metrics.json'}"
    assert not list(out.iterdir())


def test_recorded_run_on_a_full_tmpfs(tmp_path, full_disk):
    """Row 3: exit 1, one line, no Rust ERROR, no .rrd under its final name, no temporary."""
    scenario = _scenario(tmp_path, duration_s=20.0)
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("RUST_LOG", None)
    argv = [sys.executable, "-m", "omnitwin", "run", str(scenario), "--engine", "ideal", "--out", str(full_disk)]
    proc = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 1, proc.stderr
    assert _one_error_line(proc.stderr) == f"omnitwin: error: disk full writing {full_disk / 'hostile.ideal.rrd'}"
    assert not list(full_disk.iterdir())


def test_a_published_rrd_verifies(tmp_path):
    """The other half of row 3: what is published is whole (rerun rrd verify)."""
    out = tmp_path / "out"
    assert main(["run", str(_scenario(tmp_path)), "--engine", "ideal", "--out", str(out)]) == 0
    proc = subprocess.run([rerun_cli(), "rrd", "verify", str(out / "hostile.ideal.rrd")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_a_torn_rrd_is_not_published(tmp_path):
    rrd = RrdFile(tmp_path / "x.rrd", "rid")
    rrd.stream.flush(timeout_sec=10)
    real_disconnect = rrd.stream.disconnect

    def disconnect_and_tear():
        real_disconnect()
        data = rrd._tmp.read_bytes()
        rrd._tmp.write_bytes(data[: len(data) // 2])  # as a disk that filled up mid-stream leaves it

    rrd.stream.disconnect = disconnect_and_tear
    with pytest.raises(WriteError):
        rrd.close()
    assert not list(tmp_path.iterdir())


# --- rows 4 and 5: a cache that checks what it loads -----------------------------------------------
SMALL_FLOOR = (0.6, 0.4)
CACHE_BOX = BoxBody("P1", 0.3, 0.2, 0.1, 1.0, (0.3, 0.2, 0.0))


def _cached(params=PHYSICAL, packages=(CACHE_BOX,)):
    return cache.compile_cached(Floor(*SMALL_FLOOR), params, list(packages), [], n_slots=None)


def _entry(params=PHYSICAL) -> Path:
    return cache.cache_dir() / f"floor_{cache.model_key(Floor(*SMALL_FLOOR), params, [CACHE_BOX], [], None)}.mjb"


def _damage(path: Path, how: str) -> None:
    data = bytearray(path.read_bytes())
    if how.startswith("random"):
        at = int(len(data) * int(how[6:]) / 100)
        data[at : at + 65536] = np.random.default_rng(0).bytes(len(data[at : at + 65536]))
    elif how == "truncated":
        del data[len(data) // 8 :]
    elif how == "foreign":
        data = bytearray(cache.mjb_bytes(mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='1 1 .1' type='box'/></worldbody></mujoco>")))
    elif how == "empty":
        data = bytearray()
    path.write_bytes(bytes(data))


@pytest.mark.parametrize("how", ["random5", "random30", "random70", "truncated", "foreign", "empty"])
def test_a_damaged_cache_file_is_rebuilt_with_one_warning(tmp_path, monkeypatch, capsys, how):
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(tmp_path / "cache"))
    clean = cache.mjb_bytes(_cached())
    _damage(_entry(), how)
    capsys.readouterr()
    model = _cached()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"omnitwin: warning: model cache {_entry()}: ") and err[0].endswith("; rebuilt"), err
    assert cache.mjb_bytes(model) == clean
    assert cache.read_cache_entry(_entry(), _entry().stem.removeprefix("floor_")) == clean  # repaired on disk
    _cached()
    assert capsys.readouterr().err == ""  # and loaded quietly from then on


def test_another_parameter_sets_model_under_this_key_is_refused(tmp_path, monkeypatch, capsys):
    """Row 5: the paper set's file copied under the physical key."""
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(tmp_path / "cache"))
    physical = cache.mjb_bytes(_cached(PHYSICAL))
    _cached(PAPER)
    shutil.copyfile(_entry(PAPER), _entry(PHYSICAL))
    capsys.readouterr()
    assert cache.mjb_bytes(_cached(PHYSICAL)) == physical
    assert "another model's key" in capsys.readouterr().err


def test_a_forged_header_still_meets_the_floor_check(tmp_path, monkeypatch, capsys):
    """A whole, well-formed entry of another floor's model under this key: the counts refuse it."""
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(tmp_path / "cache"))
    clean = cache.mjb_bytes(_cached())
    other = cache.compile_cached(Floor(0.9, 0.4), PHYSICAL, [CACHE_BOX], [], n_slots=None)
    key = _entry().stem.removeprefix("floor_")
    _entry().write_bytes(cache.cache_entry(key, cache.mjb_bytes(other)))
    capsys.readouterr()
    assert cache.mjb_bytes(_cached()) == clean
    assert "bodies" in capsys.readouterr().err


@pytest.mark.parametrize("n_slots", [None, 9])
def test_a_fresh_model_passes_its_own_check_in_both_layouts(tmp_path, monkeypatch, capsys, n_slots):
    """The counts check_model expects are those the builder makes: the full floor and a window of
    wheel slots (a miscount would refuse every cached model and rebuild it on every run)."""
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(tmp_path / "cache"))
    first = cache.compile_cached(Floor(*SMALL_FLOOR), PHYSICAL, [CACHE_BOX], [], n_slots=n_slots)
    again = cache.compile_cached(Floor(*SMALL_FLOOR), PHYSICAL, [CACHE_BOX], [], n_slots=n_slots)
    assert capsys.readouterr().err == ""  # the second came from the cache, quietly
    assert cache.mjb_bytes(first) == cache.mjb_bytes(again)
    assert again.nbody == cache.model_bodies(Floor(*SMALL_FLOOR), PHYSICAL, 1, n_slots) and again.nu == cache.model_motors(Floor(*SMALL_FLOOR), n_slots)


def test_check_model_names_the_missing_box():
    model = _cached()
    with pytest.raises(ValueError, match="no body 'package_P2'"):
        cache.check_model(model, Floor(*SMALL_FLOOR), PHYSICAL, [CACHE_BOX, BoxBody("P2", 0.3, 0.2, 0.1, 1.0, (0.1, 0.1, 0.0))][1:], [], None)
    with pytest.raises(ValueError, match="is not the"):
        cache.check_model(model, Floor(*SMALL_FLOOR), PHYSICAL, [BoxBody("P1", 0.4, 0.2, 0.1, 1.0, (0.3, 0.2, 0.0))], [], None)


def test_a_cache_on_a_full_disk_is_a_warning_and_leaves_no_file(monkeypatch, capsys, full_disk):
    """Row 4: the run goes on with the model it compiled; nothing torn is published."""
    monkeypatch.setenv("OMNITWIN_CACHE_DIR", str(full_disk))
    model = _cached()
    assert model.nbody > 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "disk full writing" in err[0], err
    assert not list(full_disk.iterdir())


# --- rows 6-9 and 12-14, 20: sweeps with the checks scenarios have --------------------------------
SCENARIO = str(ROOT / "scenarios" / "paper" / "two_packages.toml")


def _sweep_file(tmp_path: Path, body: str = "", name: str = "sw.toml") -> Path:
    path = tmp_path / name
    path.write_text(f'[sweep]\nscenarios = ["{SCENARIO}"]\nengines = ["ideal"]\nduration_s = 2.0\n{body}')
    return path


def _sweep_fails(capsys, argv: list[str], needle: str, code: int = 2) -> str:
    assert main(argv) == code
    line = _one_error_line(capsys.readouterr().err)
    assert line.startswith("omnitwin: error: ") and needle in line, line
    return line


def _fifo(tmp_path: Path) -> Path:
    path = tmp_path / "fifo.toml"
    os.mkfifo(path)
    return path


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (_fifo, "(file): not a regular file"),  # row 7: would hang on read
        (lambda tmp: Path("/dev/zero"), "(file): not a regular file"),  # row 7: MemoryError before
        (
            lambda tmp: _sweep_file(tmp, name="g.toml").write_text('[sweep]\nscenarios = ["/proc/**/*.toml"]\n') and tmp / "g.toml",
            "reaches into /proc",
        ),  # row 8
        (lambda tmp: _sweep_file(tmp, "seeds = {first = 9223372036854775806, count = 3}\n"), "sweep.seeds.count: the last seed"),  # row 9
        (lambda tmp: _sweep_file(tmp, "seeds = [9223372036854775808]\n"), "integer out of range"),
        (lambda tmp: _sweep_file(tmp, "[sweep.vary]\n" + "a" + ".a" * 3000 + " = [1]\n"), "nested more than 32 deep"),  # row 6
        (lambda tmp: _sweep_file(tmp, "x = " + "[" * 3000 + "]" * 3000 + "\n"), "nested more than 32 deep"),
        (lambda tmp: tmp, "(file): is a directory, not a sweep file"),
    ],
    ids=["fifo", "dev_zero", "proc_glob", "seed_overflow", "huge_seed", "deep_dotted", "deep_arrays", "directory"],
)
def test_hostile_sweep_file_is_one_line_exit_2(tmp_path, capsys, make, needle):
    _sweep_fails(capsys, ["sweep", str(make(tmp_path)), "--out", str(tmp_path / "out")], needle)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("where", ["scenario", "expect"])
def test_deep_nesting_in_a_scenario_is_file_key_reason(tmp_path, capsys, where):
    """Row 6: 2,000-5,000 deep tables are FILE: KEY: REASON and exit 2, not a RecursionError."""
    text = to_toml(BASE) + ("\n[expect]\n" + "a" + ".a" * 4000 + " = 1\n" if where == "expect" else "\n[" + ".".join(["t"] * 2000) + "]\nz = 1\n")
    path = tmp_path / "deep.toml"
    path.write_text(text)
    line = _sweep_fails(capsys, ["run", str(path), "--engine", "ideal", "--out", str(tmp_path / "out"), "--no-record"], "nested more than 32 deep")
    assert line.startswith(f"omnitwin: error: {path}: ")


def test_a_glob_matches_only_regular_files_and_the_same_as_glob(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for rel in ("a/x.toml", "a/b/y.toml", "a/.hidden/z.toml", "c.toml", "a/b/c/d.toml"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text("")
    os.mkfifo(tmp_path / "a" / "pipe.toml")
    (tmp_path / "a" / "loop").symlink_to(tmp_path / "a")  # a symlinked folder is not walked

    def fail(key, reason):
        return AssertionError(f"{key}: {reason}")

    for pattern in ("**/*.toml", "a/*.toml", "a/**/*.toml", "*/*/*.toml", "a/b/*", str(tmp_path / "a" / "*.toml")):
        expected = sorted(p for p in glob.glob(pattern, recursive=True) if os.path.isfile(p) and "loop" not in p and not p.endswith("pipe.toml"))
        assert confined_glob(pattern, "k", fail) == expected, pattern


def test_a_second_sweep_into_the_same_folder_is_refused(tmp_path, capsys):
    """Row 12: one sweep at a time per --out (the lock is the kernel's: held here by a child)."""
    out = tmp_path / "out"
    out.mkdir()
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; from omnitwin.io.lock import folder_lock\nwith folder_lock(sys.argv[1], 'sweep'):\n print('held', flush=True); time.sleep(60)",
            str(out),
        ],
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        line = _sweep_fails(capsys, ["sweep", str(_sweep_file(tmp_path)), "--out", str(out)], "another sweep is writing into this folder")
        assert f"(pid {holder.pid})" in line
        assert sorted(p.name for p in out.iterdir()) == [".omnitwin.lock"]
    finally:
        holder.kill()
        holder.communicate()
    with folder_lock(out, "sweep"):  # released with its holder, even by kill -9
        pass


def test_resume_refuses_another_sweep_file(tmp_path, capsys):
    """Row 12: --resume compares the sweep file's sha256 with the folder's copy."""
    out = tmp_path / "out"
    (out / "parts").mkdir(parents=True)
    (out / "parts" / "somerun.parquet").write_bytes(b"row")
    (out / "sweep.toml").write_text("[sweep]\nscenarios = ['other.toml']\n")
    _sweep_fails(capsys, ["sweep", str(_sweep_file(tmp_path)), "--out", str(out), "--resume"], "holds the rows of another sweep file")
    (out / "sweep.toml").write_bytes(_sweep_file(tmp_path).read_bytes())
    _sweep_fails(capsys, ["sweep", str(_sweep_file(tmp_path)), "--out", str(out), "--resume"], "1 rows in")  # same file, foreign rows
    assert (out / "parts" / "somerun.parquet").read_bytes() == b"row"


@pytest.mark.parametrize("planted", ["parts", "plots", "recordings", "summary.md", "results.parquet", "sweep.toml"])
def test_a_planted_symlink_in_a_sweep_folder_is_refused_before_any_run(tmp_path, capsys, planted):
    """Row 13: nothing is written through a symlink out of --out."""
    victim = tmp_path / "victim"
    victim.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    (out / planted).symlink_to(victim if "." not in planted else victim / "file")
    _sweep_fails(capsys, ["sweep", str(_sweep_file(tmp_path)), "--out", str(out)], "is not inside the output folder")
    assert not list(victim.iterdir())


@pytest.mark.parametrize("planted", ["scene.xml", "scene.mjb", "assets"])
def test_build_model_writes_nothing_through_a_planted_symlink(tmp_path, capsys, planted):
    """Row 14: build-model overwrote the victim."""
    victim = tmp_path / "victim"
    victim.write_text("precious")
    out = tmp_path / "m"
    out.mkdir()
    (out / planted).symlink_to(victim if planted != "assets" else tmp_path)
    _sweep_fails(capsys, ["build-model", "--floor", "0.54x0.32", "--out", str(out)], "is not inside the output folder")
    assert victim.read_text() == "precious"
    assert sorted(p.name for p in out.iterdir()) == [planted]


def test_build_model_on_a_read_only_folder_is_one_line(tmp_path, capsys):
    """Row 17 (read-only file system: a read-only folder as root is not read-only, so a read-only bind mount)."""
    ro = tmp_path / "ro"
    ro.mkdir()
    if subprocess.run(["mount", "--bind", "-o", "ro", str(ro), str(ro)], capture_output=True).returncode != 0:
        pytest.skip("cannot make a read-only mount")
    try:
        subprocess.run(["mount", "-o", "remount,bind,ro", str(ro)], check=False)
        _sweep_fails(capsys, ["build-model", "--floor", "0.54x0.32", "--out", str(ro / "m")], "not writable")
    finally:
        subprocess.run(["umount", "-l", str(ro)], check=False)


def test_an_unreachable_address_fails_within_30_s(tmp_path, capsys):
    """Row 10: more than 120 s of Ray's retries before."""
    started = time.monotonic()
    _sweep_fails(capsys, ["sweep", str(_sweep_file(tmp_path)), "--out", str(tmp_path / "out"), "--address", "127.0.0.1:1"], "no Ray cluster answers there")
    assert time.monotonic() - started < 30
    assert not (tmp_path / "out").exists()


# --- property: the sweep loader, as the scenario loader has one ------------------------------------
SWEEP_KEYS = [*(f"sweep.{k}" for k in SWEEP if k != "vary"), "sweep.seeds.first", "sweep.seeds.count", "sweep.vary.sensing.noise_std_m", "sweep.vary.seed"]


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(key=st.sampled_from(SWEEP_KEYS), value=VALUES)
def test_random_values_in_every_sweep_key(tmp_path_factory, key, value):
    """load_sweep returns a Sweep inside every limit, or raises ScenarioError naming the file: never
    another exception, never a hang."""
    data = {"sweep": {"scenarios": [SCENARIO], "engines": ["ideal"], "duration_s": 2.0, "seeds": {"first": 0, "count": 2}}}
    table, _, sub = key.removeprefix("sweep.").partition(".")
    if table == "seeds" and sub:
        data["sweep"]["seeds"][sub] = value
    elif table == "vary":
        data["sweep"]["vary"] = {sub: value}
    else:
        data["sweep"][table] = value
    path = tmp_path_factory.mktemp("sweep") / "s.toml"
    path.write_text(to_toml(data))
    try:
        sweep = load_sweep(path)
    except ScenarioError as exc:
        assert exc.path == path or str(path) in str(exc)
        return
    assert 1 <= sweep.n_runs <= MAX_RUNS
    assert all(isinstance(s, int) and 0 <= s <= MAX_SEED for s in sweep.seeds)
    assert set(sweep.engines) <= set(ENGINES)
    assert all(Path(s).is_file() for s in sweep.scenarios)


# --- rows 1 and 2: every phase can be interrupted; the clearance pass is cheap ----------------------
def _clearance_all_pairs(poses, sizes, obstacle_poses, obstacle_sizes):
    """The reference: every pair at every step (the pass before issue 25)."""
    t_count, n = poses.shape[:2]
    min_clear, overlap = np.full(t_count, np.inf), np.zeros(t_count, dtype=bool)
    corners = [rectangle_corners(poses[:, i], sizes[i]) for i in range(n)]
    fixed = [np.broadcast_to(rectangle_corners(obstacle_poses[j], obstacle_sizes[j]), (t_count, 4, 2)) for j in range(len(obstacle_poses))]
    pairs = [(corners[i], corners[j]) for i in range(n) for j in range(i + 1, n)] + [(corners[i], oc) for i in range(n) for oc in fixed]
    for a, b in pairs:
        c = rectangle_clearance(a, b)
        min_clear = np.minimum(min_clear, c)
        overlap |= c <= 0.0
    return min_clear, overlap


@pytest.mark.parametrize(("n", "m", "spread"), [(1, 0, 5.0), (2, 1, 3.0), (4, 3, 2.0), (40, 5, 6.0), (70, 8, 4.0), (60, 0, 1.0)])
def test_the_pruned_clearance_pass_equals_every_pair_bit_for_bit(n, m, spread):
    rng = np.random.default_rng(n * 100 + m)
    t_count = 30
    poses = np.concatenate([rng.uniform(0, spread, (t_count, n, 2)), rng.uniform(-np.pi, np.pi, (t_count, n, 1))], axis=2)
    sizes = np.sort(rng.uniform(0.05, 0.6, (n, 2)), axis=1)[:, ::-1]
    obstacle_poses = np.column_stack([rng.uniform(0, spread, (m, 2)), rng.uniform(-np.pi, np.pi, m)]).reshape(-1, 3)
    obstacle_sizes = np.sort(rng.uniform(0.05, 0.6, (m, 2)), axis=1)[:, ::-1].reshape(-1, 2)
    got = clearance_series(poses, sizes, obstacle_poses, obstacle_sizes)
    want = _clearance_all_pairs(poses, sizes, obstacle_poses, obstacle_sizes)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(got[1], want[1])
    if n * spread < 5:
        assert got[1].any()  # the case has overlaps, so both answers are tested


def test_the_clearance_pass_of_a_thousand_parked_packages_measures_few_pairs():
    """Row 1: 1,000 packages (a pool of 999 parked 3 m apart) took minutes in the pairwise pass."""
    n, t_count = 1000, 3
    poses = np.zeros((t_count, n, 3))
    poses[:, :, 0] = -50.0 - 3.0 * np.arange(n)
    steps, _, _ = candidate_pairs(poses[:, :, :2], np.full(n, 0.45), n)
    assert len(steps) <= 2 * n * t_count  # neighbours only, not n^2 / 2 = 499,500 per step
    clear, overlap = clearance_series(poses, np.tile([0.8, 0.4], (n, 1)), np.zeros((0, 3)), np.zeros((0, 2)))
    np.testing.assert_allclose(clear, 3.0 - 0.8)
    assert not overlap.any()


# --- rows 15-19: every command's numbers capped before work starts --------------------------------
PAPER_TWO = str(ROOT / "scenarios" / "paper" / "two_packages.toml")
CAPPED = {
    "validate_step": (["validate", "--step", "1e-9"], "--step must be >= 1e-05 s"),
    "check_members": (["check", PAPER_TWO, "--members", "1000000000"], "--members must be between 1 and 10000"),
    "check_workers": (["check", PAPER_TWO, "--workers", "100000"], "--workers must be between 1 and 1024"),
    "suggest_members": (["suggest-expect", PAPER_TWO, "--members", "1000000000"], "--members must be between 1 and 10000"),
    "suggest_ci_members": (["suggest-expect", PAPER_TWO, "--ci-members", "1000000000"], "--ci-members must be between 1 and 10000"),
    "build_model_floor": (["build-model", "--floor", "1e9x1e9", "--out", "{tmp}/m"], "--floor sides must be between 0.1 and 100 m"),
    "build_model_full_floor": (["build-model", "--floor", "100x100", "--out", "{tmp}/m"], "--floor: the model would have 4,551,139 bodies"),
    "build_model_slots": (["build-model", "--floor", "10x10", "--layout", "window", "--slots", "100000000", "--out", "{tmp}/m"], "--slots must be between"),
    "build_model_many_slots": (
        ["build-model", "--floor", "10x10", "--layout", "window", "--slots", "10000", "--out", "{tmp}/m"],
        "--slots: the model would have",
    ),
    "bench_floor": (["bench", "--floor", "1e9x1e9"], "--floor sides must be between 0.1 and 100 m"),
    "bench_short": (["bench", "--short", "1e9"], "--short must be <= 600 s"),
    "bench_duration": (["bench", "--duration", "1e9"], "duration_s: "),
    "validate_json_folder": (["validate", "--json", "{tmp}/missing/x.json"], "the folder"),
    "sweep_workers": (["sweep", "{tmp}/sw.toml", "--out", "{tmp}/o", "--workers", "100000"], "--workers must be between 0 and 1024"),
    "run_seed": (["run", PAPER_TWO, "--seed", str(2**64)], "--seed must be between 0 and 9223372036854775807"),
    "run_member": (["run", PAPER_TWO, "--member", str(10**12)], "--member must be between"),
}


@pytest.mark.parametrize("case", sorted(CAPPED))
def test_numbers_are_capped_before_work_starts(tmp_path, capsys, case):
    argv, needle = CAPPED[case]
    _sweep_file(tmp_path)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors: one line, exit 2 (cli/args.Parser)
        code = exc.code
    assert code == 2
    line = _one_error_line(capsys.readouterr().err)
    assert line.startswith("omnitwin: error: ") and needle in line, line
    assert not (tmp_path / "m").exists() and not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    ("content", "needle"),
    [(None, "not a regular file"), ("{", "not JSON"), ('{"members": 3}', "expected {"), ("[1, 2]", "expected {"), ('{"members": []}', "expected {")],
    ids=["fifo", "bad_json", "wrong_shape", "a_list", "empty"],
)
def test_members_from_a_hostile_file_is_one_line(tmp_path, capsys, content, needle):
    """Row 18: /dev/zero, a FIFO or wrong JSON as --members-from (a hang or internal errors before)."""
    path = tmp_path / "m.json"
    if content is None:
        os.mkfifo(path)
    else:
        path.write_text(content)
    _sweep_fails(capsys, ["suggest-expect", PAPER_TWO, "--members-from", str(path)], needle)


def test_expect_members_beyond_the_cap_is_file_key_reason(tmp_path, capsys):
    """Row 15: [expect] members = 2^63 - 1 ran (or hung) an ensemble of that size."""
    path = tmp_path / "e.toml"
    path.write_text(to_toml(BASE) + f"\n[expect.ideal]\nmembers = {2**63 - 1}\n")
    _sweep_fails(capsys, ["check", str(path), "--engine", "ideal", "--out", str(tmp_path / "o")], "expect.ideal.members: expected the ensemble size")


def test_a_feed_box_longer_than_the_floor_is_refused(tmp_path, capsys):
    """Row 19: [feed] size_m = [50, 0.4, 0.2] on a 4 x 4 m floor."""
    feed = {"pool": 2, "interval_s": 1.0, "speed_m_per_s": 0.5, "lanes": [[[0.5, 3.0], [3.5, 3.0]]], "size_m": [50.0, 0.4, 0.2]}
    path = _scenario(tmp_path, feed=feed)
    _sweep_fails(
        capsys, ["run", str(path), "--engine", "ideal", "--out", str(tmp_path / "o"), "--no-record"], "feed.size_m: box 50 m long is larger than the floor"
    )


@pytest.mark.parametrize(("size", "floor"), [([100.0, 100.0, 0.2], 100.0), ([0.3, 0.2, 0.1], 20.0)], ids=["one_huge_box", "thousand_boxes"])
def test_a_twin_model_too_large_to_build_is_refused_before_the_build(tmp_path, capsys, size, floor):
    """Rows 1 and 2 on the twin: a 100 x 100 m box, or 1,000 boxes, on the mujoco engine."""
    n = 1 if size[0] > 1 else 1000
    packages = [
        {
            "name": f"P{i}",
            "size_m": size,
            "start": [0.5 * floor if n == 1 else 0.5 + 0.6 * (i % 32), 0.5 * floor if n == 1 else 0.5 + 0.6 * (i // 32), 0.0],
            "controller": "none",
        }
        for i in range(n)
    ]
    path = tmp_path / "big.toml"
    path.write_text(to_toml({"name": "big", "duration_s": 0.01, "floor": {"width_m": floor, "height_m": floor}, "packages": packages}))
    _sweep_fails(capsys, ["run", str(path), "--engine", "mujoco", "--out", str(tmp_path / "o"), "--no-record"], "packages: the twin's model would have")


# --- rows 1, 2 and 11: signals in phases that do not poll (subprocesses) ---------------------------
def _handles_sigterm(pid: int) -> bool:
    """The process has installed a SIGTERM handler (its imports are done; Linux /proc)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    caught = int(next(line.split()[1] for line in status.splitlines() if line.startswith("SigCgt:")), 16)
    return bool(caught & (1 << (signal.SIGTERM - 1)))


def _stop_after(argv: list[str], tmp_path: Path, settle_s: float, sig: int = signal.SIGTERM) -> tuple[int, str, float]:
    """Start the CLI, wait until it handles SIGTERM and then settle_s more, signal it; returns
    (exit code, stderr, seconds from the signal to the exit)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMNITWIN_CACHE_DIR": str(tmp_path / "cache")}
    proc = subprocess.Popen([sys.executable, "-m", "omnitwin", *argv], cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not _handles_sigterm(proc.pid):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    time.sleep(settle_s)
    assert proc.poll() is None, proc.communicate()
    sent = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, err, time.monotonic() - sent


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["sigterm", "sigint"])
def test_a_signal_during_the_model_build_stops_it(tmp_path, sig):
    """Row 2: the build of a large model ignored SIGTERM for 15 s and more. The 10 x 10 m floor in
    full layout takes minutes to build; the command must stop within seconds (a loaded machine is
    allowed a few; 2 s were measured on a shared 2-core machine at load 17)."""
    code, err, took = _stop_after(["build-model", "--floor", "10x10", "--out", "m"], tmp_path, 3.0, sig)
    assert code == 130 and err == "omnitwin: interrupted\n", err
    assert took < 10.0, took
    assert not (tmp_path / "m").exists() or not [p for p in (tmp_path / "m").rglob("*") if p.is_file()]


def test_a_signal_that_a_c_extension_turns_into_another_error_is_still_an_interruption(tmp_path, capsys, monkeypatch):
    """CI, 2026-12-18: SIGTERM during the model build reached the handler while pybind11 converted
    an argument; pybind11 turned its KeyboardInterrupt into "TypeError: incompatible function
    arguments" (exit 1 with that line, not 130). Any error after a signal is now the interruption."""
    from omnitwin.cli import build_model  # noqa: PLC0415

    def converted(*args):
        try:
            os.kill(os.getpid(), signal.SIGTERM)  # nobody polls: the handler raises KeyboardInterrupt here
            time.sleep(1.0)
        except KeyboardInterrupt:
            raise TypeError("(): incompatible function arguments") from None  # what pybind11 makes of it
        return 0

    def fails(*args):
        raise TypeError("a real error")

    monkeypatch.setattr(build_model, "model_bodies", converted)  # the build's first call into the model
    assert main(["build-model", "--floor", "2x2", "--out", str(tmp_path / "m")]) == 130
    assert capsys.readouterr().err == "omnitwin: interrupted\n"
    monkeypatch.setattr(build_model, "model_bodies", fails)
    assert main(["build-model", "--floor", "2x2", "--out", str(tmp_path / "m")]) == 1  # no signal: the error is the error
    assert capsys.readouterr().err == "omnitwin: error: TypeError: a real error\n"


def _workers(pid: int) -> list[int]:
    """The live pool workers (multiprocessing's spawned processes) whose parent is pid (Linux /proc)."""
    found = []
    for proc_dir in Path("/proc").glob("[0-9]*"):
        try:
            state, parent = (proc_dir / "stat").read_text().rsplit(")", 1)[1].split()[:2]
            cmdline = (proc_dir / "cmdline").read_bytes()
        except OSError:
            continue
        if int(parent) == pid and state != "Z" and b"spawn_main" in cmdline:
            found.append(int(proc_dir.name))
    return found


def _alive(pid: int) -> bool:
    try:
        return (Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]) != "Z"
    except OSError:
        return False


@pytest.mark.slow
def test_sigterm_to_a_check_on_worker_processes_ends_its_runs_now(tmp_path):
    """A check's process pool waited for its runs in flight before it exited on SIGTERM (6.4 s
    measured on an ideal paper case; a whole twin run here, 30 s and more): its workers are now
    ended at once."""
    scenario = ROOT / "scenarios" / "paper" / "four_packages.toml"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OMNITWIN_CACHE_DIR": str(tmp_path / "cache")}
    argv = [sys.executable, "-m", "omnitwin", "check", str(scenario), "--engine", "mujoco", "--members", "2", "--workers", "2", "--quiet", "--out", "o"]
    proc = subprocess.Popen(argv, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while len(_workers(proc.pid)) < 2:
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.1)
    time.sleep(10.0)  # the workers have built the twin's model and their runs are under way
    workers = _workers(proc.pid)
    assert proc.poll() is None and len(workers) == 2, proc.communicate()
    sent = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    took = time.monotonic() - sent
    assert proc.returncode == 130 and err == "omnitwin: interrupted\n", err
    assert took < 10.0, took
    assert not [w for w in workers if _alive(w)]


def test_sigterm_to_a_sweep_exits_130_with_one_line_and_keeps_its_rows(tmp_path):
    """Row 11: exit 134 and a 7-line Ray crash dump before."""
    sweep = _sweep_file(tmp_path, "seeds = { first = 0, count = 200 }\n")
    (tmp_path / "home").mkdir()
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HOME": str(tmp_path / "home")}
    env = {k: v for k, v in env.items() if not k.startswith("RAY_AUTH")}
    env["TMPDIR"] = temp = tempfile.mkdtemp(prefix="ot")  # short: Ray's socket paths stay < 108 bytes
    proc = subprocess.Popen(
        [sys.executable, "-m", "omnitwin", "sweep", str(sweep), "--out", "o", "--workers", "1"],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 240
    while not list((tmp_path / "o" / "parts").glob("*.parquet")):  # Ray is up and rows are being saved
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.2)
    sent = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    took = time.monotonic() - sent
    assert proc.returncode == 130 and err == "omnitwin: interrupted\n", err
    saved = {p.stem for p in (tmp_path / "o" / "parts").glob("*.parquet")}
    assert saved and set(pq.read_table(tmp_path / "o" / "results.parquet").column("run_id").to_pylist()) == saved
    assert took < 30.0, took  # Ray's shutdown: 5-7 s measured on the shared machine
    assert not (tmp_path / "home" / ".ray").exists()  # row 20: no token under the home folder
    try:
        assert not list(Path(temp).iterdir())  # Ray's session folder was removed
    finally:
        shutil.rmtree(temp, ignore_errors=True)
