"""The paper's retimer (Liu, Hu, Xie 2026, §3.3.1, eqs (19)-(20)): a quintic per segment.

Every segment between consecutive waypoints is one rest-to-rest quintic polynomial, as
short as the joint velocity and acceleration limits allow.  The durations are closed-form
minima, so their binding joint reaches the limit to within rounding (~1e-15).
"""

from __future__ import annotations

import math

import numpy as np

from asdtrrt_ompl.trajectory.trajectory import (
    Trajectory,
    constant_trajectory,
    retimer_inputs,
)

#: Peak speed of the rest-to-rest quintic h(x) = 10x³ - 15x⁴ + 6x⁵: max h' = 15/8 at x = 1/2.
QUINTIC_PEAK_VELOCITY = 1.875
#: Peak acceleration of the same quintic: max |h''| = 10/√3 at x = 1/2 ∓ √3/6.
QUINTIC_PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)


def quintic_segment_duration(displacement, v_max, a_max) -> float:
    """Shortest duration of a rest-to-rest quintic within the limits.

    For ``q(t) = q0 + D h(t/T)``, ``h(x) = 10x³ - 15x⁴ + 6x⁵`` (eq (19) with v = a = 0 at both
    ends), ``max |q̇| = 1.875 |D|/T`` and ``max |q̈| = (10/√3) |D|/T²`` (eq (20)), so

        T = max_j max(1.875 |D_j| / v_max_j, sqrt(5.7735 |D_j| / a_max_j)).
    """
    d = np.abs(np.asarray(displacement, dtype=float))
    t_v = QUINTIC_PEAK_VELOCITY * d / v_max
    t_a = np.sqrt(QUINTIC_PEAK_ACCELERATION * d / a_max)
    return float(np.max(np.maximum(t_v, t_a)))


def retime_quintic(waypoints, v_max, a_max) -> Trajectory:
    """The paper's retimer (§3.3.1, eqs (19)-(20)): one rest-to-rest quintic per segment.

    Between consecutive waypoints every joint follows
    ``q(t) = q_k + (q_{k+1} - q_k)(10x³ - 15x⁴ + 6x⁵)``, ``x = t/T_k``: eq (19) with the
    boundary conditions p0 = q_k, pf = q_{k+1}, v0 = vf = a0 = af = 0, as in the paper's
    linkage mode that stops at each point.  Because all joints share one scalar profile the
    motion stays exactly on the straight joint-space segment the planner checked, so no
    re-check is needed.  Each ``T_k`` is the minimum that keeps every joint within its
    velocity and acceleration limits (:func:`quintic_segment_duration`).

    Parameters
    ----------
    waypoints : array_like, shape (N, dof)
        Joint waypoints [rad or m]; consecutive duplicates are dropped.
    v_max, a_max : array_like, shape (dof,)
        Velocity and acceleration limits (already derated by eq (22) if carrying).

    Returns
    -------
    Trajectory
        Degree-5 pieces; ``knot_times`` gives the arrival time at every given waypoint.
    """
    w, rep, v, a = retimer_inputs(waypoints, v_max, a_max)
    dof = w.shape[1]
    if w.shape[0] == 1:
        return constant_trajectory(w[0], rep.size, "quintic")
    disp = np.diff(w, axis=0)
    durations = np.array([quintic_segment_duration(d, v, a) for d in disp])
    m = disp.shape[0]
    c = np.zeros((m, 6, dof))
    c[:, 0, :] = w[:-1]
    c[:, 3, :] = 10.0 * disp / durations[:, None] ** 3
    c[:, 4, :] = -15.0 * disp / durations[:, None] ** 4
    c[:, 5, :] = 6.0 * disp / durations[:, None] ** 5
    bp = np.concatenate([[0.0], np.cumsum(durations)])
    return Trajectory(
        breakpoints=bp,
        coefficients=c,
        knot_times=bp[rep],
        segment_times=np.array([0.0, bp[-1]]),
        method="quintic",
    )


__all__ = ["QUINTIC_PEAK_ACCELERATION", "QUINTIC_PEAK_VELOCITY", "quintic_segment_duration",
           "retime_quintic"]
