"""The collision bodies of a URDF arm: which pairs to check, and their reach bounds.

Self-collision pairs.  Every pair of bodies on different joints is checked except

* the pairs an SRDF disables (``<disable_collisions link1 link2>``, by link name, as MoveIt
  does); without an SRDF, the ``Adjacent``, ``Default`` and ``Always`` pairs of the
  setup-assistant matrix (:mod:`asdtrrt_ompl.model.self_collision_matrix`; its ``Never``
  pairs stay checked);
* pairs whose distance is the same in every configuration (a sphere centred where the
  wrist axes meet, against anything distal to it): :data:`INVARIANT_SAMPLES` random
  configurations from a seeded Generator decide, as the DH arm's docstring argues by hand.

The held pipe is checked against every body not moved by the last joint only, less the
invariant pairs (the gripper holds it).

Reach bounds.  The swept certificate needs, per body and joint i, R_i with
|dx| <= sum_i R_i |dq_i| for every point of the body (see ``Robot.reach_bounds``).  Each body
lies in conv(P) ⊕ B(r) for a few points P of its joint frame (a sphere: its centre and
radius; a cylinder or capsule: its axis' ends and radius; a box: its corners; any other shape:
its bounding box's corners).  For a prismatic joint R_i = 1; for a revolute joint i carrying
the body, R_i = max over P of the distance from the axis, plus r; for a revolute joint i
before the body's joint j, by the triangle inequality along the chain,

    R_i = |t_{i+1}|⊥ + sum_{k=i+1}^{j-1} L_k + max |P| + r,

(for a body on a prismatic joint j, max |P + s a_j| over the stroke's ends s in place of
max |P|), with |t_{i+1}|⊥ the distance of joint i + 1's origin from axis i (constant under the
rotation), L_k the largest distance between the origins of joints k and k + 1 (for a
prismatic joint k at either end of its stroke, the distance being convex in the stroke).
All bounds are conservative: no configuration can make a point move farther.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.errors import ProblemError, quoted
from asdtrrt_ompl.problem.urdf_tree import read_robot_xml

#: Random configurations deciding whether a pair's distance is invariant.
INVARIANT_SAMPLES = 12

#: Spread [m] of a pair's distance over those samples below which it is invariant.
INVARIANT_SPREAD = 1e-7

#: Seed of the Generator drawing the samples.
INVARIANT_SEED = 7


def srdf_disabled_links(srdf: Path, links: set[str], urdf: Path) -> set[frozenset[str]]:
    """Link pairs an SRDF disables; raises ValueError (one line) for a bad file or name."""
    try:
        root = read_robot_xml(srdf)
    except ProblemError as exc:
        raise ValueError(f"robot.srdf: {exc}") from None
    out = set()
    for el in root.iter("disable_collisions"):
        a, b = el.get("link1"), el.get("link2")
        for name in (a, b):
            if name not in links:
                raise ValueError(f"robot.srdf: {srdf}: disable_collisions names "
                                 f"{quoted(name)}, not a link of {urdf}")
        out.add(frozenset((a, b)))
    return out


def hull_points(obj: pin.GeometryObject) -> tuple[np.ndarray, float]:
    """Points P (k, 3) in the joint frame and radius r with the body in conv(P) ⊕ B(r)."""
    g, M = obj.geometry, obj.placement
    if isinstance(g, coal.Sphere):
        local, r = np.zeros((1, 3)), g.radius
    elif isinstance(g, coal.Cylinder | coal.Capsule):
        local, r = np.array([[0.0, 0.0, -g.halfLength], [0.0, 0.0, g.halfLength]]), g.radius
    else:
        if isinstance(g, coal.Box):
            lo, hi = -np.array(g.halfSide), np.array(g.halfSide)
        else:
            g.computeLocalAABB()
            lo, hi = np.array(g.aabb_local.min_), np.array(g.aabb_local.max_)
        local, r = np.array(list(itertools.product(*zip(lo, hi, strict=True)))), 0.0
    return local @ np.asarray(M.rotation).T + np.asarray(M.translation), float(r)


def _perp(P: np.ndarray, axis: np.ndarray) -> np.ndarray:
    return np.linalg.norm(P - np.outer(P @ axis, axis), axis=1)


def link_spans(axes, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """L_k: largest distance between the origins of joints k and k + 1 (k = 1..5)."""
    out = np.zeros(6)
    for k in range(5):
        t = axes[k + 1].placement[:3, 3]
        if axes[k].revolute:
            out[k] = np.linalg.norm(t)
        else:
            a = axes[k].axis
            out[k] = max(np.linalg.norm(lower[k] * a + t), np.linalg.norm(upper[k] * a + t))
    return out


def reach_of(obj: pin.GeometryObject, axes, spans: np.ndarray, lower: np.ndarray,
             upper: np.ndarray) -> np.ndarray:
    """R_i (6,) of one body (module docstring)."""
    P, r = hull_points(obj)
    j = int(obj.parentJoint) - 1                # 0-based index of the carrying joint
    if axes[j].revolute:
        extent = float(np.max(np.linalg.norm(P, axis=1))) + r
    else:   # from the joint's origin the body is slid by the stroke: either end (convex)
        extent = max(float(np.max(np.linalg.norm(P + v * axes[j].axis, axis=1)))
                     for v in (lower[j], upper[j])) + r
    R = np.zeros(6)
    for i in range(j + 1):
        if not axes[i].revolute:
            R[i] = 1.0
        elif i == j:
            R[i] = float(np.max(_perp(P, axes[i].axis))) + r
        else:
            t = axes[i + 1].placement[:3, 3]
            R[i] = float(_perp(t[None], axes[i].axis)[0]) + float(np.sum(spans[i + 1:j])) \
                + extent
    return R


def invariant(model, gm: pin.GeometryModel, a: int, b: int, samples: np.ndarray) -> bool:
    """True if the distance of geometry objects a and b is the same at every sample."""
    data, gdata = model.createData(), gm.createData()
    oa, ob = gm.geometryObjects[a], gm.geometryObjects[b]
    values = []
    for q in samples:
        pin.updateGeometryPlacements(model, data, gm, gdata, q)
        Ma, Mb = gdata.oMg[a], gdata.oMg[b]
        res = coal.DistanceResult()
        coal.distance(oa.geometry, coal.Transform3s(Ma.rotation, Ma.translation),
                      ob.geometry, coal.Transform3s(Mb.rotation, Mb.translation),
                      coal.DistanceRequest(), res)
        values.append(res.min_distance)
    return float(np.ptp(values)) < INVARIANT_SPREAD


def self_pairs(model, gm: pin.GeometryModel, lower, upper, disabled, pipe: str | None,
               grasp_link: str) -> tuple[list, list]:
    """(pairs without the pipe, the pipe's pairs) of geometry names (module docstring)."""
    rng = np.random.default_rng(INVARIANT_SEED)
    samples = rng.uniform(lower, upper, size=(INVARIANT_SAMPLES, len(lower)))
    objs = gm.geometryObjects
    link = [model.frames[o.parentFrame].name for o in objs]
    names = [o.name for o in objs]
    arm, carried = [], []
    for a, b in itertools.combinations(range(len(objs)), 2):
        ja, jb = objs[a].parentJoint, objs[b].parentJoint
        if names[a] == pipe or names[b] == pipe:
            other = b if names[a] == pipe else a
            pipe_id = a if names[a] == pipe else b
            if objs[other].parentJoint < 6 and link[other] != grasp_link and \
                    not invariant(model, gm, other, pipe_id, samples):
                carried.append((names[other], pipe))
            continue
        if ja == jb or frozenset((link[a], link[b])) in disabled or link[a] == link[b]:
            continue
        if invariant(model, gm, a, b, samples):
            continue
        arm.append((names[a], names[b]) if ja <= jb else (names[b], names[a]))
    return arm, carried


__all__ = ["INVARIANT_SAMPLES", "hull_points", "invariant", "link_spans", "reach_of",
           "self_pairs", "srdf_disabled_links"]
