"""The task's key poses (paper Fig 19) resolved to joint configurations.

Order of the task: home -> a1 -> c1 (grasp) | pipe attached | c2 (= c1) -> a2 (= a1) ->
[f] -> d -> e (placement).  A TCP pose has up to eight IK branches; the one taken is valid
for the pose's attachment state and closest to the previous key pose's configuration, so
consecutive poses stay on one branch where they can.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: (name of the pose, name in the problem file, pipe attached there)
TASK_SEQUENCE = (
    ("home", "home", False),
    ("a1", "a1", False),
    ("c1", "c1", False),
    ("c2", "c1", True),
    ("a2", "a1", True),
    ("f", "f", True),
    ("d", "d", True),
    ("e", "e", True),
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


def pipe_tilt(robot, q, carry_axis) -> float:
    """Angle [rad] between the pipe axis (TCP x axis) and the carry axis, sign-free."""
    axis = robot.fk(q)[:3, 0]
    cos = abs(float(np.dot(axis, carry_axis)))
    return math.acos(min(1.0, cos))


def key_pose_configurations(problem, robot, free_checker, carried_checker
                            ) -> list[KeyConfiguration]:
    """Resolve every key pose of the task, in task order.

    Parameters
    ----------
    problem : asdtrrt_ompl.problem.roadway.Problem
    robot : asdtrrt_ompl.model.robot.Robot
    free_checker, carried_checker : asdtrrt_ompl.collision.checker.CollisionChecker
        Checkers without and with the pipe attached.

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
    for name, source, attached in TASK_SEQUENCE:
        if source not in poses:
            continue
        checker = carried_checker if attached else free_checker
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
                                        "the joint limits"))
            continue
        valid = [q for q in candidates if checker.is_valid(q)]
        if not valid:
            worst = max(candidates, key=checker.clearance)
            out.append(KeyConfiguration(
                name, None, attached,
                f"in collision on every IK branch (best clearance "
                f"{checker.clearance(worst) * 1000:.0f} mm"
                f"{', pipe attached' if attached else ''})"))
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
                    "axis (must be level and parallel to the wall)"))
                continue
        resolved.setdefault(source, q)
        previous = q
        out.append(KeyConfiguration(name, q, attached))
    return out
