"""The task's key poses (paper Fig 19) resolved to joint configurations.

Order of the task: home -> a1 -> c1 (grasp) | pipe attached | c2 (= c1) -> a2 (= a1) ->
[f] -> d -> e (placement).  A TCP pose has up to eight IK branches; the one taken is valid
for the pose's attachment state and closest to the previous key pose's configuration, so
consecutive poses stay on one branch where they can.

"Valid" is the checker of the task phase the pose belongs to: every pair keeps its required
distance (the safety section), but the contacts of the straight line that ends at the pose
(the grasp at c1, the lift support at c2, the bracket at e).  A pose that no branch makes
valid gets a reason naming the bodies, the obstacle and the distance of its best branch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.collision.nearest import least_margin

#: (name of the pose, name in the problem file, pipe attached there, checker: ``"free"``,
#: ``"carried"`` or the straight line that ends there, ``"grasp_line"``, ``"lift_line"``,
#: ``"place_line"``)
TASK_SEQUENCE = (
    ("home", "home", False, "free"),
    ("a1", "a1", False, "free"),
    ("c1", "c1", False, "grasp_line"),
    ("c2", "c1", True, "lift_line"),
    ("a2", "a1", True, "carried"),
    ("f", "f", True, "carried"),
    ("d", "d", True, "carried"),
    ("e", "e", True, "place_line"),
)

#: Largest tilt of the pipe axis from the carry axis accepted at a carried key pose [rad].
KEY_POSE_TILT_TOLERANCE = math.radians(0.5)


@dataclass(frozen=True)
class KeyConfiguration:
    """One key pose of the task as a joint configuration (``q`` is None if none works)."""

    name: str
    q: np.ndarray | None
    pipe_attached: bool
    reason: str = ""
    #: The world's checker of the pose (``World.checker_named``).
    checker: str = ""


def pipe_tilt(robot, q, carry_axis) -> float:
    """Angle [rad] between the pipe axis (TCP x axis) and the carry axis, sign-free."""
    axis = robot.fk(q)[:3, 0]
    cos = abs(float(np.dot(axis, carry_axis)))
    return math.acos(min(1.0, cos))


def key_pose_configurations(problem, robot, checkers) -> list[KeyConfiguration]:
    """Resolve every key pose of the task, in task order.

    Parameters
    ----------
    problem : asdtrrt_ompl.problem.roadway.Problem
    robot : asdtrrt_ompl.model.robot.Robot
    checkers : mapping of str to asdtrrt_ompl.collision.checker.CollisionChecker
        The checkers :data:`TASK_SEQUENCE` names.

    Returns
    -------
    list of KeyConfiguration
        ``f`` is left out when the problem file has no ``f`` pose.
    """
    poses = problem.task.key_poses
    carry_axis = np.asarray(problem.task.carry_axis)
    resolved: dict[str, np.ndarray] = {}
    out: list[KeyConfiguration] = []
    previous: np.ndarray | None = None
    for name, source, attached, which in TASK_SEQUENCE:
        if source not in poses:
            continue
        checker = checkers[which]
        if source in resolved:
            # c2 and a2 are c1 and a1 again, now with the pipe in the gripper.
            candidates = [resolved[source]]
        else:
            pose = poses[source]
            if pose.joints is not None:
                candidates = [np.asarray(pose.joints, dtype=float)]
            else:
                candidates = robot.ik(robot.key_pose_transform(pose), q_ref=previous)
        if not candidates:
            out.append(KeyConfiguration(name, None, attached,
                                        "unreachable: no inverse-kinematics solution within "
                                        "the joint limits", which))
            continue
        valid = [q for q in candidates if checker.is_valid(q)]
        if not valid:
            out.append(KeyConfiguration(name, None, attached,
                                        too_close_reason(checker, candidates, attached), which))
            continue
        if previous is not None:
            valid.sort(key=lambda q: float(np.sum(np.abs(q - previous))))
        q = valid[0]
        if attached:
            tilt = pipe_tilt(robot, q, carry_axis)
            if tilt > KEY_POSE_TILT_TOLERANCE:
                out.append(KeyConfiguration(
                    name, None, attached,
                    f"the carried pipe is tilted {math.degrees(tilt):.2f} deg from the carry "
                    "axis (must be level and parallel to the wall)", which))
                continue
        resolved.setdefault(source, q)
        previous = q
        out.append(KeyConfiguration(name, q, attached, checker=which))
    return out


def too_close_reason(checker, candidates, attached: bool) -> str:
    """Why no configuration of ``candidates`` is valid: the pair with the least margin on
    the branch that keeps the most (its bodies, obstacle, distance and what is required)."""
    pairs = [least_margin(checker, q) for q in candidates]
    pairs = [p for p in pairs if p is not None]
    if not pairs:
        return "no IK branch is valid"
    p = max(pairs, key=lambda p: p.margin)
    where = "on every IK branch" if len(candidates) > 1 else "on its IK branch"
    held = ", pipe attached" if attached else ""
    if p.distance <= 0.0:
        return (f"in collision {where} (best: {p.body} touches {p.obstacle}, "
                f"{p.distance * 1000:.0f} mm{held})")
    needs = checker.clearances.describe(p.body, p.obstacle, p.self_pair)
    return (f"{p.body} is {p.distance * 1000:.0f} mm from {p.obstacle} ({needs}{held}; "
            f"best of {len(candidates)} IK branch{'es' if len(candidates) > 1 else ''})")
