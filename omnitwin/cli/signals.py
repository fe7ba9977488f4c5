"""Ctrl-C and SIGTERM stop a command within a second, in every phase; the old handlers come back after.

A run loop polls :attr:`StopOnSignal.requested` once per control step. A signal that arrives
while the loop is polling (a poll less than POLL_WINDOW_S ago) ends the run at the next control
step, so its partial metrics and recording are written; further signals in the GRACE_S after it
leave that stop alone (a double Ctrl-C still gets the files). A signal in any other phase (the
model build, the clearance pass, metric assembly, a sweep, Ray's start), and a signal once a
graceful stop has had its GRACE_S, raises KeyboardInterrupt at once: the CLI prints one line and
exits 130, and every temporary file is removed by the writer it belonged to (omnitwin/io/atomic.py).

What no handler can stop is one C call that holds the GIL (Python runs a handler only between
bytecodes): such calls must stay short, which is why the work before a run is capped
(scenario/keys.py, the CLI's flags).
"""

from __future__ import annotations

import math
import signal
import threading
import time

POLL_WINDOW_S = 0.5
GRACE_S = 1.0


class StopOnSignal:
    signalled = False  # a SIGINT or SIGTERM reached any instance's handler since the CLI's main() began

    def __init__(self) -> None:
        self._requested = False
        self._last_poll = -math.inf
        self._first_signal = math.inf

    @property
    def requested(self) -> bool:
        """Whether a stop was asked for; reading it is a poll (the caller stops when it is True)."""
        self._last_poll = time.monotonic()
        return self._requested

    def __enter__(self) -> StopOnSignal:
        def handler(signum, frame):
            StopOnSignal.signalled = True
            now = time.monotonic()
            if self._requested:  # a graceful stop is under way: cut it only once it had its grace
                if now - self._first_signal > GRACE_S:
                    raise KeyboardInterrupt
                return
            self._requested, self._first_signal = True, now
            if now - self._last_poll > POLL_WINDOW_S:  # nobody polls: this phase stops here
                raise KeyboardInterrupt

        main = threading.current_thread() is threading.main_thread()  # only the main thread may set handlers
        self._old = {sig: signal.signal(sig, handler) for sig in (signal.SIGTERM, signal.SIGINT)} if main else {}
        return self

    def __exit__(self, *exc) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)
