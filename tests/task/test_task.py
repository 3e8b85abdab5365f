"""The pipe-installation task (asdtrrt_ompl.task.plan): planned once per retimer, checked here.

The checks below are the test's own (fresh checkers, its own sampling), independent of the
re-check the task runs on itself.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import pytest

from asdtrrt_ompl.cli.main import main
from asdtrrt_ompl.collision.carry import pipe_tilt_batch
from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.errors import SegmentError
from asdtrrt_ompl.outputs.summary import current_summary
from asdtrrt_ompl.outputs.trajectory_csv import csv_columns, read_trajectory_csv
from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.task.planned import plan_segment
from asdtrrt_ompl.task.roadway import roadway_experiments
from asdtrrt_ompl.trajectory import limit_ratios

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def problem(roadway_problem):
    return roadway_problem


@pytest.fixture(scope="module")
def world(roadway_world):
    return roadway_world


@pytest.fixture(scope="module")
def plans(task_plans):
    return task_plans


@pytest.fixture(scope="module")
def checkers(world):
    # Fresh checkers: nothing shared with the ones the task planned with.
    return (CollisionChecker(world.robot, world.scene, pipe_attached=False),
            CollisionChecker(world.robot, world.scene, pipe_attached=True))


@pytest.mark.parametrize("retime", ["toppra", "quintic"])
def test_limits_hold_between_control_cycles(plans, world, retime):
    plan = plans[retime].plan
    traj = plan.trajectory
    assert np.array_equal(traj.segment_times[[0, -1]], [0.0, traj.duration])
    assert traj.segment_times[1] == pytest.approx(plan.grasp_time_s)
    mass, cap = world.problem.pipe.mass, world.problem.robot.payload_capacity
    np.testing.assert_allclose(plan.v_limits[1], plan.v_limits[0] * (1 - mass / cap))
    vr, ar = limit_ratios(traj, plan.v_limits, plan.a_limits, dt=0.001)
    assert vr <= 1.0 and ar <= 1.0
    assert max(vr, ar) > 0.9      # and the limits are used


@pytest.mark.parametrize("retime", ["toppra", "quintic"])
def test_pipe_level_and_no_collision_dense(plans, world, checkers, retime):
    plan = plans[retime].plan
    traj = plan.trajectory
    free, carried = checkers
    t = np.append(np.arange(0.0, traj.duration, 0.004), traj.duration)
    q, _, _ = traj.sample(t)
    held = t >= plan.grasp_time_s
    tilt = pipe_tilt_batch(world.robot, q[held], world.carry_axis)
    assert math.degrees(tilt.max()) <= 0.5
    for ti, qi, h in zip(t, q, held, strict=True):
        assert (carried if h else free).is_valid(qi), f"collision at t = {ti:.3f} s"


@pytest.mark.parametrize("retime", ["toppra", "quintic"])
def test_rest_at_start_grasp_and_release(plans, world, retime):
    plan = plans[retime].plan
    traj = plan.trajectory
    times = np.array([0.0, plan.grasp_time_s, traj.duration])
    q, qd, _ = traj.sample(times)
    assert np.max(np.abs(qd)) < 1e-9
    # Just before the grasp and just after it the arm moves slowly (it was at rest).
    _, qd_near, _ = traj.sample(np.array([plan.grasp_time_s - 1e-4, plan.grasp_time_s + 1e-4]))
    assert np.max(np.abs(qd_near)) < 1e-2
    np.testing.assert_allclose(q[0], world.q("a1"), atol=1e-9)
    np.testing.assert_allclose(q[1], world.q("c1"), atol=1e-9)
    np.testing.assert_allclose(q[2], world.q("e"), atol=1e-9)


def test_targets(plans):
    toppra, quintic = plans["toppra"], plans["quintic"]
    assert toppra.ee_path_length_mm <= 6280
    assert toppra.duration_s <= 0.5 * 142
    assert toppra.duration_s <= 0.8 * quintic.duration_s
    # The same path: the two retimers' alternatives agree with each other's results.
    assert toppra.plan.alternative["duration_s"] == pytest.approx(quintic.duration_s,
                                                                   rel=1e-6)


def test_plan_command_writes_a_result(roadway_plan_dir):
    out, err = roadway_plan_dir    # plan --seed 1: AS-DTRRT and TOPP-RA are the defaults
    table = read_trajectory_csv(out / "trajectory.csv")
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header == csv_columns(6)
    assert np.allclose(np.diff(table.times)[:-1], 0.1)
    assert table.pipe_attached[0] == 0 and table.pipe_attached[-1] == 1
    summary = json.loads((out / "summary.json").read_text())
    for key in ("planner", "retime", "planning_time_s", "ee_path_length_mm", "duration_s",
                "max_velocity_ratio", "max_acceleration_ratio", "max_pipe_tilt_deg",
                "min_clearance_m", "segments"):
        assert key in summary, key
    assert [s["name"] for s in summary["segments"]] == ["a1-c1", "c2-a2", "a2-f", "f-d", "d-e"]
    assert summary["max_velocity_ratio"] <= 1.0 and summary["max_pipe_tilt_deg"] <= 0.5
    # Written in the current shape only; the committed plan of this very command, written
    # before each key appeared once, reads as the same values (its run's times aside).
    assert current_summary(summary) == summary
    # How the cloud was loaded: newer than the committed plan, so compared on its own.
    cloud = summary.pop("point_cloud")
    assert {k: cloud[k] for k in ("source", "raw_points", "resolution_m", "cropped_points")} \
        == {"source": "generated", "raw_points": 6000, "resolution_m": 0.05,
            "cropped_points": 0}
    assert 0 < cloud["voxels"] <= 6000 and cloud["load_time_s"] >= 0
    committed = json.loads((ROOT / "results" / "roadway-plan" / "toppra" / "summary.json")
                           .read_text())
    assert _timeless(current_summary(committed)) == _timeless(summary)
    for png in ("joint_curves.png", "ee_path_3d.png", "key_poses.png"):
        assert (out / png).stat().st_size > 10_000
    assert "segment a2-f" in err and "segment d-e" in err
    assert not [p for p in out.parent.iterdir() if p.name.startswith(".")]


#: What differs between two runs of one plan command: its times and where the file was.
RUN_KEYS = {"planning_time_s", "wall_time_s", "retime_time_s", "certify_time_s",
            "problem_path"}


def _timeless(doc):
    """``doc`` without :data:`RUN_KEYS` and without the planners' counters (the planners'
    own vocabulary, read by their own names)."""
    if isinstance(doc, dict):
        return {k: _timeless(v) for k, v in doc.items()
                if k not in RUN_KEYS and k != "planner_counters"}
    if isinstance(doc, list):
        return [_timeless(v) for v in doc]
    return doc


def test_failed_segment_exits_nonzero_and_writes_nothing(tmp_path, capsys, roadway_path):
    out = tmp_path / "fail"
    rc = main(["plan", str(roadway_path), "--planner", "RRTConnect", "--time", "1e-9",
               "--out", str(out)])
    assert rc == 1
    err = capsys.readouterr().err
    assert "segment a2-f" in err
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_roadway_experiments(problem):
    import ompl.geometric as og

    from asdtrrt_ompl.planners.registry import make_planner

    exps = {e.name: e for e in roadway_experiments(problem)}
    assert set(exps) == {"roadway-transport", "roadway-approach"}
    transport = exps["roadway-transport"].make_setup()
    assert transport.getSpaceInformation().getStateDimension() == 4
    params = exps["roadway-transport"].planner_params("ASDTRRT")
    assert "environment" in params and params["step_size"] > 0
    approach = exps["roadway-approach"]
    ss = approach.make_setup()
    assert ss.getSpaceInformation().getStateDimension() == 6
    params = approach.planner_params("RRTConnect")
    assert set(params) == {"range"}
    ss.setPlanner(make_planner("RRTConnect", ss.getSpaceInformation(), **params))
    ss.solve(10.0)
    assert ss.haveExactSolutionPath()
    path = og.PathGeometric(ss.getSolutionPath())
    metrics = approach.path_metrics(ss, path)
    assert metrics["ee path length mm REAL"] > 1000
    assert metrics["trajectory duration REAL"] > 0


class StartOnlyPlanner(ob.Planner):
    """Claims an exact solution that is only the start state (as AORRTC in ompl 2.0.1 does
    for a directly connectable query, with a zero-length path)."""

    def __init__(self, si, **_):
        super().__init__(si, "StartOnly")

    def solve(self, ptc):
        pdef = self.getProblemDefinition()
        start = self.getPlannerInputStates().nextStart()
        path = og.PathGeometric(self.getSpaceInformation())
        path.append(start)
        path.append(start)
        pdef.addSolutionPath(path, False, 0.0, self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)


def test_a_path_that_does_not_reach_the_goal_is_refused(world):
    """The segment's ends are never overwritten onto a path that does not reach them: that
    would add an unchecked start -> goal motion."""
    config = PlannerConfig("StartOnly", "StartOnly", factory=f"{__file__}:StartOnlyPlanner")
    with pytest.raises(SegmentError, match="does not run from the segment's start to its goal"):
        plan_segment(world, "a2-d", world.q("a2"), world.q("d"), True, config, 1, 5.0)
