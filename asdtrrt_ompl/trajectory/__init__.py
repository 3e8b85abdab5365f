"""Retiming of joint-space paths under joint velocity and acceleration limits.

Two retimers turn a checked joint-space polyline (planner waypoints) into a trajectory that
starts and ends at rest:

* :func:`retime_toppra` — time-optimal path parametrisation by reachability analysis
  (TOPP-RA) of a cubic spline through the waypoints, re-checked against the caller's
  validity test and repaired where the spline leaves checked space;
* :func:`retime_quintic` — the paper's method (§3.3.1, eqs (19)-(20)): one rest-to-rest quintic
  polynomial per segment, each as short as the limits allow.

Limits are those of the paper's §4.2, derated for the carried load by eq (22) with
:func:`derated_limits`.  Both return a :class:`Trajectory` (piecewise polynomial in time).

Modules:

* ``trajectory`` — :class:`Trajectory`, :func:`concatenate`, :func:`limit_ratios`, waypoint
  preparation and sampling helpers;
* ``limits`` — limit validation and the eq (22) derating;
* ``toppra_retime`` — :func:`retime_toppra` and its limit and validity repair;
* ``quintic`` — :func:`retime_quintic` and ``quintic_segment_duration`` (eqs (19)-(20)).
"""

from asdtrrt_ompl.trajectory.limits import derated_limits
from asdtrrt_ompl.trajectory.quintic import retime_quintic
from asdtrrt_ompl.trajectory.toppra_retime import retime_toppra
from asdtrrt_ompl.trajectory.trajectory import Trajectory, concatenate, limit_ratios

__all__ = ["Trajectory", "concatenate", "derated_limits", "limit_ratios", "retime_quintic",
           "retime_toppra"]
