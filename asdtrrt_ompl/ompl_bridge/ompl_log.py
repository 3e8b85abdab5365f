"""OMPL's own log messages as lines of ours: ``OMPL warning: RRTConnect: ...``.

OMPL writes each message through its output handler; the default one prints it to the
process's stdout or stderr as ``Error:   <text>`` followed by a second line naming OMPL's
source file (``at line 219 in /project/src/ompl/...``), which tells a user nothing.  The
Python bindings (ompl 2.0.1) cannot subclass ``ompl.util.OutputHandler`` (it has no
constructor), so :func:`routed_ompl_log` hands OMPL an ``OutputHandlerFile`` writing into
a temporary file of ours (unlinked at once: nothing is left behind) and a thread of ours
reads that file as OMPL flushes each message, printing one line per message line in our
format, with its level (``OMPL error: ...``), without the source location.  OMPL's own
level still filters what it writes (``ou.setLogLevel``: warnings by default, Info lines
with ``--verbose``).

A file, not a pipe: OMPL logs from inside a solve, possibly without giving Python's
interpreter lock back for a long time, and a full pipe would block it there for ever; a
file never blocks.  The handler object lives as long as the process (OMPL keeps a pointer
to the previous handler, which must never dangle).
"""

from __future__ import annotations

import os
import re
import sys
import tempfile
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager

#: OMPL's level prefixes (``LogLevelString`` of ompl/util/src/Console.cpp) -> our words.
LEVELS = {"Debug": "debug", "Info": "info", "Warning": "warning", "Error": "error"}
_START = re.compile(r"^(Debug|Info|Warning|Error):\s*(.*)$")
#: The second line OMPL writes after a warning or an error: where in its sources.
_SOURCE = re.compile(r"^\s+at line \d+ in \S")
#: How often the reader looks for new messages [s].
POLL_S = 0.05


def ompl_line(line: str, level: str) -> str | None:
    """One line of OMPL's log file as our line (``OMPL <level>: <text>``); None for a line
    that says nothing to a user (OMPL's source location, an empty line).  A line with
    OMPL's level prefix carries its own level; any other is a further line of a message at
    ``level``, the level of the last prefixed line (which the caller keeps)."""
    start = _START.match(line)
    if start:
        level, text = LEVELS[start.group(1)], start.group(2).strip()
    elif _SOURCE.match(line) or not line.strip():
        return None
    else:                                   # a message of several lines: its next line
        text = line.strip()
    return f"OMPL {level}: {text}" if text else None


def _stderr(line: str) -> None:
    sys.stderr.write(line + "\n")
    sys.stderr.flush()


class _Router:
    """The process's one OMPL handler and the file it writes (see the module docstring)."""

    def __init__(self) -> None:
        import ompl.util as ou

        fd, path = tempfile.mkstemp(prefix="asdtrrt-ompl-log-", suffix=".txt")
        try:
            self.handler = ou.OutputHandlerFile(path)
        finally:
            os.unlink(path)                 # OMPL and we keep it open; no name is left
        self.reader = os.fdopen(fd, "r", encoding="utf-8", errors="replace", newline="\n")
        self.pending = ""
        self.level = "info"
        self.lock = threading.Lock()

    def drain(self, say: Callable[[str], None]) -> None:
        """Print every complete line OMPL has written since the last call."""
        with self.lock:
            self.pending += self.reader.read()
            *lines, self.pending = self.pending.split("\n")
            for line in lines:
                start = _START.match(line)
                if start:
                    self.level = LEVELS[start.group(1)]
                out = ompl_line(line, self.level)
                if out is not None:
                    say(out)

    def finish(self, say: Callable[[str], None]) -> None:
        """:meth:`drain`, and the last line even without its line break."""
        self.drain(say)
        with self.lock:
            rest, self.pending = self.pending, ""
        if rest:
            out = ompl_line(rest, self.level)
            if out is not None:
                say(out)


_router: _Router | None = None


@contextmanager
def routed_ompl_log(say: Callable[[str], None] | None = None) -> Iterator[None]:
    """Inside the block, every OMPL message reaches ``say`` (default: stderr) as lines of
    ours (:func:`ompl_line`), within :data:`POLL_S` of being written and all of them by the
    block's end; OMPL's previous handler is back afterwards."""
    import ompl.util as ou

    global _router
    if _router is None:
        _router = _Router()
    router, say = _router, say or _stderr
    router.drain(lambda line: None)         # what a stale use left is not this block's
    previous = ou.getOutputHandler()
    ou.useOutputHandler(router.handler)
    done = threading.Event()

    def poll() -> None:
        while not done.wait(POLL_S):
            router.drain(say)

    thread = threading.Thread(target=poll, name="ompl-log", daemon=True)
    thread.start()
    try:
        yield
    finally:
        if previous is not None:
            ou.useOutputHandler(previous)
        else:
            ou.noOutputHandler()
        done.set()
        thread.join()
        router.finish(say)


__all__ = ["LEVELS", "POLL_S", "ompl_line", "routed_ompl_log"]
