"""One writer per output folder: an advisory lock (flock) on a hidden file in the folder.

The lock is the kernel's, so it is released when its holder exits however it exits (kill -9
included): a stale lock file never blocks the next command. A second command that wants the
same folder fails at once with :class:`FolderBusyError` (the CLI prints one line, exit 2).
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
from collections.abc import Iterator
from pathlib import Path

from omnitwin.io.paths import output_path

LOCK_NAME = ".omnitwin.lock"


class FolderBusyError(FileExistsError):
    """Another live process holds the folder's lock."""


@contextlib.contextmanager
def folder_lock(folder: str | Path, command: str) -> Iterator[Path]:
    """Hold folder's lock for the block; FolderBusyError (naming the holder's pid) if it is held."""
    path = output_path(folder, LOCK_NAME)
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            raise FolderBusyError(f"{folder}: another {command} is writing into this folder (pid {holder}); wait for it or choose another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield Path(folder)
    finally:
        os.close(fd)  # closing the descriptor releases the lock
