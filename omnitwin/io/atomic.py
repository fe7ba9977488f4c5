"""Output files: written atomically so a failed or interrupted run never leaves half a file.

A temporary file carries its writer's process id in its name (``.NAME.pid<PID>.<random>.tmp``):
kill -9 cannot be caught, so the next command writing into that folder removes the temporaries
whose writer is gone (:func:`remove_stale_temporaries`), never a live writer's.
"""

from __future__ import annotations

import json
import math
import os
import re
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

_TEMP_RE = re.compile(r"^\..*\.pid(\d+)\.[^.]+\.tmp$")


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
    """An empty temporary file beside path (closed), to be renamed onto path."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=temp_prefix(path), suffix=".tmp")
    os.close(fd)
    return Path(tmp)


def publish(tmp: Path, path: Path) -> None:
    """Give tmp the usual file mode (mkstemp makes 0600) and rename it onto path."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, path)


def write_atomic(path: str | Path, data: bytes) -> None:
    path = Path(path)
    tmp = make_temp(path)
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        publish(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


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
