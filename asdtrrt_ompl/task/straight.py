"""Straight TCP-line segments of the task, and the bisection and certification of joint chords.

Straight segments (a1→c1, c2→a2, d→e): the TCP moves on the line between the two key poses
at the fixed key-pose orientation; IK per sample, the branch followed by nearest-solution
continuity (``q_ref``), samples added by bisection until every joint-space chord keeps the
TCP within :data:`STRAIGHT_TCP_TOL` of the line (and, carried, the pipe within
:data:`DENSIFY_TILT` of level); every chord is certified by the swept checker
(``CollisionChecker.check_motion``) of the line (:func:`~asdtrrt_ompl.task.segments.
segment_checker_name`: it exempts the line's contact from the clearance and keeps every
other pair's).  A chord that fails names the pair that comes closest and what it needs.

:func:`bisect_curve` and :func:`certify_chords` are shared with the densification of the
planned carried segments (:mod:`asdtrrt_ompl.task.planned`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from asdtrrt_ompl.collision.carry import pipe_tilt_batch
from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.collision.nearest import PairClearance, least_margin
from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.errors import SegmentError
from asdtrrt_ompl.task.segments import segment_checker_name

#: Tilt a joint chord of the densified carried path may reach at its midpoint.
DENSIFY_TILT = math.radians(0.1)
#: TCP deviation [m] of a straight segment's joint chord from the Cartesian line.
STRAIGHT_TCP_TOL = 0.002
#: Largest bisection depth of the densification.
MAX_DEPTH = 14


def straight_segment(world: World, name: str, q_start, q_goal, attached: bool
                     ) -> np.ndarray:
    """Joint waypoints of the TCP line q_start → q_goal at fixed orientation (module doc).

    Raises SegmentError if IK loses the line, the orientation differs, or a chord collides.
    """
    robot = world.robot
    checker = world.checker_named(segment_checker_name(name, attached))
    T0, T1 = robot.fk(q_start), robot.fk(q_goal)
    R = T0[:3, :3]
    if np.linalg.norm(R - T1[:3, :3]) > 1e-6:
        raise SegmentError(name, "the two key poses differ in orientation; a straight segment "
                                 "keeps it fixed")
    p0, p1 = T0[:3, 3], T1[:3, 3]
    axis = np.asarray(world.carry_axis)

    def solve(t: float, q_ref: np.ndarray) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = p0 + t * (p1 - p0)
        sols = robot.ik(T, q_ref=q_ref)
        if not sols:
            raise SegmentError(name, f"no IK solution on the line at {100 * t:.0f}%")
        return sols[0]

    def ok(qa, qb, t_mid, q_mid) -> bool:
        mid = 0.5 * (qa + qb)
        if np.max(np.abs(q_mid - mid)) > 0.2:      # branch change: refine
            return False
        p = robot.fk(mid)[:3, 3]
        if np.linalg.norm(p - (p0 + t_mid * (p1 - p0))) > STRAIGHT_TCP_TOL:
            return False
        return not attached or pipe_tilt_batch(robot, mid[None], axis)[0] <= DENSIFY_TILT

    qa = np.asarray(q_start, dtype=float)
    qb = np.asarray(q_goal, dtype=float)
    pts = bisect_curve(0.0, 1.0, qa, qb, lambda t, qr: solve(t, qr), ok)
    if np.max(np.abs(pts[-1] - qb)) > 1e-6:
        raise SegmentError(name, "the line ends on another IK branch than the key pose")
    pts[-1] = qb
    certify_chords(name, checker, pts)
    return pts


def bisect_curve(t0: float, t1: float, q0: np.ndarray, q1: np.ndarray,
                 solve: Callable[[float, np.ndarray], np.ndarray],
                 ok: Callable[[np.ndarray, np.ndarray, float, np.ndarray], bool]) -> np.ndarray:
    """Points of a curve at parameters in [t0, t1], bisected until ``ok`` holds per chord.

    ``solve(t, q_ref)`` is the curve's point at ``t`` (``q_ref`` the chord's start, for IK
    continuity); ``ok(qa, qb, t_mid, q_mid)`` accepts a chord.  At :data:`MAX_DEPTH` a chord
    is accepted as it is.
    """
    out = [q0]
    stack = [(t0, t1, q0, q1, 0)]
    while stack:
        a, b, qa, qb, depth = stack.pop()
        m = 0.5 * (a + b)
        qm = solve(m, qa)
        if depth >= MAX_DEPTH or ok(qa, qb, m, qm):
            out.append(qb)
            continue
        stack.append((m, b, qm, qb, depth + 1))
        stack.append((a, m, qa, qm, depth + 1))
    return np.array(out)


#: Samples of a failed chord looked at to say which pair comes closest.
WHY_SAMPLES = 24


def certify_chords(name: str, checker: CollisionChecker, pts: np.ndarray) -> None:
    """Swept check of every joint chord of ``pts``; raises SegmentError naming the first bad
    one and the pair that comes closest on it (:func:`chord_failure`)."""
    for i in range(len(pts) - 1):
        if not checker.check_motion(pts[i], pts[i + 1]):
            raise SegmentError(name, f"joint chord {i} of {len(pts) - 1}: "
                               + chord_failure(checker, pts[i], pts[i + 1]))


def least_on_chords(checker: CollisionChecker, pts: np.ndarray,
                    samples: int = WHY_SAMPLES) -> PairClearance | None:
    """The pair with the least margin over ``samples`` + 1 configurations on each chord of
    ``pts`` (exact distances; None without pairs)."""
    worst = None
    for qa, qb in zip(pts[:-1], pts[1:], strict=True):
        for t in np.linspace(0.0, 1.0, samples + 1):
            p = least_margin(checker, qa + t * (qb - qa))
            if p is not None and (worst is None or p.margin < worst.margin):
                worst = p
    return worst


def chord_failure(checker: CollisionChecker, qa: np.ndarray, qb: np.ndarray) -> str:
    """Why the chord qa -> qb failed its swept check: the pair with the least margin over
    :data:`WHY_SAMPLES` + 1 configurations on it (exact distances), and what it needs."""
    for t in np.linspace(0.0, 1.0, WHY_SAMPLES + 1):
        if not checker.in_limits(qa + t * (qb - qa)):
            return f"leaves the joint limits at {100 * t:.0f}%"
    worst = least_on_chords(checker, np.stack([qa, qb]))
    if worst is None:
        return "not collision-free (swept check)"
    needs = checker.clearances.describe(worst.body, worst.obstacle, worst.self_pair)
    if worst.distance <= 0.0:
        return f"{worst.body} collides with {worst.obstacle} ({needs})"
    if worst.margin <= checker.tolerance:
        return f"{worst.body} comes {worst.distance * 1000:.0f} mm from {worst.obstacle} ({needs})"
    return (f"{worst.body} comes {worst.distance * 1000:.0f} mm from {worst.obstacle} ({needs}), "
            "closer between the samples (swept check)")


__all__ = ["DENSIFY_TILT", "MAX_DEPTH", "STRAIGHT_TCP_TOL", "WHY_SAMPLES", "bisect_curve",
           "certify_chords", "chord_failure", "least_on_chords", "straight_segment"]
