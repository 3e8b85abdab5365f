"""Ctrl-C and SIGTERM during a command: one line, the command's own cleanup, exit 128 + N.

:func:`stop_on_signals` makes SIGINT and SIGTERM raise :class:`Stopped` in the main thread
(a ``KeyboardInterrupt``, so every ``finally`` and ``except BaseException`` cleanup of the
commands runs: staging directories go, a directory this run created goes, locks are given
up); further signals are ignored while that cleanup runs.  :mod:`asdtrrt_ompl.cli.main`
prints the one line.  ``bench`` installs its own handlers (stop after the runs in progress)
inside this.
"""

from __future__ import annotations

import contextlib
import signal
import threading

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Stopped(KeyboardInterrupt):
    """A command stopped by signal ``signum``; ``note`` says what it left (set by the
    command on its way out)."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum
        self.note = ""

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name

    @property
    def exit_status(self) -> int:
        return 128 + self.signum


@contextlib.contextmanager
def stop_on_signals():
    """SIGINT and SIGTERM raise :class:`Stopped` inside the block (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handle(signum, frame):
        for sig in SIGNALS:
            signal.signal(sig, signal.SIG_IGN)  # the cleanup must not be cut short
        raise Stopped(signum)

    previous = {sig: signal.signal(sig, handle) for sig in SIGNALS}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


__all__ = ["SIGNALS", "Stopped", "stop_on_signals"]
