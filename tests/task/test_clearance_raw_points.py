"""The executed trajectory keeps the safety clearance from the scan's raw points.

The planner sees a scan as an OcTree of 50 mm leaves; every raw point lies inside an
occupied leaf, so a body that keeps its distance from the leaves keeps it from the points.
This checks that on the trajectory itself, with nothing of the checker: a scan with the
scan-scale study's clutter (its slab and ledge beside the placed pipe, its rubble heap under
the pipe's way) is written to a file, planned as ``plan`` plans it, and the retimed
trajectory is sampled every :data:`DT` between its knots; at every sample every body of the
arm (and the pipe while it is held) is measured against the raw points with the exact
point-to-shape distances of :mod:`asdtrrt_ompl.studies.scan_scale.raw_clearance`.  Each must
keep the safety clearance (the pipe: plus its swing allowance) less :data:`NUMERICAL`, the
same numerical tolerance ``tests/task/test_clearance_kept.py`` documents.
"""

from __future__ import annotations

import numpy as np
import pytest

from asdtrrt_ompl.collision.safety import POINT_CLOUD, clearances_of
from asdtrrt_ompl.problem.roadway import load_problem
from asdtrrt_ompl.studies.scan_scale.raw_clearance import RawCloudDistance
from asdtrrt_ompl.studies.scan_scale.run import scan_problem
from asdtrrt_ompl.studies.scan_scale.scans import write_scan
from asdtrrt_ompl.task.plan import find_planner_config, run_task

#: Sampling step [s] of the measurement (25 times the 100 ms of trajectory.csv).
DT = 0.004
#: What a measured distance may fall short of its requirement [m] (numerical tolerance).
NUMERICAL = 1e-5
#: Points of the scan: dense enough that its clutter is seen (thousands of leaves).
POINTS = 40_000


@pytest.mark.slow
def test_the_trajectory_keeps_its_clearance_from_the_raw_points(tmp_path, roadway_path,
                                                                roadway_problem):
    scan = write_scan(tmp_path / "scan.npy", roadway_problem.scene, POINTS, 5, "npy")
    problem = load_problem(scan_problem(roadway_path, scan, tmp_path / "scan.yaml"))
    result = run_task(problem, find_planner_config("ASDTRRT"), 1, 30.0, "toppra")
    assert result.success, result.message
    plan = result.plan
    raw = np.load(scan).astype(float) * 1e-3            # the file's raw points [m]
    from asdtrrt_ompl.collision.world import build_world

    world = build_world(problem)
    # The planner saw the occupied voxels' centres, not the raw points.
    assert world.scene.cloud.raw_points == POINTS
    assert len(world.scene.points) == world.scene.cloud.voxels < POINTS
    measure = RawCloudDistance(world.robot, raw)
    need = clearances_of(problem)
    traj = plan.trajectory
    t = np.append(np.arange(0.0, traj.duration, DT), traj.duration)
    q, _, _ = traj.sample(t)
    attached = t >= plan.grasp_time_s - 1e-9
    worst = (np.inf, None)
    for ti, qi, held in zip(t, q, attached, strict=True):
        for body, d in measure.distances(qi, bool(held)).items():
            margin = d - need.env(body, POINT_CLOUD)
            if margin < worst[0]:
                worst = (margin, (float(ti), body, d))
    assert worst[0] >= -NUMERICAL, f"a body comes too near the raw points: {worst[1]}"
    # The scan is what the least clearance is measured against: the plan passes within
    # half a metre of the raw points (the wall and the clutter beside the placed pipe).
    assert worst[1][2] < measure.reach
