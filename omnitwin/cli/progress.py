"""A one-line progress bar on stderr, shown only when stderr is a terminal."""

from __future__ import annotations

import sys
import time


class Progress:
    def __init__(self, label: str) -> None:
        self.label = label
        self.enabled = sys.stderr.isatty()
        self._last = 0.0

    def __call__(self, t: float, total: float) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._last < 0.2 and t < total:
            return
        self._last = now
        frac = min(1.0, t / total)
        bar = "#" * int(30 * frac)
        print(f"\r{self.label} [{bar:<30}] {t:6.2f}/{total:.2f} s", end="", file=sys.stderr, flush=True)
        if frac >= 1.0:
            print(file=sys.stderr)
