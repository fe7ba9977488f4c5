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

import pytest

from omnitwin.cli.main import main
from omnitwin.io import atomic
from omnitwin.io.atomic import WriteError, write_atomic
from omnitwin.io.recording import RrdFile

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
