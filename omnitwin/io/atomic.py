"""Output files: written atomically so a failed or interrupted run never leaves half a file.

Every write takes the route git and SQLite take for their own files: a temporary beside the
destination, every byte written (a short write is retried), flushed and fsynced, its size checked
against what was meant to be written, renamed onto the destination, and the folder fsynced so the
rename itself survives a power cut. A write that fails on the way (ENOSPC, EIO, a quota) removes
its temporary and raises :class:`WriteError` (the CLI prints ``omnitwin: error: disk full writing
FILE`` and exits 1): nothing is ever published under the final name that was not whole on disk.

A temporary file carries its writer's process id in its name (``.NAME.pid<PID>.<random>.tmp``):
kill -9 cannot be caught, so the next command writing into that folder removes the temporaries
whose writer is gone (:func:`remove_stale_temporaries`), never a live writer's. The temporaries
a process holds open are listed in :data:`LIVE_TEMPORARIES`, so a forced exit (a second Ctrl-C
in a phase that cannot stop) can remove them first (:func:`remove_live_temporaries`).
"""

from __future__ import annotations

import errno
import json
import math
import os
import re
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

_TEMP_RE = re.compile(r"^\..*\.pid(\d+)\.[^.]+\.tmp$")
_FULL = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG}
LIVE_TEMPORARIES: set[Path] = set()


class WriteError(OSError):
    """A file could not be written whole (disk full, I/O error); nothing was published."""

    def __init__(self, path: Path, reason: str) -> None:
        super().__init__(f"{reason} writing {path}")
        self.path = path


def write_error(path: Path, exc: BaseException | None = None) -> WriteError:
    """The WriteError for a failed write of path: 'disk full' when the errno (or, without one, the
    folder's free space) says so, else 'I/O error' (with the errno's text when it is another one)."""
    code = getattr(exc, "errno", None)
    if code in _FULL:
        return WriteError(path, "disk full")
    if code is None:
        try:
            st = os.statvfs(path.parent)
            full = st.f_bavail * st.f_frsize < 2**16 or (st.f_files > 0 and st.f_favail == 0)
        except OSError:
            full = False
        return WriteError(path, "disk full" if full else "I/O error")
    return WriteError(path, "I/O error" if code == errno.EIO else f"{os.strerror(code).lower()} (errno {code})")


def is_write_failure(exc: BaseException) -> bool:
    """An OSError that means the disk refused the bytes (not a missing folder or a permission)."""
    return isinstance(exc, OSError) and exc.errno in (*_FULL, errno.EIO)


def _default(obj: Any) -> Any:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def temp_prefix(path: Path) -> str:
    """mkstemp prefix of a temporary for path: hidden, and naming this process."""
    return f".{path.name}.pid{os.getpid()}."


def make_temp(path: Path) -> Path:
    """An empty temporary file beside path (closed), to be renamed onto path by :func:`publish` or
    removed by :func:`discard`."""
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=temp_prefix(path), suffix=".tmp")
    except OSError as exc:
        raise write_error(path, exc) if is_write_failure(exc) else exc from None
    os.close(fd)
    LIVE_TEMPORARIES.add(Path(tmp))
    return Path(tmp)


def discard(tmp: Path) -> None:
    """Remove a temporary (if it is still there)."""
    LIVE_TEMPORARIES.discard(tmp)
    try:
        tmp.unlink(missing_ok=True)
    except OSError:
        pass  # its folder went away, or it is no longer ours to remove


def remove_live_temporaries() -> None:
    """Remove every temporary this process still holds (before a forced exit)."""
    for tmp in list(LIVE_TEMPORARIES):
        discard(tmp)


def fsync_dir(folder: Path) -> None:
    """fsync a folder, so a rename in it is on disk (file systems that cannot are let be)."""
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError as exc:
        if exc.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EBADF):
            raise
    finally:
        os.close(fd)


def publish(tmp: Path, path: Path, size: int | None = None, check: Callable[[Path], bool] | None = None) -> None:
    """Make tmp (written by anyone) path: fsync it, check its size (size None: any) and, if given,
    check(tmp); give it the usual file mode (mkstemp makes 0600), rename it onto path, fsync the
    folder. A failure removes tmp and raises WriteError (or the OSError that is not a write failure)."""
    try:
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
            written = os.fstat(fd).st_size
        finally:
            os.close(fd)
        if (size is not None and written != size) or (check is not None and not check(tmp)):
            raise write_error(path)  # while tmp still fills the disk, if that is what cut it short
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
        LIVE_TEMPORARIES.discard(tmp)
        fsync_dir(path.parent)
    except OSError as exc:
        discard(tmp)
        if isinstance(exc, WriteError) or not is_write_failure(exc):
            raise
        raise write_error(path, exc) from None
    except BaseException:
        discard(tmp)
        raise


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        n = os.write(fd, view)
        if n <= 0:  # no progress and no errno: treat as a full disk rather than loop
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        view = view[n:]


def write_atomic(path: str | Path, data: bytes) -> None:
    """Write data to path atomically (see the module docstring); WriteError if the disk refuses it."""
    path = Path(path)
    tmp = make_temp(path)
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_TRUNC)
        try:
            _write_all(fd, data)
        finally:
            os.close(fd)
    except OSError as exc:
        discard(tmp)
        raise write_error(path, exc) if is_write_failure(exc) else exc from None
    except BaseException:
        discard(tmp)
        raise
    publish(tmp, path, size=len(data))


def _finite_or_none(obj: Any) -> Any:
    """JSON has no NaN or inf: an undefined number is written as null."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite_or_none(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _finite_or_none(obj.tolist())
    if isinstance(obj, np.generic):
        return _finite_or_none(obj.item())
    return obj


def write_json_atomic(path: str | Path, obj: Any) -> None:
    write_atomic(path, (json.dumps(_finite_or_none(obj), indent=2, default=_default, allow_nan=False) + "\n").encode())


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    except (OverflowError, ValueError):
        return False
    return True


def remove_stale_temporaries(folder: str | Path) -> list[Path]:
    """Remove the temporaries in folder whose writer process is gone; returns what was removed."""
    removed = []
    for entry in os.scandir(folder):
        match = _TEMP_RE.match(entry.name)
        if match and entry.is_file(follow_symlinks=False) and not _alive(int(match.group(1))):
            Path(entry.path).unlink(missing_ok=True)
            removed.append(Path(entry.path))
    return removed


def ensure_writable_dir(path: str | Path) -> Path:
    """Create the directory, prove we can write there and clear dead writers' temporaries, before
    any simulation starts."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
        write_atomic(path / ".omnitwin-probe", b"")
        (path / ".omnitwin-probe").unlink()
        remove_stale_temporaries(path)
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise NotADirectoryError(f"{path}: output directory is not writable ({reason})") from None
    return path
