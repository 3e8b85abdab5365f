"""Every error this package raises on purpose, under one base class.

A command-line front end catches :class:`AsdtrrtError` and prints its message, which is
always one line naming what was wrong (the file and field for bad input).  Each class also
derives from the built-in exception a Python caller would expect (``ValueError`` for bad
input, ``RuntimeError`` for a job that could not be done), so ``except ValueError`` keeps
working.

A message quotes a user's text (a name, a value read from a file) through :func:`quoted`,
which cuts it to :data:`QUOTED_CHARS` characters; and whatever a message was built from, the
base class keeps it one line of at most :data:`MAX_MESSAGE_CHARS` characters (line breaks
and other control characters escaped, an overlong middle cut out), so a hostile file can
never make the one line a megabyte or several lines.
"""

from __future__ import annotations

#: Longest excerpt of a user's text that a message quotes [characters].
QUOTED_CHARS = 60
#: Longest message of any :class:`AsdtrrtError` [characters].
MAX_MESSAGE_CHARS = 1000
#: Characters kept from the start of an overlong message (the file and the field); the
#: rest of the allowance goes to its end (what was wrong).
_HEAD_CHARS = 600

#: What stands for the part cut out of an overlong message.
_CUT = " [...] "


def quoted(text: object, limit: int = QUOTED_CHARS) -> str:
    """``repr`` of a user's text, cut to ``limit`` characters with an ellipsis.

    Control characters come out escaped (``repr`` escapes them), so the result is one line;
    an excerpt tells how long the whole text was.  Any other value is quoted by its ``str``.
    The work is bounded by ``limit``, not by the length of the text.
    """
    if not isinstance(text, str):
        text = str(text)
    if len(text) <= limit:
        return repr(text)
    return f"{repr(text[:limit])}... ({len(text)} characters)"


def did_you_mean(name: str, known) -> str:
    """`` (did you mean X?)`` for the name of ``known`` closest to a mistyped ``name``
    (:func:`difflib.get_close_matches`), or ``""`` when none is close."""
    import difflib

    close = difflib.get_close_matches(name, list(known), n=1)
    return f" (did you mean {close[0]}?)" if close else ""


def one_line_message(text: str) -> str:
    """``text`` as one line of at most :data:`MAX_MESSAGE_CHARS` characters: control
    characters and line separators escaped, an overlong middle replaced by ``[...]``."""
    if len(text) > 4 * MAX_MESSAGE_CHARS:        # bounded work: only the ends are kept
        text = text[:MAX_MESSAGE_CHARS] + _CUT + text[-MAX_MESSAGE_CHARS:]
    escaped = "".join(map(_escaped, text))
    if len(escaped) <= MAX_MESSAGE_CHARS:
        return escaped
    keep_tail = MAX_MESSAGE_CHARS - _HEAD_CHARS - len(_CUT)
    return escaped[:_HEAD_CHARS] + _CUT + escaped[-keep_tail:]


def _escaped(ch: str) -> str:
    """A character as it may stand in a one-line message (``repr``'s escape if it would
    break the line or cannot be written: C0 and C1 controls, DEL, line and paragraph
    separators, lone surrogates)."""
    if ch < " " or "\x7f" <= ch <= "\x9f" or ch in "\u2028\u2029" or "\ud800" <= ch <= "\udfff":
        return repr(ch)[1:-1]
    return ch


class AsdtrrtError(Exception):
    """Base of every error of this package; the message is one line for the user, of at
    most :data:`MAX_MESSAGE_CHARS` characters (:func:`one_line_message`)."""

    def __init__(self, *args):
        if len(args) == 1 and isinstance(args[0], str):
            args = (one_line_message(args[0]),)
        super().__init__(*args)


class ProblemError(AsdtrrtError, ValueError):
    """A problem or planner file is invalid; the message names the file and the field."""


class PlannerError(AsdtrrtError, ValueError):
    """A planner cannot be made as asked."""


class UnknownPlannerError(PlannerError):
    """No planner of that name is known."""


class PlannerParamError(PlannerError):
    """A parameter is unknown to the planner or has a bad value."""


class PlannerUnavailableError(PlannerError):
    """The planner's name is known but its code cannot be loaded."""


class CarryMapError(AsdtrrtError, ValueError):
    """A state of a carried motion has no wrist solution (raised inside path checks)."""


class RetimingError(AsdtrrtError, RuntimeError):
    """Retiming failed: TOPP-RA found no parametrisation, or the repair bound was reached."""


class SegmentError(AsdtrrtError, RuntimeError):
    """A segment of the task could not be planned; the message names it."""

    def __init__(self, segment: str, message: str):
        super().__init__(f"segment {segment}: {message}")
        self.segment = segment


class KeyPoseError(SegmentError):
    """A key pose of the task has no configuration that can be used (unreachable, in
    collision, or closer to an obstacle than the safety section allows)."""

    def __init__(self, file: str, pose: str, message: str):
        AsdtrrtError.__init__(self, f"{file}: key pose {pose}: {message}")
        self.segment = f"key pose {pose}"
        self.pose = pose


class CommandError(AsdtrrtError, RuntimeError):
    """A command could not do its job."""


class UsageError(AsdtrrtError):
    """A bad command line (flags that cannot work together, an unusable --out, ...)."""


__all__ = ["MAX_MESSAGE_CHARS", "QUOTED_CHARS", "AsdtrrtError", "CarryMapError",
           "CommandError", "KeyPoseError", "PlannerError", "PlannerParamError",
           "PlannerUnavailableError", "ProblemError", "RetimingError", "SegmentError",
           "UnknownPlannerError", "UsageError", "one_line_message", "quoted"]
