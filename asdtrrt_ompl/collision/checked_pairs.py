"""What a checker checks, decided once when it is built from the robot and the scene.

:class:`~asdtrrt_ompl.collision.checker.CollisionChecker` holds the queries (states,
distances, motions); this module holds its construction: which robot × scene pairs are left
out because their distance cannot change (:func:`invariant_pairs`, checked once here), that
the exempt pairs are pairs it checks (:func:`check_exempt`), the required distance of every
pair (:func:`required_distances`, eq (21)'s clearance, :mod:`asdtrrt_ompl.collision.safety`)
and the Pinocchio ``GeometryModel`` holding the bodies, the scene and the pairs, with each
pair's required distance as its coal security margin (:func:`collision_geometry`).
"""

from __future__ import annotations

from collections.abc import Sequence

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.collision.safety import POINT_CLOUD, Clearances
from asdtrrt_ompl.model.scene import VEHICLE


def invariant_pairs(model: pin.Model, robot_objs: Sequence[pin.GeometryObject],
                    scene_objects: Sequence, octree: coal.OcTree | None,
                    clearances: Clearances) -> set[tuple[str, str]]:
    """Pairs whose distance cannot change: a body of revolution about joint 1's axis.

    The column turns about its own axis, so its distance to every static object is the
    same in every configuration: the pairs are checked once here (a collision, or a
    distance below the required one, is a broken scene, not a planning answer) and left
    out, which also keeps the constant 10 mm gap between the column and the deck it
    stands on (a contact of the task: no clearance required) from capping every
    clearance.
    """
    out: set[tuple[str, str]] = set()
    if model.njoints < 2:
        return out
    axis_joint = 1
    q0 = pin.neutral(model)
    data = model.createData()
    pin.forwardKinematics(model, data, q0)
    oMj = data.oMi[axis_joint]
    if model.joints[axis_joint].shortname() != "JointModelRZ":
        return out                            # only a revolute joint about local z
    for o in robot_objs:
        if o.parentJoint != axis_joint:
            continue
        g = o.geometry
        on_axis = np.allclose(o.placement.translation[:2], 0.0, atol=1e-12)
        coaxial = np.allclose(o.placement.rotation[:, 2], [0, 0, 1], atol=1e-12) or \
            np.allclose(o.placement.rotation[:, 2], [0, 0, -1], atol=1e-12)
        revolution = isinstance(g, coal.Sphere) or (
            isinstance(g, coal.Cylinder | coal.Capsule) and coaxial)
        if not (on_axis and revolution):
            continue
        M = oMj * o.placement
        tf = coal.Transform3s(M.rotation, M.translation)
        for s in scene_objects:
            res = coal.CollisionResult()
            coal.collide(g, tf, s.geometry, coal.Transform3s(s.placement.rotation,
                                                             s.placement.translation),
                         coal.CollisionRequest(), res)
            if res.isCollision():
                raise ValueError(f"robot body {o.name!r} overlaps scene object {s.name!r} "
                                 "in every configuration (check the mount and the scene)")
            if s.name != VEHICLE:             # the column stands on the deck
                _keeps_required(clearances, o.name, g, tf, s.name, s.geometry,
                                coal.Transform3s(s.placement.rotation,
                                                 s.placement.translation))
            out.add((o.name, s.name))
        if octree is not None:
            res = coal.CollisionResult()
            coal.collide(g, tf, octree, coal.Transform3s(),
                         coal.CollisionRequest(), res)
            if res.isCollision():
                raise ValueError(f"robot body {o.name!r} overlaps the point cloud in "
                                 "every configuration")
            _keeps_required(clearances, o.name, g, tf, POINT_CLOUD, octree,
                            coal.Transform3s())
            out.add((o.name, POINT_CLOUD))
    return out


def _keeps_required(clearances: Clearances, body, geometry, tf, obstacle, other,
                    other_tf) -> None:
    """Raise unless an invariant pair keeps its required distance (every configuration
    has the same distance, so the scene is broken if it does not)."""
    required = clearances.env(body, obstacle)
    if required <= 0.0:
        return
    res = coal.DistanceResult()
    distance = coal.distance(geometry, tf, other, other_tf, coal.DistanceRequest(), res)
    if distance < required:
        why = clearances.describe(body, obstacle, False)
        raise ValueError(f"robot body {body!r} is {distance * 1000:.0f} mm from {obstacle!r} "
                         f"in every configuration ({why})")


def check_exempt(exempt, self_pairs, env_pairs, cloud_bodies) -> None:
    """Every exempt pair is a pair the checker checks."""
    checked = set(env_pairs) | set(self_pairs) | {(b, a) for a, b in self_pairs}
    checked |= {(b, POINT_CLOUD) for b in cloud_bodies}
    for pair in exempt:
        if pair not in checked:
            raise ValueError(f"exempt pair {pair!r} is not a pair this checker checks "
                             "(a robot body and a scene object, or two robot bodies)")


def required_distances(clearances: Clearances, exempt, self_pairs, env_pairs, cloud_bodies
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The required distance [m] of every self pair, env pair and cloud body (an exempt pair
    requires only contact-freedom: 0)."""
    c, ex = clearances, exempt
    self_required = np.array([0.0 if (a, b) in ex or (b, a) in ex else
                              c.self_pair(a, b) for a, b in self_pairs])
    env_required = np.array([0.0 if (b, s) in ex else c.env(b, s)
                             for b, s in env_pairs])
    cloud_required = np.array([0.0 if (b, POINT_CLOUD) in ex else
                               c.env(b, POINT_CLOUD) for b in cloud_bodies])
    return self_required, env_required, cloud_required


def collision_geometry(robot_objs: Sequence[pin.GeometryObject], scene_objects: Sequence,
                       octree: coal.OcTree | None, self_pairs, env_pairs, cloud_bodies,
                       required: Sequence[float]) -> tuple[pin.GeometryModel, pin.GeometryData]:
    """The bodies, the scene (primitives and the point cloud on the universe joint) and the
    collision pairs in the order ``self_pairs``, ``env_pairs``, then ``cloud_bodies``
    against the point cloud; ``required`` (per pair, in that order) become the pairs' coal
    security margins."""
    gm = pin.GeometryModel()
    for o in robot_objs:
        gm.addGeometryObject(pin.GeometryObject(o))
    for o in scene_objects:
        gm.addGeometryObject(pin.GeometryObject(o.name, 0, o.placement, o.geometry))
    if octree is not None:
        gm.addGeometryObject(pin.GeometryObject(POINT_CLOUD, 0, pin.SE3.Identity(), octree))
    for a, b in self_pairs:
        gm.addCollisionPair(pin.CollisionPair(gm.getGeometryId(a), gm.getGeometryId(b)))
    for b, s in env_pairs:
        gm.addCollisionPair(pin.CollisionPair(gm.getGeometryId(b), gm.getGeometryId(s)))
    for b in cloud_bodies:
        gm.addCollisionPair(pin.CollisionPair(gm.getGeometryId(b),
                                              gm.getGeometryId(POINT_CLOUD)))
    gd = gm.createData()
    # The required distances as coal's security margins: a pair "collides" when it is
    # closer than its margin (0: the default request, untouched).
    for k, margin in enumerate(required):
        if margin > 0.0:
            gd.collisionRequests[k].security_margin = margin
    return gm, gd


__all__ = ["check_exempt", "collision_geometry", "invariant_pairs", "required_distances"]
