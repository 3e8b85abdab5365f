"""The one place that builds the world of a roadway problem: robot, scene, checkers, key poses.

:func:`build_world` gives a frozen :class:`World` (cached for the last problem object, so
the command line, the task and the benchmark's experiments of one problem share one set of
checkers); :func:`build_robot` and :func:`build_scene` are the cheaper builders for the
commands that need no checker (``export``, ``workspace``).

Every checker requires the problem's safety distances (:mod:`asdtrrt_ompl.collision.safety`).
Five checkers: the free arm and the arm carrying the pipe, and one per straight line of the
task that ends in a contact, which exempts exactly that contact from its clearance (it stays
contact-free, the paper's setting) and keeps every other pair's: the gripper and the pipe
it grasps on the grasp line a1 → c1, the held pipe and its lift supports on the lift line
c2 → a2, the held pipe and its place supports on the place line d → e (the supports named
in the problem's ``task.contacts``).  The column and the deck it stands on are exempt in
every checker (an invariant pair, :class:`~asdtrrt_ompl.collision.checker.CollisionChecker`).

A key pose without a valid configuration does not stop the build: ``check`` reports every
key pose with its reason, while the task asks :meth:`World.require_key_poses` (or
:meth:`World.q`), which raise :class:`~asdtrrt_ompl.errors.KeyPoseError` naming the file
and ``key pose <name>``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.collision.guidance import GuidancePoints
from asdtrrt_ompl.collision.keyposes import KeyConfiguration, key_pose_configurations
from asdtrrt_ompl.collision.safety import PIPE, Clearances, clearances_of
from asdtrrt_ompl.errors import KeyPoseError, ProblemError
from asdtrrt_ompl.model.robot import Robot
from asdtrrt_ompl.model.scene import GRASP_PIPE, Scene
from asdtrrt_ompl.model.urdf_robot import UrdfRobot
from asdtrrt_ompl.problem.roadway import Problem


@dataclass(frozen=True, eq=False)
class World:
    """Robot, scene, checkers and key configurations of one problem.

    Attributes
    ----------
    problem : Problem
    robot : Robot
    scene : Scene
    free, carried : CollisionChecker
        Checkers without and with the pipe attached.
    grasp_line, lift_line, place_line : CollisionChecker
        The checkers of the straight lines that end in a contact (module docstring).
    clearances : Clearances
        What every checker requires (the problem's safety section).
    exempt : mapping of str to tuple of (str, str)
        The exempt pairs of each line checker, by its name.
    key : mapping of str to KeyConfiguration
        Every key pose of the task in task order (``f`` only if the file has it); a pose
        without a valid configuration has ``q`` None and its ``reason``.
    lever_arm : float
        L [m] of :func:`lever_arm`.
    carry_axis : tuple of 3 floats
        Direction the carried pipe's axis keeps.

    The scene's point cloud is indexed once per world: its OcTree (``scene.octree``) and
    leaf centres are shared by the five checkers, and AS-DTRRT's obstacle points by every
    planned segment and benchmark run of the world (:meth:`guidance`).  Nothing a segment
    builds grows with the cloud.
    """

    problem: Problem
    robot: Robot | UrdfRobot
    scene: Scene
    free: CollisionChecker
    carried: CollisionChecker
    grasp_line: CollisionChecker
    lift_line: CollisionChecker
    place_line: CollisionChecker
    clearances: Clearances
    exempt: Mapping[str, tuple[tuple[str, str], ...]]
    key: Mapping[str, KeyConfiguration]
    lever_arm: float
    carry_axis: tuple[float, float, float]
    _guidance: dict[bool, GuidancePoints] = field(default_factory=dict, init=False,
                                                  repr=False)

    def guidance(self, attached: bool) -> GuidancePoints:
        """AS-DTRRT's obstacle points of this world with the pipe free or held, indexed on
        the first call and shared by every later one (:mod:`asdtrrt_ompl.collision.guidance`)."""
        key = bool(attached)
        if key not in self._guidance:
            self._guidance[key] = GuidancePoints.build(self.scene, key)
        return self._guidance[key]

    def checker(self, attached: bool) -> CollisionChecker:
        return self.carried if attached else self.free

    def checker_named(self, name: str) -> CollisionChecker:
        """``"free"``, ``"carried"``, ``"grasp_line"``, ``"lift_line"`` or ``"place_line"``."""
        if name not in CHECKERS:
            raise KeyError(f"no checker {name!r} (one of {', '.join(CHECKERS)})")
        return getattr(self, name)

    def q(self, name: str) -> np.ndarray:
        """Joint configuration of key pose ``name``.

        Raises
        ------
        KeyPoseError
            If the pose has no valid configuration.
        """
        k = self.key[name]
        if k.q is None:
            raise KeyPoseError(self.source, k.name, k.reason)
        return np.array(k.q, dtype=float)

    def key_pose_failures(self) -> list[str]:
        """``"key pose <name>: <reason>"`` of every key pose without a valid configuration,
        in task order (what ``check`` reports; empty when the task can be planned)."""
        return [f"key pose {k.name}: {k.reason}" for k in self.key.values() if k.q is None]

    def require_key_poses(self) -> World:
        """This world, if every key pose has a configuration.

        Raises
        ------
        KeyPoseError
            Naming the file and the first key pose (in task order) without one.
        """
        for k in self.key.values():
            if k.q is None:
                raise KeyPoseError(self.source, k.name, k.reason)
        return self

    @property
    def source(self) -> str:
        """The problem file as the user named it (for messages)."""
        return self.problem.scene.source or str(self.problem.file)

    @property
    def step(self) -> float:
        """S0 in state units: the protocol's initial step over the lever arm."""
        return self.problem.benchmark.initial_step / self.lever_arm


def lever_arm(robot) -> float:
    """L [m]: joint 2's axis to the TCP at mid-stroke, √(a2² + d3_mid²) + d6 + tcp_offset
    (a URDF arm: its own ``lever_arm()``, the same distances along its chain)."""
    if robot.spec.urdf is not None:
        return robot.lever_arm()
    dh = robot.spec.dh
    d3_mid = 0.5 * (robot.lower[2] + robot.upper[2]) + dh[2].d
    return math.hypot(dh[2].a, d3_mid) + dh[5].d + robot.tcp_offset


@contextmanager
def _problem_errors(problem: Problem, where: str):
    """Turn a ValueError raised while building from ``problem`` into a one-line
    :class:`~asdtrrt_ompl.errors.ProblemError` naming the file (a ProblemError passes)."""
    try:
        yield
    except ProblemError:
        raise
    except ValueError as exc:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        prefix = "" if message.startswith(("robot.", "scene.", "pipe.", "task.")) else \
            f"{where}: "
        raise ProblemError(f"{problem.file}: {prefix}{message}") from None


def build_robot(problem: Problem) -> Robot | UrdfRobot:
    """The arm of ``problem`` (with its pipe body): the DH arm, or the URDF arm."""
    with _problem_errors(problem, "robot"):
        if problem.robot.urdf is not None:
            return UrdfRobot(problem.robot, problem.pipe,
                             self_clearance=problem.safety.self_clearance)
        return Robot(problem.robot, problem.pipe)


def build_scene(problem: Problem) -> Scene:
    """The collision scene of ``problem``."""
    with _problem_errors(problem, "scene"):
        return Scene.from_spec(problem.scene, problem.pipe)


#: The checkers of a world by name (:meth:`World.checker_named`).
CHECKERS = ("free", "carried", "grasp_line", "lift_line", "place_line")

#: The gripper's body name (it meets the pipe it grasps on the grasp line).
GRIPPER = "gripper"


def contact_exemptions(problem, robot=None) -> dict[str, tuple[tuple[str, str], ...]]:
    """The exempt pairs of each line checker (module docstring); the gripper is a URDF arm's
    ``gripper_bodies`` (the bodies of its grasp frame's link)."""
    contacts = problem.task.contacts
    grippers = getattr(robot, "gripper_bodies", (GRIPPER,))
    return {"grasp_line": tuple((g, GRASP_PIPE) for g in grippers),
            "lift_line": tuple((PIPE, n) for n in contacts.lift_support),
            "place_line": tuple((PIPE, n) for n in contacts.place_support)}


# One entry: the last problem object and its world (identity, not equality: a problem
# loaded again is a new world).
_WORLD: list[tuple[Problem, World]] = []


def build_world(problem: Problem) -> World:
    """The world of ``problem`` (cached for the last problem object; key poses resolved)."""
    if _WORLD and _WORLD[0][0] is problem:
        return _WORLD[0][1]
    robot = build_robot(problem)
    scene = build_scene(problem)
    clearances = clearances_of(problem)
    exempt = contact_exemptions(problem, robot)
    # A robot body that overlaps a scene object in every configuration (a mount inside an
    # obstacle), or keeps less than its clearance, is a fault of the problem file: say so in
    # one line.
    with _problem_errors(problem, "robot.mount / scene"):
        checkers = {
            "free": CollisionChecker(robot, scene, False, clearances=clearances),
            "carried": CollisionChecker(robot, scene, True, clearances=clearances),
            "grasp_line": CollisionChecker(robot, scene, False, clearances=clearances,
                                           exempt=exempt["grasp_line"]),
            "lift_line": CollisionChecker(robot, scene, True, clearances=clearances,
                                          exempt=exempt["lift_line"]),
            "place_line": CollisionChecker(robot, scene, True, clearances=clearances,
                                           exempt=exempt["place_line"])}
    key = {k.name: k for k in key_pose_configurations(problem, robot, checkers)}
    world = World(problem, robot, scene, **checkers, clearances=clearances, exempt=exempt,
                  key=key, lever_arm=lever_arm(robot), carry_axis=tuple(problem.task.carry_axis))
    _WORLD[:] = [(problem, world)]
    return world


__all__ = ["CHECKERS", "GRIPPER", "World", "build_robot", "build_scene", "build_world",
           "contact_exemptions", "lever_arm"]
