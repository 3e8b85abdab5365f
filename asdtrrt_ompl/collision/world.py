"""The one place that builds the world of a roadway problem: robot, scene, checkers, key poses.

:func:`build_world` gives a frozen :class:`World` (cached for the last problem object, so
the command line, the task and the benchmark's experiments of one problem share one set of
checkers); :func:`build_robot` and :func:`build_scene` are the cheaper builders for the
commands that need no checker (``export``, ``workspace``).

A key pose without a valid configuration does not stop the build: ``check`` reports every
key pose with its reason, while the task asks :meth:`World.require_key_poses` (or
:meth:`World.q`), which raise :class:`~asdtrrt_ompl.errors.SegmentError` naming
``key pose <name>``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.collision.keyposes import KeyConfiguration, key_pose_configurations
from asdtrrt_ompl.errors import ProblemError, SegmentError
from asdtrrt_ompl.model.robot import Robot
from asdtrrt_ompl.model.scene import Scene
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
    key : mapping of str to KeyConfiguration
        Every key pose of the task in task order (``f`` only if the file has it); a pose
        without a valid configuration has ``q`` None and its ``reason``.
    lever_arm : float
        L [m] of :func:`lever_arm`.
    carry_axis : tuple of 3 floats
        Direction the carried pipe's axis keeps.
    """

    problem: Problem
    robot: Robot
    scene: Scene
    free: CollisionChecker
    carried: CollisionChecker
    key: Mapping[str, KeyConfiguration]
    lever_arm: float
    carry_axis: tuple[float, float, float]

    def checker(self, attached: bool) -> CollisionChecker:
        return self.carried if attached else self.free

    def q(self, name: str) -> np.ndarray:
        """Joint configuration of key pose ``name``.

        Raises
        ------
        SegmentError
            If the pose has no valid configuration (segment ``key pose <name>``).
        """
        k = self.key[name]
        if k.q is None:
            raise SegmentError(f"key pose {k.name}", k.reason)
        return np.array(k.q, dtype=float)

    def require_key_poses(self) -> World:
        """This world, if every key pose has a configuration.

        Raises
        ------
        SegmentError
            Naming the first key pose (in task order) without one.
        """
        for k in self.key.values():
            if k.q is None:
                raise SegmentError(f"key pose {k.name}", k.reason)
        return self

    @property
    def step(self) -> float:
        """S0 in state units: the protocol's initial step over the lever arm."""
        return self.problem.benchmark.initial_step / self.lever_arm


def lever_arm(robot) -> float:
    """L [m]: joint 2's axis to the TCP at mid-stroke, √(a2² + d3_mid²) + d6 + tcp_offset."""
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


def build_robot(problem: Problem) -> Robot:
    """The arm of ``problem`` (with its pipe body)."""
    with _problem_errors(problem, "robot"):
        return Robot(problem.robot, problem.pipe)


def build_scene(problem: Problem) -> Scene:
    """The collision scene of ``problem``."""
    with _problem_errors(problem, "scene"):
        return Scene.from_spec(problem.scene, problem.pipe)


# One entry: the last problem object and its world (identity, not equality: a problem
# loaded again is a new world).
_WORLD: list[tuple[Problem, World]] = []


def build_world(problem: Problem) -> World:
    """The world of ``problem`` (cached for the last problem object; key poses resolved)."""
    if _WORLD and _WORLD[0][0] is problem:
        return _WORLD[0][1]
    robot = build_robot(problem)
    scene = build_scene(problem)
    # A robot body that overlaps a scene object in every configuration (a mount inside an
    # obstacle) is a fault of the problem file: say so in one line.
    with _problem_errors(problem, "robot.mount / scene"):
        free = CollisionChecker(robot, scene, pipe_attached=False)
        carried = CollisionChecker(robot, scene, pipe_attached=True)
    key = {k.name: k for k in key_pose_configurations(problem, robot, free, carried)}
    world = World(problem, robot, scene, free, carried, key, lever_arm(robot),
                  tuple(problem.task.carry_axis))
    _WORLD[:] = [(problem, world)]
    return world


__all__ = ["World", "build_robot", "build_scene", "build_world", "lever_arm"]
