"""The faults real machines have (issue 25): full disks, damaged caches, concurrent sweeps, numbers
too large to run, and signals in every phase. Each row of the issue's table is a test or a case.

Disk-full runs go through a 200 KiB tmpfs where the test can mount one (root), else they are
skipped and the same path is covered by a monkeypatched ``os.write`` that fails with ENOSPC.
"""

from __future__ import annotations

import errno
import os
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from omnitwin.cli.main import main
from omnitwin.engines.mujoco import cache
from omnitwin.engines.plant import BoxBody
from omnitwin.io import atomic
from omnitwin.io.atomic import WriteError, write_atomic
from omnitwin.io.recording import RrdFile
from omnitwin.model.floor import Floor
from omnitwin.model.params import PAPER, PHYSICAL

from .conftest import ROOT, rerun_cli
from .test_hostile import BASE, to_toml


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
