"""Is an OMPL benchmark log whole?  A walk over its structure before OMPL's reader sees it.

OMPL's log reader (``ompl.tools.readBenchmarkLog``) trusts its input: a log cut short (a
full disk, a copy interrupted, a file truncated by hand) ends in an ``IndexError`` or a
``ValueError`` deep inside it, or worse, in a half run stored as if it were whole.  The
benchmark writes every log whole (:func:`asdtrrt_ompl.bench.logfile.write_log` renames a
finished file into place), so a log that is not whole is damaged; :func:`check_log` says
so in one line naming the file, before anything is read from it.

The walk follows the reader: the header up to ``N planners``, then per planner its name,
``K common properties`` and K lines, ``P properties for each run`` and P lines, ``R runs``
and R lines of exactly P values (each followed by ``"; "``), then either ``.`` or a
progress section (``Q progress properties for each run``, Q lines, ``S runs``, S lines,
``.``).  Nothing may follow the last planner's ``.``.  A multi-line value of the header
(``<<<|`` … ``|>>>``) must end: OMPL's reader loops for ever at a log's end inside one.
"""

from __future__ import annotations

import re
from pathlib import Path

from asdtrrt_ompl.errors import CommandError

#: Largest log the check reads whole [bytes]; a campaign's logs are far smaller.
MAX_LOG_BYTES = 1 << 30

_COUNT = re.compile(r"(\d+) (.+)")


class _Lines:
    """The log's lines with the walk's position, and the one-line reason it fails."""

    def __init__(self, text: str):
        self.lines = text.split("\n")[:-1]  # the text ends with "\n" (checked first)
        self.at = 0

    def next(self, what: str) -> str:
        if self.at >= len(self.lines):
            raise _Damaged(f"ends before {what}")
        line = self.lines[self.at]
        self.at += 1
        return line

    def count(self, what: str) -> int:
        line = self.next(what)
        match = _COUNT.fullmatch(line.strip())
        if match is None or match.group(2) != what:
            raise _Damaged(f"expected '<n> {what}' at line {self.at}, got {line[:60]!r}")
        return int(match.group(1))


class _Damaged(Exception):
    pass


def _walk(log: _Lines) -> None:
    while True:  # the header, up to the planner count
        line = log.next("the planner count")
        if line.startswith("<<<|"):  # a multi-line value: OMPL's reader loops at its end
            while not log.next("the end of a multi-line value ('|>>>')").startswith("|>>>"):
                pass
            continue
        match = _COUNT.fullmatch(line.strip())
        if match is not None and match.group(2) == "planners":
            planners = int(match.group(1))
            break
    for _ in range(planners):
        log.next("a planner's name")
        for _ in range(log.count("common properties")):
            log.next("a common property")
        properties = log.count("properties for each run")
        for _ in range(properties):
            log.next("a run property's name")
        for _ in range(log.count("runs")):
            line = log.next("a run")
            if not line.endswith("; ") and not (properties == 0 and line == ""):
                raise _Damaged(f"run line {log.at} is cut short")
            if len(line.split("; ")) - 1 != properties:
                raise _Damaged(f"run line {log.at} has {len(line.split('; ')) - 1} values, "
                               f"not {properties}")
        line = log.next("a planner's end ('.')")
        if line.strip() == ".":
            continue
        log.at -= 1
        for _ in range(log.count("progress properties for each run")):
            log.next("a progress property's name")
        for _ in range(log.count("runs")):
            log.next("a run's progress")
        if log.next("a planner's end ('.')").strip() != ".":
            raise _Damaged(f"expected '.' at line {log.at}")
    if log.at != len(log.lines):
        raise _Damaged(f"{len(log.lines) - log.at} lines after the last planner")


def log_damage(path: str | Path) -> str | None:
    """Why the OMPL log at ``path`` is not whole (a few words), or None when it is."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_LOG_BYTES:
            return f"{size} bytes, more than the {MAX_LOG_BYTES} a log may have"
        data = path.read_bytes()
    except OSError as exc:
        return f"unreadable ({exc.strerror or type(exc).__name__})"
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        return f"not UTF-8 text (byte {exc.start})"
    if not text:
        return "empty"
    if not text.endswith("\n"):
        return "cut short (its last line has no end)"
    try:
        _walk(_Lines(text))
    except _Damaged as exc:
        return str(exc)
    return None


def check_log(path: str | Path) -> None:
    """Refuse a damaged log in one line naming it.

    Raises
    ------
    CommandError
        ``<path>: damaged OMPL log (<why>); restore it or move it away``.
    """
    why = log_damage(path)
    if why is not None:
        raise CommandError(f"{path}: damaged OMPL log ({why}); restore it or move it away")


__all__ = ["MAX_LOG_BYTES", "check_log", "log_damage"]
