"""The task's segments: their order, the record of a planned or straight segment, the
end-effector path length.

The task
--------
a1 (start, above the bin) → c1 straight down, free arm → **grasp** (the pipe lying in the
bin stops being an obstacle, the robot's pipe body becomes active) → c2 (= c1) → a2 (= a1)
straight up → f (gripper flipped to face the wall; optional) → d (in front of the bracket) →
e straight onto the bracket → **release**.  The ``home`` key pose is not part of the task; it
is the start of the benchmark's second experiment (``roadway-approach``: home → a1, free
arm, 6-D joint space).

Each segment has its checker (:func:`segment_checker_name`): the straight lines that end in
a contact (grasp a1 → c1, lift c2 → a2, place d → e) the world's line checkers, which exempt
exactly that contact from the clearance; the planned segments the free or carried checker.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from asdtrrt_ompl.collision.world import World

#: The checker of each straight segment (by the world's checker names), and what it is.
LINE_CHECKERS = {"a1-c1": "grasp_line", "c2-a2": "lift_line", "d-e": "place_line"}
LINE_NAMES = {"a1-c1": "the straight grasp line a1 -> c1", "c2-a2": "the straight lift line "
              "c2 -> a2", "d-e": "the straight place line d -> e"}


def segment_checker_name(name: str, attached: bool) -> str:
    """The world's checker (:meth:`World.checker_named`) of segment ``name``."""
    return LINE_CHECKERS.get(name, "carried" if attached else "free")


def task_segments(world: World) -> list[tuple[str, str, str, str, bool]]:
    """(name, kind, from, to, pipe attached) of the task, in order."""
    has_f = "f" in world.key
    segs = [("a1-c1", "straight", "a1", "c1", False),
            ("c2-a2", "straight", "c2", "a2", True)]
    if has_f:
        segs += [("a2-f", "planned", "a2", "f", True), ("f-d", "planned", "f", "d", True)]
    else:
        segs += [("a2-d", "planned", "a2", "d", True)]
    segs += [("d-e", "straight", "d", "e", True)]
    return segs


@dataclass(frozen=True, eq=False)
class SegmentResult:
    """One segment of the task.

    Attributes
    ----------
    name, kind : str
        ``"a2-f"``…; ``"planned"`` or ``"straight"``.
    pipe_attached : bool
    waypoints : numpy.ndarray
        Certified joint polyline (K, 6).
    planning_time_s : float
        Solve time of the planner [s] (0 for straight segments).
    wall_time_s : float
        Everything for this segment (planning, simplification, densification, checks) [s].
    info : dict
        Per-segment facts for the summary.
    """

    name: str
    kind: str
    pipe_attached: bool
    waypoints: np.ndarray
    planning_time_s: float
    wall_time_s: float
    info: dict = field(default_factory=dict)


def ee_path_length(robot, Q: np.ndarray) -> float:
    """Length [m] of the end-effector (TCP) polyline through FK of the rows of ``Q``."""
    P = robot.fk_batch(np.atleast_2d(Q))[:, :3, 3]
    return float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1)))


__all__ = ["LINE_CHECKERS", "LINE_NAMES", "SegmentResult", "ee_path_length",
           "segment_checker_name", "task_segments"]
