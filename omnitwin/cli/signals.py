"""Ctrl-C and SIGTERM end a run at the next control step; the old handlers come back after."""

from __future__ import annotations

import signal


class StopOnSignal:
    def __init__(self) -> None:
        self.requested = False

    def __enter__(self) -> StopOnSignal:
        def handler(signum, frame):
            self.requested = True

        self._old = {sig: signal.signal(sig, handler) for sig in (signal.SIGTERM, signal.SIGINT)}
        return self

    def __exit__(self, *exc) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)
