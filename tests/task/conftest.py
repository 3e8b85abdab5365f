"""Plans of the whole task shared by the task tests (each takes seconds to make)."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def task_plans(roadway_problem):
    """``run_task`` with AS-DTRRT, seed 1, 30 s per segment, under both retimers, at the
    problem's own safety section."""
    from asdtrrt_ompl.task.plan import find_planner_config, run_task

    config = find_planner_config("ASDTRRT")
    out = {}
    for retime in ("toppra", "quintic"):
        result = run_task(roadway_problem, config, 1, 30.0, retime)
        assert result.success, result.message
        out[retime] = result
    return out
