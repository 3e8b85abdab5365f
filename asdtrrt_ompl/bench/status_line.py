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


class StatusLine:
    """Counts finished runs; redraws one line on a terminal, prints lines (≤ 1 per 5 s)
    otherwise, so CI logs stay short.

    The estimate assumes the remaining runs take as long on average as the finished ones.
    Thread-safe: the shards of a campaign report from their own threads.
    """

    def __init__(self, total: int, enabled: bool = True, stream=None):
        self.total = max(int(total), 0)
        self.done = 0
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.started = time.monotonic()
        self._last_print = 0.0
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._lock = threading.Lock()

    def line(self, event=None) -> str:
        elapsed = time.monotonic() - self.started
        left = elapsed / self.done * (self.total - self.done) if self.done else float("nan")
        pct = 100.0 * self.done / self.total if self.total else 100.0
        text = (f"[{self.done}/{self.total} runs {pct:3.0f}%] elapsed {_clock(elapsed)}, "
                f"left ~{_clock(left) if left == left else '?'}")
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
        if not self.enabled:
            return
        now = time.monotonic()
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
