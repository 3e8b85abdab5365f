"""Count a Python motion validator's checks during a benchmark run.

OMPL's own motion counters stay at zero for a Python validator, so its ``valid segment
fraction`` would read 0: :class:`CountingMotionValidator` counts ``checkMotion`` calls and
valid answers while :attr:`~CountingMotionValidator.armed`, from the run's pre-run event to
its post-run event.  That span holds the planner's solve and OMPL's own checks of the
returned path (``correct solution`` and ``correct solution strict``: two passes over its
motions, run before the post-run event), so the counts include those two passes.
"""

from __future__ import annotations

from collections.abc import Callable

import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.planners.motion_checks import validator_hook


class CountingMotionValidator(ob.MotionValidator):
    """A Python motion validator's checks, counted while :attr:`armed`.

    Everything else (``exact``, ``cheap_check``, ``full_check``, ...) is the wrapped
    validator's; ``check_values`` (the array form our planners call instead of
    ``si.checkMotion``) is counted like ``checkMotion``.
    """

    def __init__(self, si: ob.SpaceInformation, inner: ob.MotionValidator):
        super().__init__(si)
        self._inner = inner
        self.calls = 0
        self.valid = 0
        self.armed = False
        #: Called after every check and cheap check (the progress recorder's ``tick``).
        self.on_check: Callable[[], None] = lambda: None
        direct = getattr(inner, "check_values", None)
        if callable(direct):
            def check_values(a, b):
                return self._count(direct(a, b))
            self.check_values = check_values
        cheap = validator_hook(inner, "cheap_check")
        if callable(cheap):
            def cheap_check(a, b):
                ok = cheap(a, b)
                self.on_check()
                return ok
            self.cheap_check = cheap_check

    def __getattr__(self, name):
        if name.startswith("__") or name == "_inner":
            raise AttributeError(name)
        return getattr(self._inner, name)

    def _count(self, ok) -> bool:
        ok = bool(ok)
        if self.armed:
            self.calls += 1
            self.valid += ok
        self.on_check()
        return ok

    def checkMotion(self, s1, s2) -> bool:  # noqa: N802 - OMPL's name
        return self._count(self._inner.checkMotion(s1, s2))

    def reset(self) -> None:
        self.calls = self.valid = 0
        self.armed = False
        self.on_check = lambda: None


def install_counter(ss: og.SimpleSetup) -> CountingMotionValidator | None:
    """Wrap ``ss``'s motion validator in a counter if it is a Python one (a C++ validator
    keeps OMPL's own counters, which are right)."""
    si = ss.getSpaceInformation()
    mv = si.getMotionValidator()
    if mv is None or (type(mv).__module__ or "").startswith("ompl"):
        return None
    counter = CountingMotionValidator(si, mv)
    si.setMotionValidator(counter)
    si._asdtrrt_counter = (counter, mv)  # both must outlive the setup
    return counter


__all__ = ["CountingMotionValidator", "install_counter"]
