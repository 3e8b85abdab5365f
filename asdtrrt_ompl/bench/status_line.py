"""A progress line on stderr: runs done, elapsed, estimated time left, the last run."""

from __future__ import annotations

import sys
import threading
import time

_STATUS = {4: "timeout", 5: "approximate", 6: "exact", 7: "crash"}


def _clock(seconds: float) -> str:
    seconds = int(round(max(seconds, 0.0)))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


#: Runs finished after the start-up before their rate is trusted for an estimate.
MEASURED_GAPS = 3


class StatusLine:
    """Counts finished runs; redraws one line on a terminal, prints lines (≤ 1 per 5 s)
    otherwise, so CI logs stay short.

    Time left: from the rate at which runs finish, measured from the moment every one of
    the ``parallel`` runs going at once has finished a first run (the start-up before it
    -- worker processes, the problem, OMPL's first estimates -- would make the first runs
    look ten times longer than the rest), once :data:`MEASURED_GAPS` more have.  Until then,
    the time budget (``budget_s``: the sum of the runs' time limits, ``parallel`` runs at
    once), marked ``(time limits)``, or ``?`` without one.  The budget does not cap the
    measured rate: it bounds the solves, not the set-up and checks around each (about a
    second per batch on the carried problem, ``docs/ompl-2.0.1-notes.md``), so with short
    limits the measured rate is the truer one.  Thread-safe: the shards of a campaign
    report from their own threads.
    """

    def __init__(self, total: int, enabled: bool = True, stream=None, *,
                 budget_s: float | None = None, parallel: int = 1, clock=time.monotonic):
        self.total = max(int(total), 0)
        self.done = 0
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.budget_s = None if budget_s is None else max(float(budget_s), 0.0)
        self.parallel = max(int(parallel), 1)
        self._clock = clock
        self.started = clock()
        self._measured_from: float | None = None
        self._last_print = 0.0
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._lock = threading.Lock()

    def left(self) -> tuple[float, bool] | None:
        """(seconds left, measured) -- measured False for the time budget's share of the
        remaining runs -- or None when there is neither a measurement nor a budget."""
        remaining = self.total - self.done
        gaps = self.done - self.parallel
        if self._measured_from is not None and gaps >= MEASURED_GAPS:
            return (self._clock() - self._measured_from) / gaps * remaining, True
        if self.budget_s is None or not self.total:
            return None
        return self.budget_s * remaining / self.total / self.parallel, False

    def line(self, event=None) -> str:
        elapsed = self._clock() - self.started
        pct = 100.0 * self.done / self.total if self.total else 100.0
        left = self.left()
        if left is None:
            shown = "~?"
        elif left[1]:
            shown = f"~{_clock(left[0])}"
        else:
            shown = f"~{_clock(left[0])} (time limits)"
        text = (f"[{self.done}/{self.total} runs {pct:3.0f}%] elapsed {_clock(elapsed)}, "
                f"left {shown}")
        if event is not None:
            status = _STATUS.get(event.status, str(event.status))
            text += (f" | {event.experiment} {event.planner} run {event.run}: {status} "
                     f"{event.time:.2f} s")
        return text

    def update(self, event) -> None:
        with self._lock:
            self._update(event)

    def _update(self, event) -> None:
        self.done += 1
        now = self._clock()
        if self.done == min(self.parallel, self.total):     # the start-up is behind
            self._measured_from = now
        if not self.enabled:
            return
        if self._tty:
            self.stream.write("\r\x1b[K" + self.line(event))
            self.stream.flush()
        elif now - self._last_print >= 5.0 or self.done == self.total:
            self.stream.write(self.line(event) + "\n")
            self.stream.flush()
            self._last_print = now

    def close(self) -> None:
        if self.enabled and self._tty:
            self.stream.write("\n")
            self.stream.flush()
