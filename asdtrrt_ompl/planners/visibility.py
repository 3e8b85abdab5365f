"""Motion visibility: whether a straight motion is free, each motion checked once.

A planner that cuts corners asks the same question many times: is the straight motion
``a -> b`` free?  This module answers it for one solve (or one :func:`shorten
<asdtrrt_ompl.planners.corner_cutting.shorten>` call):

* :class:`MotionMemo` remembers every answer, in both directions, so no motion is checked
  twice (the corner cutting shares the search's memo);
* :class:`LazyMotionMemo` answers with a cheap check and keeps the full one for the motions
  of the returned path (lazy certification): the validator's ``precheck`` backed by
  ``si.checkMotion`` (the arm), or a sampling validator's ``checkMotion`` backed by
  ``checkMotion`` plus the fine check;
* with a sampling validator, returned motions are held to a stricter test than its samples,
  so shortcuts do not slip between them past an obstacle's corner: the validator's exact
  segment test where it has one, conservative advancement on the validity checker's
  ``clearance()`` where that is distance-like (:mod:`~asdtrrt_ompl.planners.clearance`;
  it then judges every motion), else a dense check in bisection order (:func:`dense_check`);
  :class:`FineMemo` asks the stricter test for every shortcut (eager), and
  :func:`sampling_margin` says how far cuts back off;
* :func:`motion_visibility` wires these for a space once: the eager or lazy memo, the
  margin and the fine check.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import ompl.base as ob

from asdtrrt_ompl.ompl_bridge.convert import motion_checker
from asdtrrt_ompl.planners.clearance import (
    NOT_PROBED,
    AdvancementCheck,
    ClearanceField,
    ClearanceProbe,
)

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
        ka, kb = a.tobytes(), b.tobytes()
        return self._answer(a, b, ka + kb, kb + ka)

    def _answer(self, a: np.ndarray, b: np.ndarray, ab: bytes, ba: bytes) -> bool:
        """The memoised check, with both keys made by the caller."""
        seen = self._seen.get(ab)
        if seen is None:
            seen = self._seen.get(ba)
            if seen is None:
                if len(self._seen) >= self._limit:
                    self._seen.clear()
                self.calls += 1
                seen = self._seen[ab] = bool(self._check(a, b))
        return seen

    def _known(self, ab: bytes, ba: bytes) -> bool | None:
        seen = self._seen.get(ab)
        return self._seen.get(ba) if seen is None else seen

    def known(self, a: np.ndarray, b: np.ndarray) -> bool | None:
        """The remembered answer for ``a -> b`` (either direction), or None."""
        ka, kb = a.tobytes(), b.tobytes()
        return self._known(ka + kb, kb + ka)


class LazyMotionMemo(MotionMemo):
    """Visibility for a lazy planner: a cheap check, backed by the full check.

    Calling it answers with the full check's result where that is known and otherwise with
    the cheap check (False: certainly invalid; True: probably valid).  :meth:`certify` runs
    the full check (remembered in :attr:`full`); a motion that fails it is remembered as
    blocked, so the search and the corner cutting never propose it again.

    Parameters
    ----------
    cheap : callable
        ``cheap(a, b) -> bool``, a necessary condition of the full check: the arm's
        ``precheck``, or a sampling validator's own ``checkMotion``.
    stricter : callable
        What the full check adds: the full check of ``a -> b`` is the (remembered) cheap
        check and then ``stricter(a, b)`` — ``si.checkMotion`` after the arm's pre-check,
        the exact segment test after a sampling validator's samples.

    Attributes
    ----------
    full : MotionMemo
        The full check, remembered.
    """

    def __init__(self, cheap: Callable[[np.ndarray, np.ndarray], bool],
                 stricter: Callable[[np.ndarray, np.ndarray], bool], limit: int = SEEN_LIMIT):
        super().__init__(cheap, limit)
        self.full = MotionMemo(lambda a, b: self.cheap(a, b) and stricter(a, b), limit)

    def __call__(self, a: np.ndarray, b: np.ndarray) -> bool:
        ka, kb = a.tobytes(), b.tobytes()
        ab, ba = ka + kb, kb + ka
        known = self.full._known(ab, ba)
        return known if known is not None else self._answer(a, b, ab, ba)

    def cheap(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The cheap check alone (remembered)."""
        return MotionMemo.__call__(self, a, b)

    def certify(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The full check of ``a -> b``; a failure is also remembered here."""
        ok = self.full(a, b)
        if not ok:
            self.remember(a, b, False)
        return ok


class FineMemo(MotionMemo):
    """Visibility of shortcuts under a sampling validator: the validator's stricter check of
    every new motion (it implies the ordinary one: see :func:`motion_visibility`), and what the base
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
        The strongest check, which every returned motion passes, remembered: the validator's
        ``si.checkMotion`` (it checks the end state and the motion), and with a validator
        that samples motions a stricter check too (:func:`motion_visibility`).
    visible : MotionMemo
        What the search and the corner cutting ask: :attr:`certified` itself (eager), or a
        :class:`LazyMotionMemo` over it (lazy).
    margin : float
        How far corner cuts back off from the deepest accepted cut (:func:`sampling_margin`;
        0 when :attr:`visible` judges whole motions).
    fine : callable or None
        Eager only: the stricter check of the motions a shortcut creates, which the corner
        cutting asks instead of :attr:`visible` (:class:`FineMemo`).
    clearance : ClearanceProbe
        What the validity checker's ``clearance()`` was found to be (or :data:`NOT_PROBED`).
    advancement : AdvancementCheck or None
        The clearance certificate, when motions are judged by it.
    """

    certified: MotionMemo
    visible: MotionMemo
    margin: float
    fine: Callable[[np.ndarray, np.ndarray], bool] | None
    clearance: ClearanceProbe = NOT_PROBED
    advancement: AdvancementCheck | None = None

    @property
    def lazy(self) -> bool:
        """Whether :attr:`visible` answers with a cheaper check than :attr:`certified`."""
        return self.visible is not self.certified


def motion_visibility(si: ob.SpaceInformation, lazy: bool = True,
                      clearance: ClearanceProbe | Callable[[], ClearanceProbe] = NOT_PROBED,
                      *, field: ClearanceField | None = None, clearance_checks: bool = True
                      ) -> MotionVisibility:
    """The motion checks for ``si``, eager or (``lazy``) certifying only returned motions.

    * A validator that judges whole motions (``exact = True``, the arm's swept
      certificate): lazy where the validator offers a ``precheck`` (this package's do),
      which the search and the cutting ask, backed by ``checkMotion``; else eager.
    * A sampling validator with an exact segment test (``check_fine``, the 2-D map's):
      shortcuts back off by one sample spacing and must pass the exact test too.  Lazy: the
      search and the cutting ask ``checkMotion``, the motions to be returned get the exact
      test (each once; a cut that fails is remembered as blocked and cut again).  Eager:
      the cutting asks the exact test for every shortcut.
    * Any other sampling validator (OMPL's discrete one) whose checker's ``clearance()``
      is distance-like (``clearance``, a :class:`ClearanceProbe` or a callable that makes
      it, called only here), with ``clearance_checks``: motions are judged by conservative
      advancement on the clearance (:class:`~asdtrrt_ompl.planners.clearance.
      AdvancementCheck`: exact for a signed distance, so no back-off), and the motions to
      be returned by ``checkMotion`` too (lazy), or every motion by both (eager).
      ``field`` is the clearance's memory, shared with a clearance environment.
    * Otherwise: like the exact segment test, with a dense check in its place (``si.isValid``
      :data:`FINE_DENSITY` times as densely as the validator samples, in bisection order).
    """
    validator = si.getMotionValidator()
    sampled = motion_checker(si)
    if getattr(validator, "exact", False):
        precheck = getattr(validator, "precheck", None) if lazy else None
        if not callable(precheck):
            eager = MotionMemo(sampled)
            return MotionVisibility(eager, eager, 0.0, None)
        visible = LazyMotionMemo(precheck, sampled)
        return MotionVisibility(visible.full, visible, 0.0, None)
    own = getattr(validator, "check_fine", None)
    probe = NOT_PROBED
    if not callable(own):
        probe = clearance if isinstance(clearance, ClearanceProbe) else clearance()
    if probe.distance_like and clearance_checks:
        longest = si.getStateSpace().getLongestValidSegmentLength()
        advance = AdvancementCheck(field or ClearanceField(si), longest, COVER_DENSITY)
        if not lazy:
            both = MotionMemo(lambda a, b: advance(a, b) and sampled(a, b))
            return MotionVisibility(both, both, 0.0, None, probe, advance)
        visible = LazyMotionMemo(advance, sampled)
        return MotionVisibility(visible.full, visible, 0.0, None, probe, advance)
    margin = sampling_margin(si)
    if not lazy:
        eager = MotionMemo(sampled)
        fine = own if callable(own) else dense_check(si, FINE_DENSITY)
        return MotionVisibility(eager, eager, margin, fine, probe)
    stricter = own if callable(own) else dense_check(si, FINE_DENSITY,
                                                     skip_validator_samples=True)
    visible = LazyMotionMemo(sampled, stricter)
    return MotionVisibility(visible.full, visible, margin, None, probe)


#: Clearance calls the clearance certificate may make per validator sample of a motion
#: before it refuses the motion as hugging or grazing an obstacle.
COVER_DENSITY = 4

#: How many times as densely as the validator the dense fine check samples a motion.
FINE_DENSITY = 4


@functools.lru_cache(maxsize=256)
def _dense_fractions(n: int, skip_every: int) -> np.ndarray:
    """``k / n`` for ``k = 1 .. n`` in bisection order (column), without multiples of
    ``skip_every`` (0: none skipped)."""
    order = [k + 1 for k in _bisection(n)]
    if skip_every:
        order = [k for k in order if k % skip_every]
    return (np.array(order, dtype=float) / n)[:, None]


def _bisection(n: int) -> list[int]:
    """0 .. n-1 breadth-first by bisection: the middle, then the quarters, ..."""
    out, queue = [], [(0, n - 1)]
    while queue:
        nxt = []
        for lo, hi in queue:
            if lo <= hi:
                mid = (lo + hi) // 2
                out.append(mid)
                nxt += [(lo, mid - 1), (mid + 1, hi)]
        queue = nxt
    return out


def dense_check(si: ob.SpaceInformation, density: int, *, skip_validator_samples: bool = False
                ) -> Callable[[np.ndarray, np.ndarray], bool]:
    """``check(a, b)``: ``si.isValid`` at ``density`` times the validator's samples of
    ``a -> b`` (its end included), in bisection order; ``skip_validator_samples`` leaves out
    the validator's own (every ``density``-th)."""
    longest = si.getStateSpace().getLongestValidSegmentLength()
    dim = si.getStateDimension()
    state = si.allocState()
    is_valid = si.isValid
    skip = density if skip_validator_samples else 0

    def check(a: np.ndarray, b: np.ndarray) -> bool:
        d = b - a
        n = density * max(1, math.ceil(math.sqrt(float(d @ d)) / longest))
        for row in (a + d * _dense_fractions(n, skip)).tolist():
            for i in range(dim):
                state[i] = row[i]
            if not is_valid(state):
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
