"""One motion-check service per solve: a cheap check and a full check, nothing checked twice.

A planner that cuts corners asks the same question many times: is the straight motion
``a -> b`` free?  The search, the cuts and the final check of the returned path
all ask one :class:`MotionChecks` object (made by :func:`motion_checks` for a space):

* **Two levels.**  The *cheap* check rejects what it can at a low cost; the *full* check is
  the strongest validator the problem has, and every motion a planner returns passes it.
  What the levels are depends on the motion validator (:func:`motion_checks`):

  - a validator that judges whole motions (``exact``, the arm's swept certificate): cheap
    is its ``cheap_check``, full is ``si.checkMotion``;
  - a sampling validator with an exact segment test (``full_check``, the 2-D map's):
    cheap is ``si.checkMotion``, full adds ``full_check``;
  - a sampling validator and a stated ``clearance_lipschitz``: cheap is the
    clearance certificate (free balls, :class:`~asdtrrt_ompl.planners.clearance.
    ClearanceCertificate`), full adds the validator's samples;
  - OMPL's discrete validator: cheap is its samples (taken here, in its order), full is
    :data:`FINE_DENSITY` times as dense;
  - any other validator: cheap is ``si.checkMotion``, full adds a dense check.

* **Lazy or eager**, one setting: lazy, the search and the cutting ask the cheap check and
  only the returned motions get the full one (:meth:`MotionChecks.full`); eager, every
  question gets the full check.
* **Never twice.**  Every answer is remembered per motion (either direction) with the level
  it reached; a motion is never checked again at that level or below, and a full check
  after a cheap one only adds what the cheap one did not check (under OMPL's discrete
  validator the full check's samples include the cheap check's, which are skipped).
  States known valid (tree nodes, path vertices) are not checked again as motion ends.  A
  piece of a checked motion (what a corner cut leaves of a segment) inherits its level
  where the check covers the whole straight motion (every kind above but the last).
* **Counted.**  :attr:`MotionChecks.validity_checks` are the ``isValid`` calls the service
  made itself (OMPL's discrete validator), :attr:`cheap_calls` and :attr:`full_calls` the
  motion checks of each level; :meth:`verification_cost` is what verifying a path once at
  the full level costs, the denominator of the planners' ``check ratio`` counter.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np
import ompl.base as ob

from asdtrrt_ompl.ompl_bridge.convert import motion_checker
from asdtrrt_ompl.planners.clearance import (
    NOT_PROBED,
    ClearanceCertificate,
    ClearanceField,
    ClearanceProbe,
)

#: Most motions (and states) the service remembers (then it starts afresh).
SEEN_LIMIT = 200_000

#: How many times as densely as the validator the full check samples a motion under a
#: sampling validator without an exact segment test.
FINE_DENSITY = 4

#: Clearance calls the clearance certificate may make per validator sample of a motion
#: before it refuses the motion as hugging or grazing an obstacle.
COVER_DENSITY = 4

#: Levels a motion's answer reaches (:meth:`MotionChecks.level`).
BLOCKED, UNKNOWN, CHEAP, FULL = -1, 0, 1, 2

#: The kinds of :func:`motion_checks` (what the two levels are), for the counters.
KINDS = ("whole-motion", "exact-segment", "clearance-certificate", "discrete", "sampled")


@functools.lru_cache(maxsize=256)
def _fractions(n: int, density: int, skip_own: bool) -> np.ndarray:
    """Fractions ``k / (density n)`` of a motion, a column in the order a check asks them.

    The end first (``k = density n``), then ``k = 1 .. density n - 1`` breadth-first by
    bisection: the order of OMPL's ``DiscreteMotionValidator`` (the end, then the middle,
    the quarters, ...), so a motion that is blocked anywhere is found blocked early.  With
    ``skip_own`` the multiples of ``density`` (the samples of a check at density 1, the end
    included) are left out.
    """
    total = density * n
    order = [total] + [k + 1 for k in _bisection(total - 1)]
    if skip_own:
        order = [k for k in order if k % density]
    return (np.array(order, dtype=float) / total)[:, None]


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


def _key(a: np.ndarray, b: np.ndarray) -> bytes:
    """One key for ``a -> b`` and ``b -> a``."""
    ka, kb = a.tobytes(), b.tobytes()
    return ka + kb if ka <= kb else kb + ka


class MotionChecks:
    """The motion checks of one solve or one :func:`~asdtrrt_ompl.planners.cuts.shorten` call.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    kind : str
        What the two levels are: one of :data:`KINDS` (:func:`motion_checks`).
    lazy : bool
        Lazy: :meth:`__call__` answers with the cheap check where the full answer is not
        known.  Eager: with the full check.
    probe : ClearanceProbe
        What the validity checker's ``clearance()`` was found to be (or ``NOT_PROBED``).
    cheap : callable or None
        ``cheap(a, b) -> bool``, a necessary condition of the full check; None under OMPL's
        discrete validator (the service samples the motion itself).
    full_rest : callable or None
        What the full check adds after the cheap one passed; None under OMPL's discrete
        validator (the denser samples).
    pieces_inherit : bool
        Whether the check covers the whole straight motion, so that a piece of a checked
        motion is checked at the same level (its new end state aside).
    margin : float
        How far cuts back off from the deepest cut the cheap check accepts, state units:
        one longest valid segment wherever the cheap check samples (a sampling validator,
        the arm's cheap check: the deepest accepted cut is the one that slips between samples
        past a corner, or grazes what the full check refuses), 0 where the cheap check
        judges whole motions.

    Attributes
    ----------
    validity_checks : int
        ``isValid`` calls made by the service itself (OMPL's discrete validator: the motions'
        samples and the new ends of cut pieces).
    cheap_calls, full_calls : int
        Motion checks of each level really made (remembered answers are not counted).
    opaque_samples : int
        For checks made by a callable (``si.checkMotion``, a cheap check): the validator's
        sample count of each motion, an estimate of the ``isValid`` calls inside.
    """

    def __init__(self, si: ob.SpaceInformation, kind: str, lazy: bool, *,
                 probe: ClearanceProbe = NOT_PROBED,
                 cheap: Callable[[np.ndarray, np.ndarray], bool] | None = None,
                 full_rest: Callable[[np.ndarray, np.ndarray], bool] | None = None,
                 pieces_inherit: bool = True, margin: float = 0.0, limit: int = SEEN_LIMIT):
        if kind not in KINDS:
            raise ValueError(f"motion check kind must be one of {KINDS}, got {kind!r}")
        self.kind = kind
        self.lazy = bool(lazy)
        self._cheap_check, self._full_rest = cheap, full_rest
        self.pieces_inherit = bool(pieces_inherit)
        self.margin = float(margin)
        self.probe = probe
        self._limit = int(limit)
        self._seen: dict[bytes, tuple[int, bool]] = {}  # key -> (level, own samples)
        self._given: set[bytes] = set()  # motions taken on another planner's word
        self._valid_states: set[bytes] = set()
        self.validity_checks = self.cheap_calls = self.full_calls = 0
        self.opaque_samples = 0  # validator samples of checks made elsewhere (estimated)
        space = si.getStateSpace()
        self._longest = float(space.getLongestValidSegmentLength())
        self._factor = int(space.getValidSegmentCountFactor())
        self._dim = si.getStateDimension()
        self._state = si.allocState()
        self._is_valid = si.isValid

    # -- what the planners ask ------------------------------------------------------------
    @property
    def clearance_certificate(self) -> ClearanceCertificate | None:
        """The cheap check when it is the clearance certificate (kind
        ``"clearance-certificate"``), else None."""
        cheap = self._cheap_check
        return cheap if isinstance(cheap, ClearanceCertificate) else None

    @property
    def work(self) -> int:
        """``isValid`` calls of the motion checks so far (:attr:`opaque_samples` estimated):
        what guidance by ``clearance()`` is rationed against."""
        return self.validity_checks + self.opaque_samples

    def __call__(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether ``a -> b`` is free: the full answer where known, else the cheap check
        (lazy) or the full one (eager)."""
        return self.full(a, b) if not self.lazy else self.cheap(a, b)

    def cheap(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The cheap check of ``a -> b`` (or what is already known of it), remembered."""
        key = _key(a, b)
        seen = self._seen.get(key)
        if seen is not None:
            return seen[0] >= CHEAP
        ok = self._cheap(a, b)
        self._store(key, CHEAP if ok else BLOCKED, True)
        return ok

    def full(self, a: np.ndarray, b: np.ndarray) -> bool:
        """The full check of ``a -> b``, remembered; only what the cheap check left is added
        after it.  A failure is remembered as blocked for both levels."""
        key = _key(a, b)
        seen = self._seen.get(key)
        level, own = seen if seen is not None else (UNKNOWN, False)
        if level == BLOCKED or level == FULL:
            return level == FULL
        if level == UNKNOWN:
            ok = self._cheap(a, b)
            own = True
            if not ok:
                self._store(key, BLOCKED, True)
                return False
        self.full_calls += 1
        ok = self._rest_of_full(a, b, own)
        self._store(key, FULL if ok else BLOCKED, own)
        return ok

    def level(self, a: np.ndarray, b: np.ndarray) -> int:
        """What is known of ``a -> b``: BLOCKED, UNKNOWN, CHEAP or FULL."""
        seen = self._seen.get(_key(a, b))
        return UNKNOWN if seen is None else seen[0]

    def remember(self, a: np.ndarray, b: np.ndarray, level: int = CHEAP) -> None:
        """Record ``a -> b`` at ``level`` without checking (a tree edge, a checked path);
        a recorded level never lowers a known one, except BLOCKED, which always wins."""
        key = _key(a, b)
        seen = self._seen.get(key)
        if seen is None or level == BLOCKED or level > seen[0] >= UNKNOWN:
            self._store(key, level, True)
        self._valid_states.add(b.tobytes())

    def remember_given(self, a: np.ndarray, b: np.ndarray) -> None:
        """Record ``a -> b`` as fully checked on another planner's word (a motion of its
        returned path): the motion itself counts as FULL, a piece of it only as CHEAP
        (:meth:`add_piece`), since how the other planner checked it is unknown."""
        self.remember(a, b, FULL)
        self._given.add(_key(a, b))

    def add_valid_state(self, x: np.ndarray) -> None:
        """``x`` is known valid (a tree node, a checked path's vertex)."""
        self._valid_states.add(x.tobytes())

    def add_piece(self, a: np.ndarray, b: np.ndarray, parent_a: np.ndarray,
                  parent_b: np.ndarray) -> None:
        """``a -> b`` lies on the checked motion ``parent_a -> parent_b``, from its end
        ``a = parent_a`` (a corner cut's leftover): where checks cover whole motions it
        inherits the parent's level (with OMPL's discrete validator its new end ``b`` is
        checked first, and its own denser samples are the full check's); elsewhere it
        stays unknown."""
        if not self.pieces_inherit:
            return
        parent_key = _key(parent_a, parent_b)
        parent = self._seen.get(parent_key)
        if parent is None or parent[0] < CHEAP or self._seen.get(_key(a, b)) is not None:
            return
        if self._cheap_check is None and not self._state_valid(b):
            self._store(_key(a, b), BLOCKED, True)
            return
        if parent_key in self._given and self.kind == "clearance-certificate":
            # Another planner's motion passed si.checkMotion, not the certificate this
            # service's cheap check is: a piece of it must be certified itself.
            return
        level = CHEAP if parent_key in self._given else parent[0]
        self._store(_key(a, b), level, False)
        self._valid_states.add(b.tobytes())

    def verification_cost(self, path: np.ndarray) -> int:
        """Checks that verifying ``path`` once at the full level costs: under OMPL's discrete
        validator, the ``isValid`` calls of every motion at :data:`FINE_DENSITY` (the start
        included); otherwise one motion check per segment."""
        if self._cheap_check is not None:
            return max(len(path) - 1, 0)
        return 1 + sum(FINE_DENSITY * self._segments(a, b)
                       for a, b in zip(path[:-1], path[1:], strict=True))

    # -- the checks -----------------------------------------------------------------------
    def _store(self, key: bytes, level: int, own: bool) -> None:
        if len(self._seen) >= self._limit:
            self._seen.clear()
            self._given.clear()
        self._seen[key] = (level, own)

    def _cheap(self, a: np.ndarray, b: np.ndarray) -> bool:
        self.cheap_calls += 1
        if self._cheap_check is not None:
            self.opaque_samples += self._segments(a, b)
            ok = bool(self._cheap_check(a, b))
        else:
            ok = self._sampled(a, b, 1, skip_own=False)
        if ok:
            self._valid_states.add(b.tobytes())
        return ok

    def _rest_of_full(self, a: np.ndarray, b: np.ndarray, own: bool) -> bool:
        if self._full_rest is not None:
            self.opaque_samples += self._segments(a, b)
            return bool(self._full_rest(a, b))
        return self._sampled(a, b, FINE_DENSITY, skip_own=own)

    def _segments(self, a: np.ndarray, b: np.ndarray) -> int:
        """OMPL's ``validSegmentCount`` of a real-vector motion."""
        d = b - a
        return self._factor * max(1, math.ceil(math.sqrt(float(d @ d)) / self._longest))

    def _state_valid(self, x: np.ndarray) -> bool:
        key = x.tobytes()
        if key in self._valid_states:
            return True
        state = self._state
        for i, v in enumerate(x.tolist()):
            state[i] = v
        self.validity_checks += 1
        if not self._is_valid(state):
            return False
        if len(self._valid_states) >= self._limit:
            self._valid_states.clear()
        self._valid_states.add(key)
        return True

    def _sampled(self, a: np.ndarray, b: np.ndarray, density: int, skip_own: bool) -> bool:
        """``isValid`` at ``density`` times the validator's samples of ``a -> b``, in its
        order (end first, then by bisection); a known-valid end is not asked again."""
        d = b - a
        fractions = _fractions(self._segments(a, b), density, skip_own)
        rows = (a + d * fractions).tolist()
        state, is_valid, dim = self._state, self._is_valid, self._dim
        if not skip_own:
            if not self._state_valid(b):
                return False
            rows = rows[1:]
        for row in rows:
            for i in range(dim):
                state[i] = row[i]
            self.validity_checks += 1
            if not is_valid(state):
                return False
        return True


#: The validator hooks' earlier names, still read so that a user's validator written for them
#: keeps its cheap and full checks.
OLD_HOOK_NAMES = {"cheap_check": "precheck", "full_check": "check_fine"}


def validator_hook(validator, name: str):
    """The validator's hook ``name`` (or its old name), ``None`` when it has neither."""
    hook = getattr(validator, name, None)
    return hook if hook is not None else getattr(validator, OLD_HOOK_NAMES[name], None)


def motion_checks(si: ob.SpaceInformation, lazy: bool = True, *,
                  probe: ClearanceProbe = NOT_PROBED, clearance_lipschitz: float = 0.0,
                  field: ClearanceField | None = None) -> MotionChecks:
    """The motion-check service for ``si`` (its levels: the module docstring's table).

    * A validator that judges whole motions (``exact = True``): cheap is its ``cheap_check``
      (eager without one), full is ``si.checkMotion``.
    * A sampling validator with an exact segment test (``full_check``): cheap is
      ``si.checkMotion``, full adds ``full_check``.
    * A sampling validator with ``clearance_lipschitz = L > 0`` (the user's bound
      ``|clearance(x) - clearance(y)| <= L |x - y|``) not refuted by ``probe``: cheap is the
      clearance certificate (:class:`~asdtrrt_ompl.planners.clearance.ClearanceCertificate`,
      free balls of radius ``clearance / L``, over ``field``), full adds ``si.checkMotion``.
    * OMPL's discrete validator otherwise: the service samples motions itself, cheap at the
      validator's density and order, full at :data:`FINE_DENSITY` times it.
    * Any other validator: cheap is ``si.checkMotion``, full adds a dense check.
    """
    validator = si.getMotionValidator()
    sampled = motion_checker(si)
    margin = float(si.getStateSpace().getLongestValidSegmentLength())
    if getattr(validator, "exact", False):
        cheap_check = validator_hook(validator, "cheap_check")
        if callable(cheap_check):
            # The cheap check samples, so cuts decided by it back off as under a sampling
            # validator: the deepest cut it accepts grazes an obstacle, and the certificate
            # refuses a graze (measured on the roadway approach: lazy repairs per solve
            # 2, 12, 3, 6, 6, 9 -> 0, 6, 1, 1, 5, 9 over seeds 1-6, the same path lengths).
            return MotionChecks(si, "whole-motion", lazy, probe=probe, cheap=cheap_check,
                                full_rest=sampled, margin=margin)
        return MotionChecks(si, "whole-motion", False, probe=probe, cheap=sampled,
                            full_rest=lambda a, b: True)
    own = validator_hook(validator, "full_check")
    if callable(own):
        return MotionChecks(si, "exact-segment", lazy, probe=probe, cheap=sampled,
                            full_rest=own, margin=margin)
    discrete = type(validator) is ob.MotionValidator  # OMPL's default, not a Python subclass
    if clearance_lipschitz > 0.0 and not probe.lipschitz_refuted:
        certificate = ClearanceCertificate(field or ClearanceField(si), margin, COVER_DENSITY,
                                           lipschitz=clearance_lipschitz)
        return MotionChecks(si, "clearance-certificate", lazy, probe=probe, cheap=certificate,
                            full_rest=sampled)
    if discrete:
        return MotionChecks(si, "discrete", lazy, probe=probe, margin=margin)
    return MotionChecks(si, "sampled", lazy, probe=probe, cheap=sampled,
                        full_rest=dense_check(si, FINE_DENSITY, skip_validator_samples=True),
                        pieces_inherit=False, margin=margin)


def dense_check(si: ob.SpaceInformation, density: int, *, skip_validator_samples: bool = False
                ) -> Callable[[np.ndarray, np.ndarray], bool]:
    """``check(a, b)``: ``si.isValid`` at ``density`` times the validator's samples of
    ``a -> b`` (its end first, then in bisection order); ``skip_validator_samples`` leaves
    out the validator's own (every ``density``-th)."""
    space = si.getStateSpace()
    longest = space.getLongestValidSegmentLength()
    factor = int(space.getValidSegmentCountFactor())
    dim = si.getStateDimension()
    state = si.allocState()
    is_valid = si.isValid

    def check(a: np.ndarray, b: np.ndarray) -> bool:
        d = b - a
        n = factor * max(1, math.ceil(math.sqrt(float(d @ d)) / longest))
        for row in (a + d * _fractions(n, density, skip_validator_samples)).tolist():
            for i in range(dim):
                state[i] = row[i]
            if not is_valid(state):
                return False
        return True

    return check


__all__ = ["BLOCKED", "CHEAP", "COVER_DENSITY", "FINE_DENSITY", "FULL", "KINDS", "OLD_HOOK_NAMES",
           "MotionChecks", "UNKNOWN", "dense_check", "motion_checks", "validator_hook"]
