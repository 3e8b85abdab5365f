"""The plan's moment of least clearance: read from its ``summary.json`` and located in space.

Both the 3-D replay (:mod:`asdtrrt_ompl.outputs.replay`, its marker) and the ROS 2 bag
(:mod:`asdtrrt_ompl.outputs.ros_bag`, its marker message) draw the segment between the two
closest points of the body and the obstacle that come nearest; this module is what they
share.
"""

from __future__ import annotations

from collections.abc import Mapping

import coal
import numpy as np
import pinocchio as pin


def clearance_from_summary(summary: Mapping | None) -> dict | None:
    """``{"time_s", "body", "obstacle", "value_m"}`` of a plan's least clearance, from its
    ``summary.json`` (``min_clearance_m`` and ``min_clearance_at``), or None where the plan
    does not record it (older plans) or records it malformed."""
    at = (summary or {}).get("min_clearance_at")
    if not isinstance(at, Mapping):
        return None
    try:
        out = {"time_s": float(at["time_s"]), "body": str(at["body"]),
               "obstacle": str(at["obstacle"]),
               "value_m": float(summary.get("min_clearance_m", float("nan")))}
    except (KeyError, TypeError, ValueError):
        return None
    return out if np.isfinite(out["time_s"]) else None


def closest_points(robot, scene, q, body: str, obstacle: str):
    """World points (a, b) of ``body`` and ``obstacle`` (a primitive, or ``point_cloud``)
    closest at ``q`` (None if either is unknown to the robot or the scene)."""
    cm = robot.collision_model
    if body not in [g.name for g in cm.geometryObjects]:
        return None
    if obstacle == "point_cloud" and scene.octree is not None:
        geometry, placement = scene.octree, pin.SE3.Identity()
    else:
        try:
            other = scene.object(obstacle)
        except KeyError:
            return None
        geometry, placement = other.geometry, other.placement
    data, gdata = robot.model.createData(), cm.createData()
    pin.forwardKinematics(robot.model, data, q)
    pin.updateGeometryPlacements(robot.model, data, cm, gdata)
    gid = cm.getGeometryId(body)
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    coal.distance(cm.geometryObjects[gid].geometry, gdata.oMg[gid], geometry, placement,
                  req, res)
    return np.array(res.getNearestPoint1()), np.array(res.getNearestPoint2())


__all__ = ["clearance_from_summary", "closest_points"]
