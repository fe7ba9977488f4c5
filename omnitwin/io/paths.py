"""Every output path of every command goes through :func:`output_path`: resolved, then checked to
lie inside the output folder. Scenario names are validated by the loader too; this is the second
wall, so a name that slipped through can never write outside ``--out``."""

from __future__ import annotations

import os
from pathlib import Path

NAME_MAX_BYTES = 255  # one path component on Linux, macOS and Windows file systems


class OutputPathError(ValueError):
    """An output file name that would leave the output folder or cannot be a file name."""


def _check_part(part: str) -> None:
    if not part or part in (".", ".."):
        raise OutputPathError(f"output file name {part!r} is empty or a directory reference")
    if "\0" in part or "/" in part or os.sep in part or (os.altsep and os.altsep in part):
        raise OutputPathError(f"output file name {part!r} must be one path component (no separator, no NUL)")
    if len(part.encode("utf-8", "surrogatepass")) > NAME_MAX_BYTES:
        raise OutputPathError(f"output file name {part[:40]!r}... is longer than {NAME_MAX_BYTES} bytes")


def output_path(out_dir: str | Path, *parts: str) -> Path:
    """out_dir / parts[0] / ..., resolved; raises OutputPathError unless it lies inside out_dir."""
    for part in parts:
        _check_part(part)
    root = Path(out_dir).resolve()
    path = root.joinpath(*parts).resolve()
    if path == root or not path.is_relative_to(root):
        raise OutputPathError(f"output path {path} is not inside the output folder {root}")
    return path
