"""Helpers of the signal tests: run a command, wait for a marker line, signal it.

Waiting for a line the command prints (never a fixed sleep) keeps the tests right on a
loaded machine; the timeouts are generous for the same reason.
"""

from __future__ import annotations

import os
import queue
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
#: Longest wait for a marker line or an exit [s] (a loaded 2-core machine).
PATIENCE = 240.0


class Command:
    """A command of the package in its own process, its stderr read line by line."""

    def __init__(self, argv: list[str], cwd: Path = REPO):
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        self.proc = subprocess.Popen([sys.executable, "-m", "asdtrrt_ompl", *argv], cwd=cwd,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, env=env)
        self.lines: list[str] = []
        self._queue: queue.Queue = queue.Queue()
        self._readers = [threading.Thread(target=self._read, args=(s,), daemon=True)
                         for s in (self.proc.stderr, self.proc.stdout)]
        for t in self._readers:
            t.start()

    def _read(self, stream) -> None:
        for line in stream:
            self._queue.put(line.rstrip("\n"))
        self._queue.put(None)

    def wait_for(self, pattern: str, timeout: float = PATIENCE) -> str:
        """The first line (stderr or stdout) matching ``pattern``."""
        rx = re.compile(pattern)
        end = time.monotonic() + timeout
        ended = 0
        while time.monotonic() < end:
            try:
                line = self._queue.get(timeout=0.5)
            except queue.Empty:
                continue
            if line is None:
                ended += 1
                if ended == 2:
                    break
                continue
            self.lines.append(line)
            if rx.search(line):
                return line
        self.proc.kill()
        raise AssertionError(f"no line matching {pattern!r}; got {self.lines}")

    def finish(self, timeout: float = PATIENCE) -> int:
        """Wait for the end; its exit status (every remaining line collected)."""
        code = self.proc.wait(timeout=timeout)
        for t in self._readers:
            t.join(timeout=10)
        while not self._queue.empty():
            line = self._queue.get()
            if line is not None:
                self.lines.append(line)
        return code

    def signal(self, signum: int) -> None:
        os.kill(self.proc.pid, signum)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
