"""The user's side of the generic-arms benchmark: an arm in a scene, the validity checkers a
user writes for it, the OMPL setup, and the dense audit of a returned path.

* :class:`ArmWorld` — one Pinocchio geometry model holding the arm's bodies and the scene's
  boxes, with the robot-vs-scene pairs (every body that moves against every box; bodies
  fixed to the base are left out: they cannot change) first and the arm's self pairs
  (:func:`~asdtrrt_ompl.task.arm_models.load_arm`) after them;
* the two checkers, plain Python ``ob.StateValidityChecker`` subclasses as a user writes
  them: :class:`ArmValidityChecker` overrides ``isValid`` only (``pin.computeCollisions``
  over every pair, stopping at the first collision), :class:`ArmClearanceChecker` also
  overrides ``clearance()`` with the minimum signed distance [m] over every pair
  (``pin.computeDistances``; coal reports 0 for two meshes in contact, where it computes no
  penetration depth, and a negative distance for a mesh or a box that penetrates a box);
* :func:`make_arm_setup` — an ``og.SimpleSetup`` on a ``RealVectorStateSpace`` bounded by
  the joint limits, OMPL's default discrete motion validator, validity resolution
  :data:`RESOLUTION` of the space's extent;
* :func:`audit_path` — every segment of a path checked at ``1 / factor`` of the validator's
  longest valid segment, end states included: a segment that fails *clips*; also the end
  effector's path length over those states.

Both checkers count their calls (``validity_calls``, ``clearance_calls``), which the
benchmark reads per run; the audit and the queries call the world directly and are not
counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import coal
import numpy as np
import ompl.base as ob
import ompl.geometric as og
import pinocchio as pin

from asdtrrt_ompl.ompl_bridge.convert import ArrayStateChecker, bounded_space
from asdtrrt_ompl.task.arm_models import ArmModel
from asdtrrt_ompl.task.arm_scenes import SceneLayout
from asdtrrt_ompl.task.experiment import checked_setup

#: Validity resolution: OMPL's longest valid segment as a fraction of the space's extent.
RESOLUTION = 0.005
#: The audit checks this many times as densely as the validator.
AUDIT_FACTOR = 10


class ArmWorld:
    """An arm among a scene's boxes (module docstring).

    Parameters
    ----------
    arm : ArmModel
    layout : SceneLayout or None
        None: the arm alone (self pairs only).

    Attributes
    ----------
    arm, layout
    scene_pairs, self_pairs : int
        How many pairs of each kind are checked.
    """

    def __init__(self, arm: ArmModel, layout: SceneLayout | None):
        self.arm, self.layout = arm, layout
        self.model = arm.model
        self.data = arm.model.createData()
        gm = pin.GeometryModel()
        robot = list(arm.geometry.geometryObjects)
        for obj in robot:
            gm.addGeometryObject(pin.GeometryObject(obj))
        boxes = [] if layout is None else layout.obstacles
        box_ids = [gm.addGeometryObject(pin.GeometryObject(
            f"scene_{b.name}", 0, pin.SE3(np.eye(3), b.center), coal.Box(*b.size)))
            for b in boxes]
        moving = [i for i, obj in enumerate(robot) if obj.parentJoint != 0]
        for i in moving:
            for j in box_ids:
                gm.addCollisionPair(pin.CollisionPair(i, j))
        for pair in arm.geometry.collisionPairs:
            gm.addCollisionPair(pin.CollisionPair(pair.first, pair.second))
        self.scene_pairs = len(moving) * len(box_ids)
        self.self_pairs = len(arm.geometry.collisionPairs)
        self.geometry = gm
        self.geometry_data = gm.createData()
        self._margin_data: dict[float, pin.GeometryData] = {}

    @property
    def dimension(self) -> int:
        return self.arm.dimension

    def collides(self, q: np.ndarray) -> bool:
        """Whether any pair collides at ``q`` (stops at the first)."""
        if not len(self.geometry.collisionPairs):
            return False
        return bool(pin.computeCollisions(self.model, self.data, self.geometry,
                                          self.geometry_data, q, True))

    def closer_than(self, q: np.ndarray, margin: float) -> bool:
        """Whether any pair at ``q`` is in collision or closer than ``margin`` [m] (coal's
        security margin)."""
        if not len(self.geometry.collisionPairs):
            return False
        gd = self._margin_data.get(margin)
        if gd is None:
            gd = self._margin_data[margin] = self.geometry.createData()
            for request in gd.collisionRequests:
                request.security_margin = float(margin)
        return bool(pin.computeCollisions(self.model, self.data, self.geometry, gd, q, True))

    def min_distance(self, q: np.ndarray) -> float:
        """The smallest signed distance [m] over every pair at ``q`` (inf without pairs)."""
        if not len(self.geometry.collisionPairs):
            return math.inf
        k = pin.computeDistances(self.model, self.data, self.geometry, self.geometry_data, q)
        return float(self.geometry_data.distanceResults[k].min_distance)

    def pair_distances(self, q: np.ndarray) -> np.ndarray:
        """The signed distance [m] of every pair at ``q``, in the pairs' order."""
        pin.computeDistances(self.model, self.data, self.geometry, self.geometry_data, q)
        return np.array([r.min_distance for r in self.geometry_data.distanceResults])

    def ee_position(self, q: np.ndarray) -> np.ndarray:
        """The end-effector frame's origin [m] in the base frame at ``q``."""
        pin.forwardKinematics(self.model, self.data, q)
        fid = self.arm.ee_frame_id
        return pin.updateFramePlacement(self.model, self.data, fid).translation.copy()


class ArmValidityChecker(ArrayStateChecker):
    """Valid = no pair of the world collides; ``isValid`` only (OMPL's ``clearance()``
    stays the default, 0)."""

    def __init__(self, si: ob.SpaceInformation, world: ArmWorld):
        super().__init__(si, world.dimension)
        self._world = world
        self.validity_calls = 0

    def isValid(self, state) -> bool:  # noqa: N802 - OMPL's name
        self.validity_calls += 1
        return not self._world.collides(self.values(state))

    def reset_counts(self) -> None:
        self.validity_calls = 0

    def counts(self) -> dict[str, float]:
        """The calls since :meth:`reset_counts`, by benchmark property name."""
        return {"checker validity calls REAL": float(self.validity_calls)}


class ArmClearanceChecker(ArmValidityChecker):
    """:class:`ArmValidityChecker` whose ``clearance()`` is the minimum signed distance [m]
    over every pair (robot-vs-scene and self)."""

    def __init__(self, si: ob.SpaceInformation, world: ArmWorld):
        super().__init__(si, world)
        self.clearance_calls = 0

    def clearance(self, state) -> float:
        self.clearance_calls += 1
        return self._world.min_distance(self.values(state))

    def reset_counts(self) -> None:
        super().reset_counts()
        self.clearance_calls = 0

    def counts(self) -> dict[str, float]:
        return {**super().counts(), "checker clearance calls REAL": float(self.clearance_calls)}


#: The checker variants by the name the benchmark's experiments carry.
CHECKERS = {"isvalid": ArmValidityChecker, "clearance": ArmClearanceChecker}


def make_arm_setup(world: ArmWorld, start, goal, checker: str = "isvalid",
                   resolution: float = RESOLUTION) -> og.SimpleSetup:
    """The SimpleSetup of a query in ``world`` with checker variant ``checker``
    (:data:`CHECKERS`); ``setup._arm_checker`` is the checker.

    Raises
    ------
    ValueError
        For an unknown checker variant or a start or goal of the wrong size.
    """
    if checker not in CHECKERS:
        raise ValueError(f"unknown checker {checker!r}; known: {', '.join(CHECKERS)}")
    for what, q in (("start", start), ("goal", goal)):
        if len(q) != world.dimension:
            raise ValueError(f"{what} has {len(q)} values, the arm {world.dimension} joints")
    space = bounded_space(world.arm.lower, world.arm.upper)
    space.setLongestValidSegmentFraction(float(resolution))
    ss, validity = checked_setup(space, lambda si: CHECKERS[checker](si, world), start, goal)
    ss._arm_checker = validity
    return ss


def validator_step(arm: ArmModel, resolution: float = RESOLUTION) -> float:
    """OMPL's longest valid segment [rad] of ``arm``'s space: ``resolution`` x its extent."""
    return float(resolution) * float(np.linalg.norm(arm.upper - arm.lower))


def segment_states(a: np.ndarray, b: np.ndarray, step: float) -> np.ndarray:
    """``a``, ``b`` and the states between them, at most ``step`` apart (ceil(|b-a| /
    step) equal pieces, as OMPL's discrete validator divides a motion)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n = max(1, math.ceil(float(np.linalg.norm(b - a)) / step))
    return a + np.linspace(0.0, 1.0, n + 1)[:, None] * (b - a)


def motion_free(world: ArmWorld, a, b, step: float) -> bool:
    """Whether every state of :func:`segment_states` (a, b, step) is collision-free."""
    return not any(world.collides(q) for q in segment_states(a, b, step))


@dataclass(frozen=True)
class Audit:
    """A path's dense audit.

    Attributes
    ----------
    segments, clipping_segments : int
        The path's segments, and those with a state in collision.
    states : int
        States checked (shared end states counted once per segment).
    ee_path_length : float
        The end effector's path [m] through the checked states.
    """

    segments: int
    clipping_segments: int
    states: int
    ee_path_length: float

    @property
    def clipped(self) -> bool:
        return self.clipping_segments > 0


def audit_path(world: ArmWorld, values: np.ndarray, step: float) -> Audit:
    """Check every segment of the polyline ``values`` (K, D) at ``step`` (module doc)."""
    values = np.atleast_2d(np.asarray(values, dtype=float))
    clipping = states = 0
    length = 0.0
    last = world.ee_position(values[0])
    for a, b in zip(values[:-1], values[1:], strict=True):
        dense = segment_states(a, b, step)
        states += len(dense)
        clipping += any(world.collides(q) for q in dense)
        for q in dense[1:]:
            p = world.ee_position(q)
            length += float(np.linalg.norm(p - last))
            last = p
    if len(values) == 1:
        states, clipping = 1, int(world.collides(values[0]))
    return Audit(max(len(values) - 1, 0), int(clipping), states, length)


__all__ = ["AUDIT_FACTOR", "CHECKERS", "RESOLUTION", "ArmClearanceChecker",
           "ArmValidityChecker", "ArmWorld", "Audit", "audit_path", "make_arm_setup",
           "motion_free", "segment_states", "validator_step"]
