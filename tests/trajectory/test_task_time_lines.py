"""Every line of ``plan``'s log in task time: the carried phase is retimed on its own clock
(it starts at rest at the grasp), but its certify and repair lines name the time from the
start of the task, as summary.json and the replay do."""

from __future__ import annotations

import re
from types import SimpleNamespace

import numpy as np

from asdtrrt_ompl.task import retiming
from asdtrrt_ompl.task.segments import SegmentResult
from asdtrrt_ompl.trajectory import retime_quintic, retime_toppra
from asdtrrt_ompl.trajectory.certify import Span, certify_trajectory

V, A = np.full(3, 1.0), np.full(3, 2.0)
WAYPOINTS = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, -0.3], [1.2, 1.5, 0.0]])


def _times(line: str) -> tuple[float, float]:
    lo, hi = re.search(r"\((\d+\.\d+)-(\d+\.\d+) s\)", line).groups()
    return float(lo), float(hi)


def test_certify_lines_add_the_start_time():
    traj = retime_quintic(WAYPOINTS, V, A)
    lines: list[str] = []
    certify_trajectory(traj, [Span("c2-a2", 0.0, traj.duration, lambda c, h: True)],
                       report=lines.append, start_time=10.0)
    (line,) = lines
    assert line.startswith("certify c2-a2 (10.00-")
    assert _times(line)[1] == round(10.0 + traj.duration, 2)


def test_toppra_repair_lines_add_the_start_time():
    lines: list[str] = []
    first = []

    def certify_once(traj):                 # one interval not proved, then all proved
        if first:
            return np.zeros(0)
        first.append(True)
        return np.array([0.5])

    retime_toppra(WAYPOINTS, V, A, certify=certify_once, report=lines.append,
                  start_time=7.0)
    (line,) = lines
    assert "first at t = 7.500 s" in line


def test_the_carried_phase_reports_from_the_grasp_time(monkeypatch):
    """retime_task with a stand-in world whose checkers prove everything: the carried
    phase's certify lines start where the free phase ends."""
    checker = SimpleNamespace(certificate=SimpleNamespace(covers_box=lambda c, h: True,
                                                          prepare=None),
                              is_valid=lambda q: True)
    world = SimpleNamespace(
        robot=SimpleNamespace(velocity_limits=lambda mass: np.full(6, 1.0),
                              acceleration_limits=lambda mass: np.full(6, 2.0)),
        problem=SimpleNamespace(pipe=SimpleNamespace(mass=200.0)), carry_axis=(1.0, 0, 0),
        checker_named=lambda name: checker)
    monkeypatch.setattr(retiming, "ee_path_length", lambda robot, q: 0.0)
    monkeypatch.setattr(retiming, "pipe_tilt_batch", lambda robot, q, axis: np.zeros(len(q)))
    q = np.array([[0.0] * 6, [0.5] * 6, [0.7, 0.2, 0.1, 0.0, 0.3, 0.5], [1.0] * 6])
    segments = [SegmentResult("a1-c1", "straight", False, q[:2], 0.0, 0.0),
                SegmentResult("c2-a2", "straight", True, q[1:3], 0.0, 0.0),
                SegmentResult("a2-d", "planned", True, q[2:], 0.0, 0.0)]
    lines: list[str] = []
    traj, t_grasp, *_ = retiming.retime_task(world, segments, "quintic", lines.append)
    spans = {line.split()[1]: _times(line) for line in lines if line.startswith("certify")}
    assert spans["a1-c1"][0] == 0.0 and spans["a1-c1"][1] == round(t_grasp, 2)
    assert spans["c2-a2"][0] == round(t_grasp, 2) > 0.0
    assert spans["a2-d"][1] == round(traj.duration, 2)
