"""Cuts: shorten a valid path by straight motions that pass the full check.

AS-DTRRT cuts its first solution (the corner cutting of §3.1.2, in none of the paper's
equations: it turns the raw dual-tree path into a short one), and :func:`shorten` cuts any
other planner's path the same way, so that every planner of a comparison can get it.

The cutting, on a polyline ``p_0 … p_n`` whose segments are all valid motions:

a. **Jumps** (:func:`jump_cut`): from each kept node, jump to the path's end if the motion
   there is free, else to the node a bisection over the later nodes finds free (O(log n)
   checks per kept node; a full scan pays up to n long checks, each as costly as its length
   under a swept validator).
b. Up to ``rounds`` rounds of **cuts at the corners** (:func:`cut_round`): a vertex ``v``
   between ``p`` and ``n`` is dropped when ``p -> n`` is free, otherwise replaced by the
   deepest free cut ``a = v + t (p - v)``, ``b = v + t (n - v)`` (``t`` bisected
   :data:`CUT_BISECTIONS` times).  The cut points lie on the path's segments, so the path
   can tighten around obstacle corners that no node sits on.  Vertices whose removal would
   gain less than :data:`CUT_MIN_GAIN` × ``step`` are skipped, and rounds stop when one
   gains nothing.  Where the cheap check samples motions (OMPL's discrete validator, the
   arm's sampled configurations), the deepest accepted cut is the one that slips between
   samples past a corner (or grazes what the swept certificate refuses), so cuts back off by
   :attr:`~asdtrrt_ompl.planners.motion_checks.MotionChecks.margin`; a cheap check that
   judges whole motions needs none.
c. The pieces a cut leaves of the old segments (``p -> a``, ``b -> n``) lie on checked
   motions: where the checks cover whole motions they are known checked (a discrete
   validator's new end state checked once); any other final segment not checked exactly as
   it stands is checked once at the end, and if one fails, the result of (a) is returned.

Every motion goes through one :class:`~asdtrrt_ompl.planners.motion_checks.MotionChecks`
(lazy or eager, :func:`checked_cut`), so none is checked twice.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.ompl_bridge.convert import make_path, path_values
from asdtrrt_ompl.planners.clearance import NOT_PROBED, probe_clearance
from asdtrrt_ompl.planners.motion_checks import CHEAP, MotionChecks, motion_checks

#: Bisection steps of the cut depth ``t`` per vertex in one round of corner cuts.
CUT_BISECTIONS = 4

#: A vertex is only cut when dropping it would shorten the path by this fraction of the step.
CUT_MIN_GAIN = 0.025

#: The step of :func:`shorten` when none is given (its cuts skip vertices gaining less
#: than :data:`CUT_MIN_GAIN` of it): this fraction of the space's maximum extent.
DEFAULT_STEP_FRACTION = 0.05

#: Lazy cutting: cuts of the raw path decided by the cheap check, each tried at the full
#: level, before the service turns eager and the raw path is cut with full checks only.
LAZY_REPAIRS = 4


@dataclass(frozen=True)
class CutResult:
    """Outcome of :func:`checked_cut`: the path, or the raw edge that failed.

    ``path`` is the polyline with every motion fully checked, or None when a raw edge failed
    (``failed_edge``: the index ``k`` of ``pts[k] -> pts[k+1]``) or ``stop()`` turned true;
    ``repairs`` counts the cuts whose full check failed (and 1 for a failed raw edge).
    """

    path: np.ndarray | None
    failed_edge: int | None = None
    repairs: int = 0


def checked_cut(pts: np.ndarray, checks: MotionChecks, step: float,
                stop: Callable[[], bool], *, rounds: int = 3, cut: bool = True,
                given: bool = False) -> CutResult:
    """Cut ``pts`` and return a polyline whose every motion passed the full check.

    Eager (``checks.lazy`` off) this is :func:`cut_path`, every cut fully checked.  Lazy,
    up to :data:`LAZY_REPAIRS` times: cut with the cheap check, then fully check the cut
    path (what the cheap checks covered is not checked again); a motion that fails is
    remembered as blocked, so the next cut avoids it.  Then the raw path's own edges are
    fully checked, ``checks`` turns eager and the raw path is cut with full checks.  A raw
    edge that fails ends it: ``failed_edge`` says which, so a planner can prune its tree
    there and search on.  ``given``: ``pts`` is another planner's returned path, its
    motions taken as fully checked (:meth:`MotionChecks.remember_given`).  With
    ``cut=False`` the raw path is only fully checked, not cut.
    """
    edges = list(zip(pts[:-1], pts[1:], strict=True))
    for a, b in edges:
        if given:
            checks.remember_given(a, b)
        else:
            checks.remember(a, b, CHEAP)
    repairs = 0
    if cut and checks.lazy:
        raw_edges = {a.tobytes() + b.tobytes(): k for k, (a, b) in enumerate(edges)}
        for _ in range(LAZY_REPAIRS):
            candidate = cut_path(pts, checks, step, stop, rounds)
            failed = _first_failing_full(candidate, checks, stop)
            if failed is None:
                return CutResult(candidate, repairs=repairs)
            repairs += 1
            if stop():
                return CutResult(None, repairs=repairs)
            if failed in raw_edges:  # a raw edge failed: no cut of this raw path can do
                return CutResult(None, failed_edge=raw_edges[failed], repairs=repairs)
    if checks.lazy:
        for k, (a, b) in enumerate(edges):
            if stop():
                return CutResult(None, repairs=repairs)
            if not checks.full(a, b):
                return CutResult(None, failed_edge=k, repairs=repairs + 1)
        checks.lazy = False  # the raw path holds: from here on every cut is fully checked
    return CutResult(cut_path(pts, checks, step, stop, rounds) if cut else pts,
                     repairs=repairs)


def _first_failing_full(path: np.ndarray, checks: MotionChecks, stop: Callable[[], bool]
                        ) -> bytes | None:
    """The key (``a.tobytes() + b.tobytes()``) of the first motion of ``path`` that fails
    its full check, or None when all pass (also the key of the motion where ``stop()``
    turned true)."""
    for a, b in zip(path[:-1], path[1:], strict=True):
        if stop() or not checks.full(a, b):
            return a.tobytes() + b.tobytes()
    return None


def polyline_length(pts: np.ndarray) -> float:
    """Euclidean length of a polyline (K, D)."""
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0


def _dist(a: np.ndarray, b: np.ndarray) -> float:
    d = a - b
    return math.sqrt(float(d @ d))


def cut_path(pts: np.ndarray, checks: MotionChecks, step: float, stop: Callable[[], bool],
             rounds: int = 3) -> np.ndarray:
    """The cut polyline of ``pts`` (module docstring, steps a-c).

    ``pts``' own segments must be valid motions (they are remembered as such).  Every cut
    is asked of ``checks`` (its cheap check where lazy, its full check where eager) and
    backs off by ``checks.margin`` (see :func:`cut_round`).  When ``stop()`` turns true
    midway the best checked polyline so far is returned.
    """
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        checks.remember(a, b, CHEAP)
    pts = jump_cut(pts, checks, stop)
    checked = pts
    for _ in range(rounds):
        if len(pts) < 3 or stop():
            break
        before = polyline_length(pts)
        pts = cut_round(pts, checks, step, stop, checks.margin, checks)
        if polyline_length(pts) >= before - 1e-9 * max(before, 1.0):
            break
    if pts is checked:
        return pts
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        if stop() or not checks(a, b):
            return checked
    return pts


def jump_cut(pts: np.ndarray, free: Callable[[np.ndarray, np.ndarray], bool],
             stop: Callable[[], bool]) -> np.ndarray:
    """The nodes of ``pts`` kept by jumping from each kept node to a later node it reaches
    by a ``free`` motion, that node found by bisection (module docstring, step a).

    Freedom along a path is not monotone, so the node jumped to is far, not always the
    farthest; the corner cuts that follow tighten the rest.
    """
    keep = [0]
    i, last = 0, len(pts) - 1
    while i < last:
        lo, hi = i + 1, last
        if stop():
            hi = lo  # keep the rest of the path: its own, checked segments
        elif free(pts[i], pts[hi]):
            lo = hi
        while hi - lo > 1 and not stop():
            mid = (lo + hi) // 2
            if free(pts[i], pts[mid]):
                lo = mid
            else:
                hi = mid
        keep.append(lo)
        i = lo
    return pts[keep]


def cut_round(pts: np.ndarray, free: Callable[[np.ndarray, np.ndarray], bool], step: float,
              stop: Callable[[], bool], margin: float = 0.0,
              checks: MotionChecks | None = None) -> np.ndarray:
    """One pass over the interior vertices (module docstring, step b).

    With a sampling validator the deepest accepted cut is the one that slips between the
    samples past an obstacle's corner: the bisection drives the cut exactly there.  So with
    ``margin > 0`` the accepted depth is backed off until the cut lies ``margin`` nearer
    the vertex (its chord moves by ``margin`` toward ``v``), and that cut is checked again.
    The pieces a cut leaves of the two old segments are handed to ``checks``
    (:meth:`~asdtrrt_ompl.planners.motion_checks.MotionChecks.add_piece`), which knows them
    checked where its checks cover whole motions.
    """
    out = list(pts)
    min_gain = CUT_MIN_GAIN * step
    j = 1
    while j < len(out) - 1 and not stop():
        a0, v, b0 = out[j - 1], out[j], out[j + 1]
        if _dist(a0, v) + _dist(v, b0) - _dist(a0, b0) < min_gain:
            j += 1  # nearly straight: even dropping the vertex would gain too little
            continue
        if free(a0, b0):
            del out[j]
            continue
        lo, hi = 0.0, 1.0
        for _ in range(CUT_BISECTIONS):
            t = 0.5 * (lo + hi)
            if free(v + t * (a0 - v), v + t * (b0 - v)):
                lo = t
            else:
                hi = t
        if lo > 0.0 and margin > 0.0:
            lo = _backed_off(a0, v, b0, lo, margin)
            if lo > 0.0 and not free(v + lo * (a0 - v), v + lo * (b0 - v)):
                lo = 0.0
        if lo > 0.0:
            cut_a, cut_b = v + lo * (a0 - v), v + lo * (b0 - v)
            if checks is not None:
                checks.add_piece(a0, cut_a, a0, v)
                checks.add_piece(b0, cut_b, b0, v)
            out[j : j + 1] = [cut_a, cut_b]
            j += 2
        else:
            j += 1
    return np.array(out)


def _backed_off(a0: np.ndarray, v: np.ndarray, b0: np.ndarray, t: float, margin: float) -> float:
    """The cut depth whose chord lies ``margin`` nearer ``v`` than the chord at depth ``t``.

    The chord from ``v + t (a0 - v)`` to ``v + t (b0 - v)`` is parallel to ``a0 -> b0`` at
    ``t h`` from ``v``, ``h`` the distance from ``v`` to that line.
    """
    u, w = a0 - v, b0 - v
    base = w - u
    nb = float(base @ base)
    if nb <= 0.0:
        return 0.0
    h = math.sqrt(max(float(u @ u) - float(u @ base) ** 2 / nb, 0.0))
    return max(0.0, t - margin / h) if h > 0.0 else 0.0


def shorten(si: ob.SpaceInformation, path: og.PathGeometric, ptc=None, *,
            time_budget: float | None = None, step: float | None = None,
            rounds: int = 3, lazy: bool = True, clearance_lipschitz: float = 0.0
            ) -> og.PathGeometric:
    """Cut another planner's ``path`` (a valid path in a real-vector space).

    The same cuts as AS-DTRRT's, every new motion accepted by ``si.checkMotion``.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Whose motion validator judges every cut (the swept certificate on the arm).
    path : ompl.geometric.PathGeometric
        A valid path (its motions pass ``si.checkMotion``); it is not modified.
    ptc : ompl.base.PlannerTerminationCondition or callable, optional
        Stops the cutting early when it returns true (the best fully checked path so far is
        returned).
    time_budget : float, optional
        Seconds the cutting may take (measured with ``time.perf_counter``; a check in
        progress finishes, so the overrun is at most one motion check).
    step : float, optional
        Length scale of the cuts (vertices gaining less than 2.5 % of it are kept); default
        5 % of the space's maximum extent.
    rounds : int
        Rounds of corner cuts after the jumps.
    lazy : bool
        Decide cuts with the cheap check (the arm's sampled configurations, the validator's own
        samples) and fully check only the result (:func:`checked_cut`).
    clearance_lipschitz : float
        A Lipschitz bound of the validity checker's ``clearance()`` in the state space's
        metric, which makes it the cheap check (:mod:`~asdtrrt_ompl.planners.clearance`);
        0: no bound known, ``clearance()`` is not called.

    Returns
    -------
    ompl.geometric.PathGeometric
        A new path, no longer than ``path``, every motion accepted by ``si.checkMotion``
        (``path`` itself, copied, when the budget ends before a shorter one is checked).
    """
    dim = si.getStateDimension()
    pts = path_values(path, dim)
    if len(pts) < 3:
        return make_path(si, pts)
    deadline = None if time_budget is None else time.perf_counter() + float(time_budget)

    def stop() -> bool:
        if deadline is not None and time.perf_counter() >= deadline:
            return True
        return bool(ptc()) if ptc is not None else False

    scale = step if step is not None else DEFAULT_STEP_FRACTION * si.getMaximumExtent()
    probe = probe_clearance(si, clearance_lipschitz) if clearance_lipschitz > 0 else NOT_PROBED
    checks = motion_checks(si, lazy, probe=probe, clearance_lipschitz=clearance_lipschitz)
    result = checked_cut(pts, checks, scale, stop, rounds=rounds, given=True)
    return make_path(si, result.path if result.path is not None else pts)
