"""Every error this package raises on purpose, under one base class.

A command-line front end catches :class:`AsdtrrtError` and prints its message, which is
always one line naming what was wrong (the file and field for bad input).  Each class also
derives from the built-in exception a Python caller would expect (``ValueError`` for bad
input, ``RuntimeError`` for a job that could not be done), so ``except ValueError`` keeps
working.
"""

from __future__ import annotations


class AsdtrrtError(Exception):
    """Base of every error of this package; the message is one line for the user."""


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
