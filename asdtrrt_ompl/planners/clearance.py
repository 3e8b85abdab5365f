"""The validity checker's ``clearance()``: whether it means anything, what it costs, what it proves.

OMPL's ``StateValidityChecker.clearance()`` returns 0 unless a checker overrides it, and a
Python checker that does not override it inherits that 0.  A user's checker that does
override it carries the obstacle information AS-DTRRT's guidance needs (eq (8) and
eq (11)).  It is probed (:func:`probe_clearance`) at states derived from the problem alone
(a Halton sequence over the space's bounds, never the planner's seed, so one problem gets
one verdict):

* **meaningful** (guidance): finite at every probe, positive at some valid one, and not the
  same value everywhere;
* **its cost**: the seconds of the fastest ``clearance()`` and ``isValid`` call at the
  probes (load only slows a call down), so a planner can keep guidance within a share of
  its solve.

**What a clearance proves.**  A clearance is usually a *workspace* distance (metres between
the robot's bodies and the obstacles, often with self pairs), and a workspace distance is
not 1-Lipschitz in joint radians: one radian of a shoulder joint moves the hand by about the
arm's length.  So a clearance certifies nothing about a motion in configuration space unless
a bound ``L`` with ``|clearance(x) - clearance(y)| <= L |x - y|`` (in the state space's own
metric) is known.  The user states it (AS-DTRRT's ``clearance_lipschitz``): ``L = 1`` for a
point robot whose clearance is the distance in the state's own units, the arm's reach for
an arm whose clearance is in metres (a bound, not a guess).  Then a state with clearance
``c`` has a free ball of radius ``c / L`` in configuration space, and a segment covered by
such balls is free (:class:`ClearanceCertificate`, conservative advancement).  The probe can
refute a stated bound (a pair of probes that changes faster than ``L`` times the distance
moved, or a clearance whose sign disagrees with ``isValid``), never prove it: a refuted
bound certifies nothing, and the probe's word is never a certificate.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import ompl.base as ob

#: States probed (each with one neighbour: twice as many clearance calls).
PROBE_STATES = 8
#: Relative slack of the Lipschitz test (rounding in the user's distance function).
LIPSCHITZ_SLACK = 1e-6
#: The first primes: the bases of the probe's Halton sequence, one per dimension.
_PRIMES = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73,
           79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131)


@dataclass(frozen=True)
class ClearanceProbe:
    """What :func:`probe_clearance` found.

    Attributes
    ----------
    meaningful : bool
        The clearance can guide AS-DTRRT (eq (8) and eq (11)).
    lipschitz_refuted : bool
        The probes refute the stated Lipschitz bound (or there was none to test: False).
    reason : str
        Why it is not meaningful or why the bound is refuted, in a few words ("" when
        neither).
    clearance_s, valid_s : float
        Seconds of the fastest ``clearance()`` and the fastest ``isValid`` call at the
        probes (0 when not probed).
    calls : int
        ``clearance()`` calls the probe made.
    """

    meaningful: bool
    lipschitz_refuted: bool = False
    reason: str = ""
    clearance_s: float = 0.0
    valid_s: float = 0.0
    calls: int = 0

    @property
    def cost_ratio(self) -> float:
        """Seconds of a ``clearance()`` call per second of an ``isValid`` call (0: unknown)."""
        return self.clearance_s / self.valid_s if self.valid_s > 0.0 else 0.0


#: The answer for a space whose checker was not probed (nothing found, nothing refuted).
NOT_PROBED = ClearanceProbe(False, False, "not probed")


def probe_states(low: np.ndarray, high: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """``count`` probe states in the box ``low .. high`` and a unit direction for each.

    Both come from a Halton sequence (points ``1 .. count`` and ``count + 1 .. 2 count``,
    one prime base per dimension): a function of the bounds alone, spread evenly.
    """
    dim = len(low)
    bases = [_PRIMES[i % len(_PRIMES)] for i in range(dim)]
    seq = np.array([[_radical_inverse(k, b) for b in bases] for k in range(1, 2 * count + 1)])
    states = low + (high - low) * seq[:count]
    u = 2.0 * seq[count:] - 1.0
    norms = np.maximum(np.linalg.norm(u, axis=1, keepdims=True), 1e-12)
    return states, u / norms


def _radical_inverse(k: int, base: int) -> float:
    """The ``k``-th element of the van der Corput sequence in ``base``."""
    out, f = 0.0, 1.0 / base
    while k:
        k, digit = divmod(k, base)
        out += digit * f
        f /= base
    return out


def probe_clearance(si: ob.SpaceInformation, lipschitz: float = 0.0, count: int = PROBE_STATES
                    ) -> ClearanceProbe:
    """Probe ``si``'s validity checker's ``clearance()`` at ``count`` states (module doc).

    The states and their neighbours (one longest valid segment away) come from
    :func:`probe_states`: the verdict depends on the problem only.  Without a bound to test
    the probe stops at the first pair of states that shows the clearance meaningful (a
    workspace distance on an arm costs milliseconds a call); with ``lipschitz > 0`` every
    state is asked and the stated bound is tested (``lipschitz_refuted``).
    """
    space = si.getStateSpace()
    dim = space.getDimension()
    bounds = space.getBounds()
    low, high = np.array(bounds.low, dtype=float), np.array(bounds.high, dtype=float)
    step = float(space.getLongestValidSegmentLength())
    if not step > 0.0:
        step = 0.01 * float(space.getMaximumExtent())
    checker = si.getStateValidityChecker()
    state = si.allocState()
    # The fastest call of each kind: on a busy machine a call is only ever slowed down, so
    # the least time is the checker's own cost (a mean would follow the machine's load).
    fastest = [math.inf, math.inf]  # isValid, clearance

    def at(x: np.ndarray) -> tuple[bool, float]:
        for i in range(dim):
            state[i] = float(x[i])
        t0 = time.perf_counter()
        v = bool(checker.isValid(state))
        t1 = time.perf_counter()
        c = float(checker.clearance(state))
        fastest[0] = min(fastest[0], t1 - t0)
        fastest[1] = min(fastest[1], time.perf_counter() - t1)
        return v, c

    values, valid, steep, sign_ok = [], [], False, True
    xs, us = probe_states(low, high, count)
    for x, u in zip(xs, us, strict=True):
        if lipschitz <= 0.0 and _guides(values, valid):
            break  # meaningful already: nothing to refute, and each call may cost ms
        y = np.clip(x + step * u, low, high)
        try:
            (vx, cx), (vy, cy) = at(x), at(y)
        except Exception as exc:  # noqa: BLE001 - a clearance() that fails is no guide
            if _raised_in_is_valid(checker, state):
                raise
            return ClearanceProbe(False, lipschitz > 0.0, f"clearance() raised "
                                  f"{type(exc).__name__}")
        for v, c in ((vx, cx), (vy, cy)):
            values.append(c)
            valid.append(v)
            if math.isfinite(c) and ((v and c < 0.0) or (not v and c > 0.0)):
                sign_ok = False
        if lipschitz > 0.0 and math.isfinite(cx) and math.isfinite(cy):
            moved = float(np.linalg.norm(y - x))
            if abs(cy - cx) > lipschitz * moved * (1.0 + LIPSCHITZ_SLACK) + 1e-12 * step:
                steep = True
    calls = len(values)
    cost = {"clearance_s": fastest[1] if calls else 0.0, "valid_s": fastest[0] if calls else 0.0,
            "calls": calls}
    values_arr = np.array(values)
    valid_arr = np.array(valid)
    refuted = lipschitz > 0.0
    if not np.all(np.isfinite(values_arr)):
        return ClearanceProbe(False, refuted, "not finite at every probe", **cost)
    if not np.any(values_arr[valid_arr] > 0.0):
        return ClearanceProbe(False, refuted, "not positive at any valid probe", **cost)
    if float(values_arr.max() - values_arr.min()) <= 1e-12 * max(1.0, abs(values_arr).max()):
        return ClearanceProbe(False, refuted, "the same at every probe", **cost)
    if lipschitz > 0.0 and not sign_ok:
        return ClearanceProbe(True, True, "its sign disagrees with isValid", **cost)
    if steep:
        return ClearanceProbe(True, True, f"changes faster than {lipschitz:g} x the distance "
                              "moved", **cost)
    return ClearanceProbe(True, False, "", **cost)


def _guides(values: list[float], valid: list[bool]) -> bool:
    """Whether the probes so far show a meaningful clearance: finite, positive at a valid
    probe, not the same everywhere."""
    if not values or not all(math.isfinite(c) for c in values):
        return False
    if not any(v and c > 0.0 for c, v in zip(values, valid, strict=True)):
        return False
    return max(values) - min(values) > 1e-12 * max(1.0, max(abs(c) for c in values))


def _raised_in_is_valid(checker, state) -> bool:
    """Whether ``isValid`` itself fails at ``state`` (a fault the probe must not hide)."""
    try:
        checker.isValid(state)
    except Exception:  # noqa: BLE001 - the caller re-raises the original
        return True
    return False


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
    seconds : float
        Their time (``time.perf_counter``).
    """

    def __init__(self, si: ob.SpaceInformation, limit: int = 200_000):
        self._checker = si.getStateValidityChecker()
        self._state = si.allocState()
        self._dim = si.getStateDimension()
        self._limit = int(limit)
        self._seen: dict[bytes, float] = {}
        self.calls = 0
        self.seconds = 0.0

    def raw(self, x) -> float:
        """The clearance at coordinates ``x`` (any sequence of floats), not remembered."""
        state = self._state
        for i in range(self._dim):
            state[i] = x[i]
        self.calls += 1
        t0 = time.perf_counter()
        c = float(self._checker.clearance(state))
        self.seconds += time.perf_counter() - t0
        return c

    def at(self, x: np.ndarray) -> float:
        """The clearance at the point ``x`` (a float array), remembered."""
        key = x.tobytes()
        c = self._seen.get(key)
        if c is None:
            if len(self._seen) >= self._limit:
                self._seen.clear()
            c = self._seen[key] = self.raw(x.tolist())
        return c


class ClearanceCertificate:
    """A segment certified by covering it with free balls of a Lipschitz clearance.

    With the bound ``|clearance(x) - clearance(y)| <= L |x - y|``, a state at clearance
    ``c`` has a free ball of radius ``c / L`` around it (module doc), so it covers the
    stretch of the segment within ``c / L`` of it (the clearances below are divided by
    ``L`` once, where they are read).  The ends are asked first; then,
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
        The clearance of a checker whose Lipschitz bound ``lipschitz`` is known.
    longest : float
        The space's longest valid segment (the validator's sample spacing).
    density : int
        Calls allowed per longest valid segment of the motion (a dense check's count).
    lipschitz : float
        ``L`` of the bound (1: a distance in the state space's own metric).

    Attributes
    ----------
    exhausted : int
        Segments refused because the covering ran out of calls.
    """

    def __init__(self, field: ClearanceField, longest: float, density: int,
                 lipschitz: float = 1.0):
        if not lipschitz > 0.0:
            raise ValueError(f"lipschitz must be positive, got {lipschitz}")
        self.field = field
        self._inv_l = 1.0 / float(lipschitz)
        self._longest = float(longest)
        self._density = int(density)
        # the balls of the last refused segment, for a retry from the same start
        self._last: RefusedBalls | None = None
        self.exhausted = 0

    @property
    def calls(self) -> int:
        """Clearance calls of the field (the environment's included when it shares it)."""
        return self.field.calls

    def __call__(self, a: np.ndarray, b: np.ndarray) -> bool:
        field, inv_l = self.field, self._inv_l
        c_a = field.at(a) * inv_l
        if not c_a > 0.0:
            return False
        d = b - a
        length = math.sqrt(float(d @ d))
        if c_a > length:  # b lies inside a's free ball
            return True
        last, self._last = self._last, None
        if last is None or last.start != a.tobytes():  # the common case: nothing known
            c_b = field.at(b) * inv_l
            if c_b > 0.0 and c_a + c_b > length:
                return True
            u = d / length
            ts, cs = [0.0, length], [c_a, c_b]
            if c_b > 0.0 and self._cover(a, u, length, [(c_a, length - c_b)], ts, cs):
                return True
            self._last = RefusedBalls(a.tobytes(), u, ts, cs)
            return False
        u = d / length
        covered: list[tuple[float, float]] = [(-c_a, c_a)]
        known = _along_ray(last, u, length)
        if known is None:
            return False
        covered += known
        ts, cs = [0.0], [c_a]
        if not any(lo < length < hi for lo, hi in covered):
            c_b = field.at(b) * inv_l
            ts.append(length)
            cs.append(c_b)
            if not c_b > 0.0:
                self._last = RefusedBalls(a.tobytes(), u, ts, cs)
                return False
            if c_a + c_b > length:
                return True
            covered.append((length - c_b, length + c_b))
        if self._cover(a, u, length, _uncovered(length, covered), ts, cs):
            return True
        self._last = RefusedBalls(a.tobytes(), u, ts, cs)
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
            c = field.raw([p + t * q for p, q in zip(a_list, u_list, strict=True)]) * self._inv_l
            ts.append(t)
            cs.append(c)
            if not c > 0.0:
                return False
            if t - c > lo:
                gaps.append((lo, t - c))
            if t + c < hi:
                gaps.append((t + c, hi))
        return True


@dataclass(frozen=True, eq=False)
class RefusedBalls:
    """The balls asked along a segment :class:`ClearanceCertificate` refused: its start (as
    bytes), unit direction, the positions along it and the clearances there (divided by
    ``L``)."""

    start: bytes
    direction: np.ndarray
    positions: list[float]
    clearances: list[float]


def _along_ray(last: RefusedBalls, u: np.ndarray, length: float
               ) -> list[tuple[float, float]] | None:
    """What a refused segment's balls say about a segment from the same start: the
    stretches its free balls
    cover, or None when one of its obstacle balls (clearance ``c < 0``: everything within
    ``-c`` of it is inside an obstacle) meets it.  Empty unless the two run along the same
    ray, as a shrunk retry of a blocked step does (§3.1.2)."""
    ts, cs = last.positions, last.clearances
    off = float(np.max(np.abs(u - last.direction)))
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


__all__ = ["NOT_PROBED", "ClearanceCertificate", "ClearanceField", "ClearanceProbe",
           "probe_clearance", "probe_states"]
