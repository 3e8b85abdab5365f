"""A staggered quintic retimer: the paper's "linkage mode" (§4.2), joints moving in turns.

The paper explains the oscillating joint velocity curves of its Fig 17 by its robot's
linkage mode: "not all six axes can move simultaneously, which causes the velocity of the
joint axes to start and stop frequently".  :func:`retime_staggered` makes that motion: every
segment between consecutive waypoints is split into phases, one per group of joints (in
the order of ``groups``); in a phase only that group moves, rest to rest, along the
quintic of eqs (19)-(20), as short as its joints' limits allow
(:func:`~asdtrrt_ompl.trajectory.quintic.quintic_segment_duration`).  Groups whose joints do
not move in a segment take no phase.

Collision check.  A staggered segment does not follow the straight joint-space chord the
planner checked: it runs along a staircase of chords, ``a -> c1 -> c2 -> ... -> b``, each
moving one group.  Each phase is itself a straight chord (its joints share one scalar
quintic profile), so the actual motion is checked exactly by checking those chords, with
the caller's ``motion_ok(qa, qb)`` (the swept-motion certificate of the segment's checker,
say, plus the pipe-tilt test while carrying).  A segment with a phase that fails moves all
its joints at once instead — one quintic on the planner's own chord, which needs no new
check (as :func:`~asdtrrt_ompl.trajectory.quintic.retime_quintic`) — and is counted in the
:class:`StaggerReport`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.trajectory.quintic import quintic_segment_duration
from asdtrrt_ompl.trajectory.trajectory import (
    Trajectory,
    constant_trajectory,
    retimer_inputs,
)

#: Displacements at or below this (rad or m) do not move a group (no phase for it).
STILL = 1e-12


@dataclass(frozen=True)
class StaggerReport:
    """How the segments were moved.

    Attributes
    ----------
    segments : int
        Segments between distinct waypoints.
    staggered : int
        Segments moved in phases.
    fallback : tuple of int
        Indices of segments whose staggered motion failed ``motion_ok`` and which move all
        their joints at once along the planner's chord.
    phases : int
        Phases (polynomial pieces) of the trajectory.
    checks : int
        Calls of ``motion_ok``.
    """

    segments: int
    staggered: int
    fallback: tuple[int, ...]
    phases: int
    checks: int


def check_groups(groups: Sequence[Sequence[int]], dof: int) -> tuple[tuple[int, ...], ...]:
    """``groups`` as tuples; ValueError unless they partition the joints ``0 .. dof-1``."""
    out = tuple(tuple(int(j) for j in g) for g in groups)
    flat = [j for g in out for j in g]
    if any(not g for g in out) or sorted(flat) != list(range(dof)):
        raise ValueError(f"groups must split the joints 0..{dof - 1} into non-empty groups, "
                         f"each joint in exactly one; got {list(map(list, out))}")
    return out


def staggered_corners(a: np.ndarray, b: np.ndarray,
                      groups: Sequence[Sequence[int]]) -> np.ndarray:
    """The staircase ``a, c1, ..., b`` of one segment: each row moves one more group to ``b``
    (groups that do not move are skipped)."""
    corners = [np.array(a, dtype=float)]
    for g in groups:
        idx = list(g)
        if np.max(np.abs(b[idx] - corners[-1][idx])) <= STILL:
            continue
        c = corners[-1].copy()
        c[idx] = b[idx]
        corners.append(c)
    if len(corners) == 1:
        corners.append(np.array(b, dtype=float))
    return np.array(corners)


def retime_staggered(waypoints, v_max, a_max, groups: Sequence[Sequence[int]] | None = None,
                     motion_ok: Callable[[np.ndarray, np.ndarray], bool] | None = None
                     ) -> tuple[Trajectory, StaggerReport]:
    """Retime ``waypoints`` in linkage mode (module docstring).

    Parameters
    ----------
    waypoints, v_max, a_max
        As :func:`~asdtrrt_ompl.trajectory.quintic.retime_quintic`.
    groups : sequence of sequences of int, optional
        The joints that move together, in the order they move; they must partition the
        joints.  Default: every joint alone, in index order.
    motion_ok : callable, optional
        ``motion_ok(qa, qb) -> bool`` for a straight joint chord; None accepts every chord
        (for limits-only studies: the motion is then not collision-checked).

    Returns
    -------
    (Trajectory, StaggerReport)
        The trajectory's pieces are the phases; ``knot_times`` gives the arrival at every
        given waypoint, ``segment_times`` is ``[0, T]``.
    """
    w, rep, v, a = retimer_inputs(waypoints, v_max, a_max)
    dof = w.shape[1]
    groups = check_groups(groups if groups is not None else [(j,) for j in range(dof)], dof)
    if w.shape[0] == 1:
        return (constant_trajectory(w[0], rep.size, "quintic-staggered"),
                StaggerReport(0, 0, (), 1, 0))
    starts, disps, arrivals, fallback = [], [], [0], []
    checks = 0
    for k in range(w.shape[0] - 1):
        corners = staggered_corners(w[k], w[k + 1], groups)
        ok = True
        if len(corners) > 2 and motion_ok is not None:
            for qa, qb in zip(corners[:-1], corners[1:], strict=True):
                checks += 1
                if not motion_ok(qa, qb):
                    ok = False
                    break
        if not ok:
            fallback.append(k)
            corners = w[k:k + 2]
        starts.extend(corners[:-1])
        disps.extend(np.diff(corners, axis=0))
        arrivals.append(len(disps))
    starts, disps = np.array(starts), np.array(disps)
    durations = np.array([quintic_segment_duration(d, v, a) for d in disps])
    c = np.zeros((len(disps), 6, dof))
    c[:, 0, :] = starts
    c[:, 3, :] = 10.0 * disps / durations[:, None] ** 3
    c[:, 4, :] = -15.0 * disps / durations[:, None] ** 4
    c[:, 5, :] = 6.0 * disps / durations[:, None] ** 5
    bp = np.concatenate([[0.0], np.cumsum(durations)])
    traj = Trajectory(breakpoints=bp, coefficients=c, knot_times=bp[np.array(arrivals)][rep],
                      segment_times=np.array([0.0, bp[-1]]), method="quintic-staggered")
    n_seg = w.shape[0] - 1
    return traj, StaggerReport(n_seg, n_seg - len(fallback), tuple(fallback), len(disps),
                               checks)


__all__ = ["STILL", "StaggerReport", "check_groups", "retime_staggered", "staggered_corners"]
