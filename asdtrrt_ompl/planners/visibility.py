"""Motion visibility: whether a straight motion is free, each motion checked once.

A planner that cuts corners asks the same question many times: is the straight motion
``a -> b`` free?  This module answers it for one solve (or one :func:`shorten
<asdtrrt_ompl.planners.corner_cutting.shorten>` call):

* :class:`MotionMemo` remembers every answer, in both directions, so no motion is checked
  twice (the corner cutting shares the search's memo);
* :class:`LazyMotionMemo` answers with the validator's cheap ``precheck`` and keeps the full
  check (``si.checkMotion``) for the motions of the returned path (lazy certification);
* :class:`FineMemo` and :func:`fine_check` hold the shortcuts a planner creates to a
  stricter test than a sampling validator's, so they do not slip between its samples past
  an obstacle's corner, and :func:`sampling_margin` says how far cuts back off for it;
* :func:`motion_visibility` wires these for a space once: the eager or lazy memo, the
  margin and the fine check.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import ompl.base as ob

from asdtrrt_ompl.ompl_bridge.convert import motion_checker, set_state

#: Most motions a memo remembers (then it starts afresh).
SEEN_LIMIT = 200_000


class MotionMemo:
    """A motion check remembered in both directions, keyed on the exact end points.

    Parameters
    ----------
    check : callable
        ``check(a, b) -> bool`` for two 1-D arrays (for example ``si.checkMotion``).
    limit : int
        Most motions kept (then the memory starts afresh).

    Attributes
    ----------
    calls : int
        How many times ``check`` was really called.
    """

    def __init__(self, check: Callable[[np.ndarray, np.ndarray], bool], limit: int = SEEN_LIMIT):
        self._check = check
        self._limit = int(limit)
        self._seen: dict[bytes, bool] = {}
        self.calls = 0

    def remember(self, a: np.ndarray, b: np.ndarray, valid: bool = True) -> None:
        """Record the answer for ``a -> b`` without checking (e.g. a tree edge)."""
        self._seen[a.tobytes() + b.tobytes()] = bool(valid)

    def __call__(self, a: np.ndarray, b: np.ndarray) -> bool:
        ab = a.tobytes() + b.tobytes()
        seen = self._seen.get(ab)
        if seen is None:
            seen = self._seen.get(b.tobytes() + a.tobytes())
        if seen is None:
            if len(self._seen) >= self._limit:
                self._seen.clear()
            self.calls += 1
            seen = self._seen[ab] = bool(self._check(a, b))
        return seen

    def known(self, a: np.ndarray, b: np.ndarray) -> bool | None:
        """The remembered answer for ``a -> b`` (either direction), or None."""
        seen = self._seen.get(a.tobytes() + b.tobytes())
        return self._seen.get(b.tobytes() + a.tobytes()) if seen is None else seen


class LazyMotionMemo(MotionMemo):
    """Visibility for a lazy planner: a cheap pre-check, backed by the full check.

    Calling it answers with the full check's result where that is known and otherwise with
    the pre-check (False: certainly invalid; True: probably valid).  :meth:`certify` runs
    the full check (remembered); a motion that fails it is remembered as blocked, so the
    search and the corner cutting never propose it again.

    Parameters
    ----------
    precheck : callable
        ``precheck(a, b) -> bool``, a necessary condition of the full check.
    full : MotionMemo
        The full check (``si.checkMotion``), remembered.
    """

    def __init__(self, precheck: Callable[[np.ndarray, np.ndarray], bool], full: MotionMemo,
                 limit: int = SEEN_LIMIT):
        super().__init__(precheck, limit)
        self.full = full

    def __call__(self, a: np.ndarray, b: np.ndarray) -> bool:
        known = self.full.known(a, b)
        return known if known is not None else super().__call__(a, b)

    def certify(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The full check of ``a -> b``; a failure is also remembered here."""
        ok = self.full(a, b)
        if not ok:
            self.remember(a, b, False)
        return ok


class FineMemo(MotionMemo):
    """Visibility of shortcuts under a sampling validator: the validator's stricter check of
    every new motion (:func:`fine_check`; it implies the ordinary one), and what the base
    memo (shared with the search) already knows of the planner's own motions."""

    def __init__(self, base: MotionMemo, fine: Callable[[np.ndarray, np.ndarray], bool]):
        def check(a: np.ndarray, b: np.ndarray) -> bool:
            known = base.known(a, b)
            return fine(a, b) if known is None else (known and fine(a, b))

        super().__init__(check)


@dataclass(frozen=True)
class MotionVisibility:
    """The motion checks of one solve or one shortening (:func:`motion_visibility`).

    Attributes
    ----------
    certified : MotionMemo
        The full check, ``si.checkMotion`` (the installed validator checks the end state
        and the motion), remembered.
    visible : MotionMemo
        What the search and the corner cutting ask: :attr:`certified` itself (eager), or a
        :class:`LazyMotionMemo` over it (lazy).
    margin : float
        How far corner cuts back off from the deepest accepted cut (:func:`sampling_margin`).
    fine : callable or None
        The stricter check of the motions a shortcut creates (:func:`fine_check`).
    """

    certified: MotionMemo
    visible: MotionMemo
    margin: float
    fine: Callable[[np.ndarray, np.ndarray], bool] | None

    @property
    def lazy(self) -> bool:
        """Whether :attr:`visible` answers with the validator's pre-check."""
        return self.visible is not self.certified


def motion_visibility(si: ob.SpaceInformation, lazy: bool = True) -> MotionVisibility:
    """The motion checks for ``si``: lazy where asked and the validator offers a ``precheck``
    (this package's validators do), eager otherwise."""
    certified = MotionMemo(motion_checker(si))
    precheck = getattr(si.getMotionValidator(), "precheck", None) if lazy else None
    visible = LazyMotionMemo(precheck, certified) if callable(precheck) else certified
    return MotionVisibility(certified, visible, sampling_margin(si), fine_check(si))


def fine_check(si: ob.SpaceInformation) -> Callable[[np.ndarray, np.ndarray], bool] | None:
    """An extra check for the motions a shortcut creates, or None when none is needed.

    A validator that judges whole motions (``exact = True``) needs none.  A sampling one is
    asked for its ``check_fine(a, b)`` if it has one (the 2-D map's: the exact segment
    test); otherwise (OMPL's discrete validator) the motion's states are tested with
    ``si.isValid`` four times as densely as the validator samples (which includes its own
    samples and the end state).  Either way the fine check implies ``checkMotion``.
    """
    validator = si.getMotionValidator()
    if getattr(validator, "exact", False):
        return None
    own = getattr(validator, "check_fine", None)
    if callable(own):
        return own
    longest = si.getStateSpace().getLongestValidSegmentLength()
    state = si.allocState()

    def check(a: np.ndarray, b: np.ndarray) -> bool:
        d = b - a
        n = 4 * max(1, math.ceil(math.sqrt(float(d @ d)) / longest))
        for k in range(1, n + 1):
            set_state(state, a + d * (k / n))
            if not si.isValid(state):
                return False
        return True

    return check


def sampling_margin(si: ob.SpaceInformation) -> float:
    """How far corner cuts back off from the deepest accepted cut, in state units.

    A validator that judges whole motions (``exact = True``, the swept certificate) leaves
    nothing to exploit: 0.  Otherwise (OMPL's discrete validator, or a Python one that
    samples) one longest valid segment, the distance between its samples.
    """
    if getattr(si.getMotionValidator(), "exact", False):
        return 0.0
    return float(si.getStateSpace().getLongestValidSegmentLength())
