"""The Monte Carlo workspace of the arm, with and without the carried pipe (paper §2.4, Fig 5).

The paper samples 10,000 end points from random joint values within limits (cyan in Fig 5)
and, once the pipe is grasped, the points the TCP can reach while the pipe is held as it is
carried (red).  Here the pipe constraint is that of the task: the pipe axis (the TCP's x)
is horizontal and parallel to the carry axis (the roadway axis, world x), at any roll phi
about it.  Such configurations have measure zero among random joint vectors, so they are
sampled directly: (q1, q2, q3) uniform within limits, phi uniform in [-pi, pi), and the
spherical wrist solved in closed form (eqs (4)-(6)) for the orientation
``pipe_level_rotation(phi)``; samples whose wrist has no solution within limits are
dropped.  Positions are in metres (world frame).  The CSV and the Fig 5 picture are
written by :mod:`asdtrrt_ompl.outputs.workspace_plot`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.model.kinematics import pipe_level_rotation
from asdtrrt_ompl.model.robot import Robot


@dataclass(frozen=True)
class WorkspaceSamples:
    """Accepted samples: TCP positions (n x 3, m, world) and their joints (n x 6)."""

    points: np.ndarray
    joints: np.ndarray
    pipe_constraint: bool
    attempts: int


def sample_workspace(robot: Robot, n: int, rng: np.random.Generator, pipe_constraint: bool,
                     *, carry_axis: Sequence[float] = (1.0, 0.0, 0.0),
                     accept: Callable[[np.ndarray], bool] | None = None,
                     max_attempts: int | None = None) -> WorkspaceSamples:
    """Monte Carlo sample of the TCP workspace (Fig 5).

    Parameters
    ----------
    robot : Robot
    n : int
        Number of points to return.
    rng : numpy.random.Generator
        The only source of randomness (reproducible runs).
    pipe_constraint : bool
        False: joints uniform within limits.  True: pipe level and along ``carry_axis``
        (see the module docstring); one wrist branch is drawn at random when both fit.
    carry_axis : sequence of 3 floats
        Horizontal pipe direction under the constraint (the roadway axis by default).
    accept : callable, optional
        Extra filter on a joint vector (e.g. a self-collision check); rejected samples
        count as attempts.
    max_attempts : int, optional
        Give up (RuntimeError) after this many candidate samples; default ``100 n``.

    Returns
    -------
    WorkspaceSamples
    """
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    max_attempts = 100 * max(n, 1) if max_attempts is None else max_attempts
    lo, hi = robot.lower, robot.upper
    kept: list[np.ndarray] = []
    attempts = 0
    batch = max(64, n)
    while len(kept) < n:
        if attempts >= max_attempts:
            raise RuntimeError(f"only {len(kept)} of {n} workspace samples accepted after "
                               f"{attempts} attempts")
        m = min(batch, max_attempts - attempts)
        attempts += m
        if not pipe_constraint:
            cand = rng.uniform(lo, hi, size=(m, 6))
        else:
            q123 = rng.uniform(lo[:3], hi[:3], size=(m, 3))
            phi = rng.uniform(-math.pi, math.pi, size=m)
            pick = rng.random(m)
            cand = []
            for a, f, u in zip(q123, phi, pick, strict=True):
                wrists = robot.wrist_for_orientation(a, pipe_level_rotation(f, carry_axis))
                if wrists:
                    cand.append(np.concatenate([a, wrists[int(u * len(wrists))]]))
            cand = np.array(cand).reshape(-1, 6)
        if accept is not None:
            cand = [q for q in cand if accept(q)]
        kept.extend(cand)
    joints = np.array(kept[:n]).reshape(-1, 6)
    points = robot.fk_batch(joints)[:, :3, 3] if n else np.zeros((0, 3))
    return WorkspaceSamples(points=points, joints=joints, pipe_constraint=pipe_constraint,
                            attempts=attempts)


def pipe_axis_segment(robot: Robot, q: Sequence[float]) -> np.ndarray:
    """End points (2 x 3, m) of the pipe's central axis at ``q`` (the green line of Fig 5)."""
    if robot.pipe is None:
        raise ValueError("robot has no pipe")
    T = robot.fk(q)
    half = 0.5 * robot.pipe.length * T[:3, 0]
    return np.stack([T[:3, 3] - half, T[:3, 3] + half])


__all__ = ["WorkspaceSamples", "pipe_axis_segment", "sample_workspace"]
