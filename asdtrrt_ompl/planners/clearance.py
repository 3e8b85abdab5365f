"""The validity checker's ``clearance()``: whether it means anything, and what it certifies.

OMPL's ``StateValidityChecker.clearance()`` returns 0 unless a checker overrides it, and a
Python checker that does not override it inherits that 0.  A user's checker that does
override it (a signed distance, say) carries exactly the obstacle information AS-DTRRT's
guidance needs (eq (8) and eq (11)), and, if it behaves as a distance, it can also certify
whole segments.  So it is probed, cheaply, at the states a seeded generator draws
(:func:`probe_clearance`):

* **meaningful** (guidance): finite at every probe, positive at some valid one, and not the
  same value everywhere;
* **distance-like** (certification): meaningful, never positive at an invalid probe nor
  negative at a valid one, and 1-Lipschitz between every probe and a neighbour one longest
  valid segment away (a signed distance changes by at most the distance moved; one in the
  wrong unit, or a cost that is not a distance, is refused).

A distance-like clearance certifies a segment (:class:`AdvancementCheck`, conservative
advancement): a state with clearance ``c`` has a free ball of radius ``c`` around it, so
the segment is covered with such balls until nothing of it is left.
For a true signed distance that is exact — no segment that clips an obstacle between the
validator's samples passes — and in open space it needs a few calls where a dense check
needs hundreds.  A segment that hugs an obstacle or grazes one (the walk would need more
calls than a dense check) is refused: certified segments keep a little room.  Probes are no
proof: a clearance that passes them yet over-states the distance somewhere would let a
clipping segment through, which is why every certified segment must also pass the
validator's own check (:mod:`~asdtrrt_ompl.planners.visibility`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import ompl.base as ob
import ompl.util as ou

#: States probed (each with one neighbour: twice as many clearance calls).
PROBE_STATES = 8
#: Relative slack of the Lipschitz test (rounding in the user's distance function).
LIPSCHITZ_SLACK = 1e-6


@dataclass(frozen=True)
class ClearanceProbe:
    """What :func:`probe_clearance` found.

    Attributes
    ----------
    meaningful : bool
        The clearance can guide AS-DTRRT (eq (8) and eq (11)).
    distance_like : bool
        The clearance may certify segments by conservative advancement.
    reason : str
        Why not, in a few words ("" when both hold).
    """

    meaningful: bool
    distance_like: bool
    reason: str = ""


#: The answer for a space whose checker was not probed.
NOT_PROBED = ClearanceProbe(False, False, "not probed")


def probe_clearance(si: ob.SpaceInformation, seed: int, count: int = PROBE_STATES
                    ) -> ClearanceProbe:
    """Probe ``si``'s validity checker's ``clearance()`` at ``count`` states (module doc).

    The states are drawn uniformly in the space's bounds by ``ou.RNG(seed)`` (a generator
    of its own: a planner's search stream is not touched), each with a neighbour one
    longest valid segment away in a random direction.
    """
    space = si.getStateSpace()
    dim = space.getDimension()
    bounds = space.getBounds()
    low, high = np.array(bounds.low, dtype=float), np.array(bounds.high, dtype=float)
    step = float(space.getLongestValidSegmentLength())
    if not step > 0.0:
        step = 0.01 * float(space.getMaximumExtent())
    rng = ou.RNG(int(seed))
    checker = si.getStateValidityChecker()
    state = si.allocState()

    def at(x: np.ndarray) -> tuple[bool, float]:
        for i in range(dim):
            state[i] = float(x[i])
        return bool(checker.isValid(state)), float(checker.clearance(state))

    values, valid, lipschitz = [], [], True
    sign_ok = True
    for _ in range(count):
        x = np.array([rng.uniformReal(lo, hi) for lo, hi in zip(low, high, strict=True)])
        u = np.array([rng.gaussian01() for _ in range(dim)])
        y = np.clip(x + step * u / max(float(np.linalg.norm(u)), 1e-12), low, high)
        try:
            (vx, cx), (vy, cy) = at(x), at(y)
        except Exception as exc:  # noqa: BLE001 - a clearance() that fails is no guide
            if _raised_in_is_valid(checker, state):
                raise
            return ClearanceProbe(False, False, f"clearance() raised {type(exc).__name__}")
        for v, c in ((vx, cx), (vy, cy)):
            values.append(c)
            valid.append(v)
            if math.isfinite(c) and ((v and c < 0.0) or (not v and c > 0.0)):
                sign_ok = False
        if math.isfinite(cx) and math.isfinite(cy):
            moved = float(np.linalg.norm(y - x))
            if abs(cy - cx) > moved * (1.0 + LIPSCHITZ_SLACK) + 1e-12 * step:
                lipschitz = False
    values_arr = np.array(values)
    valid_arr = np.array(valid)
    if not np.all(np.isfinite(values_arr)):
        return ClearanceProbe(False, False, "not finite at every probe")
    if not np.any(values_arr[valid_arr] > 0.0):
        return ClearanceProbe(False, False, "not positive at any valid probe")
    if float(values_arr.max() - values_arr.min()) <= 1e-12 * max(1.0, abs(values_arr).max()):
        return ClearanceProbe(False, False, "the same at every probe")
    if not sign_ok:
        return ClearanceProbe(True, False, "its sign disagrees with isValid")
    if not lipschitz:
        return ClearanceProbe(True, False, "changes faster than the distance moved")
    return ClearanceProbe(True, True)


def _raised_in_is_valid(checker, state) -> bool:
    """Whether ``isValid`` itself fails at ``state`` (a fault the probe must not hide)."""
    try:
        checker.isValid(state)
    except Exception:  # noqa: BLE001 - the caller re-raises the original
        return True
    return False


class LazyProbe:
    """A space's :class:`ClearanceProbe`, made on first use (a planner's solve that needs
    neither guidance nor a clearance certificate never probes)."""

    def __init__(self, si: ob.SpaceInformation, seed: int):
        self._si, self._seed = si, seed
        self._probe: ClearanceProbe | None = None

    def __call__(self) -> ClearanceProbe:
        if self._probe is None:
            self._probe = probe_clearance(self._si, self._seed)
        return self._probe


class ClearanceField:
    """The validity checker's ``clearance()`` at coordinates, remembered at the points asked
    with :meth:`at` (tree nodes and segment ends are asked again and again).

    Parameters
    ----------
    si : ompl.base.SpaceInformation
    limit : int
        Most points remembered (then the memory starts afresh).

    Attributes
    ----------
    calls : int
        ``clearance()`` calls made.
    """

    def __init__(self, si: ob.SpaceInformation, limit: int = 200_000):
        self._checker = si.getStateValidityChecker()
        self._state = si.allocState()
        self._dim = si.getStateDimension()
        self._limit = int(limit)
        self._seen: dict[bytes, float] = {}
        self.calls = 0

    def raw(self, x) -> float:
        """The clearance at coordinates ``x`` (any sequence of floats), not remembered."""
        state = self._state
        for i in range(self._dim):
            state[i] = x[i]
        self.calls += 1
        return float(self._checker.clearance(state))

    def at(self, x: np.ndarray) -> float:
        """The clearance at the point ``x`` (a float array), remembered."""
        key = x.tobytes()
        c = self._seen.get(key)
        if c is None:
            if len(self._seen) >= self._limit:
                self._seen.clear()
            c = self._seen[key] = self.raw(x.tolist())
        return c


class AdvancementCheck:
    """A segment certified by covering it with free balls of a distance-like clearance.

    A state at clearance ``c`` has a free ball of radius ``c`` around it (module doc), so it
    covers the stretch of the segment within ``c`` of it.  The ends are asked first; then,
    breadth first, the middle of every stretch not yet covered, which leaves at most two
    shorter stretches.  The segment passes when nothing is left, and fails at a state with
    clearance ``<= 0`` (an obstacle in the middle of a motion is met after a few calls, as
    in a bisection-ordered check).  It also fails when more than ``density`` calls per
    longest valid segment would be needed: the segment then hugs an obstacle or grazes one
    (where the balls shrink without end), so it is refused rather than judged by samples
    that could miss the graze.

    Parameters
    ----------
    field : ClearanceField
        The clearance of a checker that :func:`probe_clearance` found distance-like.
    longest : float
        The space's longest valid segment (the validator's sample spacing).
    density : int
        Calls allowed per longest valid segment of the motion (a dense check's count).

    Attributes
    ----------
    exhausted : int
        Segments refused because the covering ran out of calls.
    """

    def __init__(self, field: ClearanceField, longest: float, density: int):
        self.field = field
        self._longest = float(longest)
        self._density = int(density)
        # the balls of the last refused segment: (its start's bytes, direction, positions,
        # clearances), for a retry from the same start
        self._last: tuple[bytes, np.ndarray, list[float], list[float]] | None = None
        self.exhausted = 0

    @property
    def calls(self) -> int:
        """Clearance calls of the field (the environment's included when it shares it)."""
        return self.field.calls

    def __call__(self, a: np.ndarray, b: np.ndarray) -> bool:
        field = self.field
        c_a = field.at(a)
        if not c_a > 0.0:
            return False
        d = b - a
        length = math.sqrt(float(d @ d))
        if c_a > length:  # b lies inside a's free ball
            return True
        last, self._last = self._last, None
        if last is None or last[0] != a.tobytes():  # the common case: nothing known
            c_b = field.at(b)
            if c_b > 0.0 and c_a + c_b > length:
                return True
            u = d / length
            ts, cs = [0.0, length], [c_a, c_b]
            if c_b > 0.0 and self._cover(a, u, length, [(c_a, length - c_b)], ts, cs):
                return True
            self._last = (a.tobytes(), u, ts, cs)
            return False
        u = d / length
        covered: list[tuple[float, float]] = [(-c_a, c_a)]
        known = _along_ray(last, u, length)
        if known is None:
            return False
        covered += known
        ts, cs = [0.0], [c_a]
        if not any(lo < length < hi for lo, hi in covered):
            c_b = field.at(b)
            ts.append(length)
            cs.append(c_b)
            if not c_b > 0.0:
                self._last = (a.tobytes(), u, ts, cs)
                return False
            if c_a + c_b > length:
                return True
            covered.append((length - c_b, length + c_b))
        if self._cover(a, u, length, _uncovered(length, covered), ts, cs):
            return True
        self._last = (a.tobytes(), u, ts, cs)
        return False

    def _cover(self, a: np.ndarray, u: np.ndarray, length: float,
               gaps: list[tuple[float, float]], ts: list[float], cs: list[float]) -> bool:
        """Cover ``gaps`` (stretches of ``a + t u``) with free balls, breadth first."""
        field = self.field
        a_list, u_list = a.tolist(), u.tolist()
        budget = self._density * max(1, math.ceil(length / self._longest))
        while gaps:
            budget -= 1
            if budget < 0:
                self.exhausted += 1
                return False
            lo, hi = gaps.pop(0)
            t = 0.5 * (lo + hi)
            c = field.raw([p + t * q for p, q in zip(a_list, u_list, strict=True)])
            ts.append(t)
            cs.append(c)
            if not c > 0.0:
                return False
            if t - c > lo:
                gaps.append((lo, t - c))
            if t + c < hi:
                gaps.append((t + c, hi))
        return True


def _along_ray(last: tuple, u: np.ndarray, length: float) -> list[tuple[float, float]] | None:
    """What a refused segment's balls (``last``: its start, direction, positions and
    clearances) say about a segment from the same start: the stretches its free balls
    cover, or None when one of its obstacle balls (clearance ``c < 0``: everything within
    ``-c`` of it is inside an obstacle) meets it.  Empty unless the two run along the same
    ray, as a shrunk retry of a blocked step does (§3.1.2)."""
    _, u_last, ts, cs = last
    off = float(np.max(np.abs(u - u_last)))
    if off > 1e-9:  # another direction (the rays of one step differ by rounding only)
        return []
    slack = 2.0 * off * max(length, 1.0)  # how far apart the two rays can be here
    covered = []
    for t, c in zip(ts, cs, strict=True):
        if t - abs(c) + slack < length:
            if c < -slack:
                return None
            if c > slack:
                covered.append((t - c + slack, t + c - slack))
    return covered


def _uncovered(length: float, covered: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The stretches of ``[0, length]`` outside the open intervals ``covered``."""
    gaps, start = [], 0.0
    for lo, hi in sorted(covered):
        if lo > start:
            gaps.append((start, min(lo, length)))
        start = max(start, hi)
        if start >= length:
            break
    if start < length:
        gaps.append((start, length))
    return [(lo, hi) for lo, hi in gaps if hi > lo]


__all__ = ["NOT_PROBED", "AdvancementCheck", "ClearanceField", "ClearanceProbe", "LazyProbe",
           "probe_clearance"]
