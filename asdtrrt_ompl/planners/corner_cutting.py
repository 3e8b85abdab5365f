"""Corner cutting: shorten a valid path by straight shortcuts that the motion validator accepts.

AS-DTRRT cuts the corners of its first solution (this is not in the paper: it is what turns
the raw dual-tree path into a short one), and :func:`shorten` offers the same
post-processing for any planner's path, so that every planner of a comparison can get it.

The cutting, on a polyline ``p_0 … p_n`` whose segments are all valid motions:

a. **A far visible node**: from each kept node, jump to the path's end if the motion there
   is valid, else to the node a bisection over the later nodes finds visible (O(log n)
   checks per kept node; a full scan pays up to n long checks, each as costly as its length
   under a swept validator).
b. Up to ``rounds`` rounds of **cuts at the corners**: a vertex ``v`` between ``p`` and ``n``
   is dropped when ``p`` sees ``n``, otherwise replaced by the deepest visible cut
   ``a = v + t (p - v)``, ``b = v + t (n - v)`` (``t`` bisected :data:`CUT_BISECTIONS` times).
   The cut points lie on the path's segments, so the path can tighten around obstacle
   corners that no node sits on.  Vertices whose removal would gain less than
   :data:`CUT_MIN_GAIN` × ``step`` are skipped, and rounds stop when one gains nothing.
   With a validator that samples motions (OMPL's discrete one), the deepest accepted cut is
   the one that slips between samples past a corner, so cuts are backed off by one sample
   spacing (:attr:`~asdtrrt_ompl.planners.motion_checks.Levels.margin`), and so are cuts
   decided by the arm's sampling pre-check (the deepest one grazes what the swept
   certificate refuses); a cheap check that judges whole motions needs none.
c. The pieces a cut leaves of the old segments (``p -> a``, ``b -> n``) lie on checked
   motions: where the checks cover whole motions they are known checked (a discrete
   validator's new end state checked once); any other final segment not checked exactly as
   it stands is checked once at the end, and if one fails, the result of (a) is returned.

Every motion goes through one :class:`~asdtrrt_ompl.planners.motion_checks.MotionChecks`
(lazy or eager), so none is checked twice.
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
from asdtrrt_ompl.planners.motion_checks import CHEAP, FULL, MotionChecks, motion_checks

#: Bisection steps of the cut depth ``t`` per vertex in one corner-cutting round.
CUT_BISECTIONS = 4

#: A vertex is only cut when dropping it would shorten the path by this fraction of the step.
CUT_MIN_GAIN = 0.025

#: The step of :func:`shorten` when none is given (its cuts skip vertices gaining less
#: than :data:`CUT_MIN_GAIN` of it): this fraction of the space's maximum extent.
DEFAULT_STEP_FRACTION = 0.05

#: Lazy certification: re-cuts of the raw path after a cut motion failed its full check,
#: before the raw path's own edges are certified and cut with full checks only.
LAZY_REPAIRS = 4


@dataclass(frozen=True)
class CutResult:
    """Outcome of :func:`certified_cut`.

    Attributes
    ----------
    path : numpy.ndarray or None
        The polyline, every motion fully checked; None when a raw edge failed.
    failed_edge : int or None
        Index ``k`` of the raw edge ``pts[k] -> pts[k+1]`` that failed its full check.
    repairs : int
        Re-cuts made after failed certifications (and 1 for a failed raw edge).
    """

    path: np.ndarray | None
    failed_edge: int | None = None
    repairs: int = 0


def certified_cut(pts: np.ndarray, checks: MotionChecks, step: float,
                  stop: Callable[[], bool], *, rounds: int = 3, cut: bool = True,
                  raw_certified: bool = False) -> CutResult:
    """Corner-cut ``pts`` and return a polyline whose every motion passed the full check.

    Eager (``checks.lazy`` off) this is :func:`cut_corners` with full checks.  Lazy: the
    cut path's motions were only checked cheaply, so they are certified now (what their
    cheap checks covered is not checked again); one that fails is remembered as blocked and
    the raw path is cut again (at most :data:`LAZY_REPAIRS` times); then the raw path's own
    edges are certified and it is cut with full checks only.  A raw edge that fails ends
    it: ``failed_edge`` says which, so a planner can prune its tree there and search on.
    With ``raw_certified`` the raw edges count as certified (another planner's path,
    already checked).  ``stop()`` turning true before the path is certified gives
    ``path=None``.  With ``cut=False`` the raw path is only certified, not cut.
    """
    def cutter(full: bool) -> np.ndarray:
        if not cut:
            return pts
        return cut_corners(pts, checks, step, stop, rounds, full=full)

    for a, b in zip(pts[:-1], pts[1:], strict=True):
        checks.remember(a, b, FULL if raw_certified else CHEAP, given=raw_certified)
    if not checks.lazy:
        return CutResult(cutter(True))
    raw_edges = {a.tobytes() + b.tobytes(): k
                 for k, (a, b) in enumerate(zip(pts[:-1], pts[1:], strict=True))}
    repairs = 0
    if cut:
        for _ in range(LAZY_REPAIRS):
            candidate = cutter(False)
            failed = _first_uncertified(candidate, checks, stop)
            if failed is None:
                return CutResult(candidate, repairs=repairs)
            repairs += 1
            if stop():
                return CutResult(None, repairs=repairs)
            edge = raw_edges.get(failed)
            if edge is not None:  # a raw edge failed: no cut of this raw path can do
                return CutResult(None, failed_edge=edge, repairs=repairs)
    for k, (a, b) in enumerate(zip(pts[:-1], pts[1:], strict=True)):
        if stop():
            return CutResult(None, repairs=repairs)
        if not checks.certify(a, b):
            return CutResult(None, failed_edge=k, repairs=repairs + 1)
    return CutResult(cutter(True), repairs=repairs)


def _first_uncertified(path: np.ndarray, checks: MotionChecks, stop: Callable[[], bool]
                       ) -> bytes | None:
    """The key (``a.tobytes() + b.tobytes()``) of the first motion of ``path`` that fails
    its full check, or None when all pass (also the key of the motion where ``stop()``
    turned true)."""
    for a, b in zip(path[:-1], path[1:], strict=True):
        if stop() or not checks.certify(a, b):
            return a.tobytes() + b.tobytes()
    return None


def polyline_length(pts: np.ndarray) -> float:
    """Euclidean length of a polyline (K, D)."""
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0


def _dist(a: np.ndarray, b: np.ndarray) -> float:
    d = a - b
    return math.sqrt(float(d @ d))


def cut_corners(pts: np.ndarray, checks: MotionChecks, step: float, stop: Callable[[], bool],
                rounds: int = 3, *, full: bool = False) -> np.ndarray:
    """The corner-cut polyline of ``pts`` (module docstring, steps a-c).

    ``pts``' own segments must be valid motions (they are remembered as such).  Shortcuts
    are asked of ``checks`` (its cheap check where lazy), or of its full check with
    ``full``; every cut backs off by ``checks.margin`` (see :func:`cut_round`).  When
    ``stop()`` turns true midway the best fully checked polyline so far is returned.
    """
    visible = checks.full if full else checks
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        checks.remember(a, b, CHEAP)
    pts = farthest_visible(pts, visible, stop)
    checked = pts
    for _ in range(rounds):
        if len(pts) < 3 or stop():
            break
        before = polyline_length(pts)
        pts = cut_round(pts, visible, step, stop, checks.margin, checks)
        if polyline_length(pts) >= before - 1e-9 * max(before, 1.0):
            break
    if pts is checked:
        return pts
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        if stop() or not visible(a, b):
            return checked
    return pts


def farthest_visible(pts: np.ndarray, visible: Callable[[np.ndarray, np.ndarray], bool],
                     stop: Callable[[], bool]) -> np.ndarray:
    """From each kept node, jump to a far later node it sees (module docstring, step a).

    Visibility along a path is not monotone, so the jump is to a far visible node, not
    always the farthest; the corner cuts that follow tighten the rest.
    """
    keep = [0]
    i, last = 0, len(pts) - 1
    while i < last:
        lo, hi = i + 1, last
        if stop():
            hi = lo  # keep the rest of the path: its own, checked segments
        elif visible(pts[i], pts[hi]):
            lo = hi
        while hi - lo > 1 and not stop():
            mid = (lo + hi) // 2
            if visible(pts[i], pts[mid]):
                lo = mid
            else:
                hi = mid
        keep.append(lo)
        i = lo
    return pts[keep]


def cut_round(pts: np.ndarray, visible: Callable[[np.ndarray, np.ndarray], bool], step: float,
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
        if visible(a0, b0):
            del out[j]
            continue
        lo, hi = 0.0, 1.0
        for _ in range(CUT_BISECTIONS):
            t = 0.5 * (lo + hi)
            if visible(v + t * (a0 - v), v + t * (b0 - v)):
                lo = t
            else:
                hi = t
        if lo > 0.0 and margin > 0.0:
            lo = _backed_off(a0, v, b0, lo, margin)
            if lo > 0.0 and not visible(v + lo * (a0 - v), v + lo * (b0 - v)):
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
    """Corner-cut ``path`` (a valid path in a real-vector space) with ``si.checkMotion``.

    The same cutting as AS-DTRRT's, for any planner's path.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Whose motion validator judges every shortcut (the swept certificate on the arm).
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
        Rounds of corner cuts after the far-visible-node pass.
    lazy : bool
        Decide shortcuts with the cheap check (the arm's pre-check, the validator's own
        samples) and fully check only the result (:func:`certified_cut`).
    clearance_lipschitz : float
        A Lipschitz bound of the validity checker's ``clearance()`` in the state space's
        metric, which lets it certify motions (:mod:`~asdtrrt_ompl.planners.clearance`);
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
    result = certified_cut(pts, checks, scale, stop, rounds=rounds, raw_certified=True)
    return make_path(si, result.path if result.path is not None else pts)
