"""The scan-scale study's measuring children (run as their own processes by :mod:`.run`).

    python -m asdtrrt_ompl.studies.scan_scale.probe load PROBLEM
    python -m asdtrrt_ompl.studies.scan_scale.probe clearance PROBLEM PLAN_DIR SCAN

``load``: the time to read the problem and build its scene (the scan read, checked and
turned into the OcTree: what ``check`` and ``plan`` do before anything else), with the
point and OcTree leaf counts.  ``clearance``: the plan's least distance from the arm's and
the pipe's bodies to the scan's raw points (:mod:`.raw_clearance`), at every row of the
plan's ``trajectory.csv`` and :data:`SUBSTEPS` - 1 configurations between each two rows
(quintic Hermite interpolation of their positions, velocities and accelerations, where the
pipe is held or free at both), with the required distance of that body (the problem's
safety clearance, plus the pipe's swing allowance for the pipe).  Each prints one JSON
line; an error of the package is one line on stderr and exit status 2.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

#: Configurations measured per 100 ms row interval of trajectory.csv (10 ms apart).
SUBSTEPS = 10


def load_probe(problem_path: str) -> dict:
    """Time ``load_problem`` + ``build_scene`` (module docstring)."""
    from asdtrrt_ompl.collision.world import build_scene
    from asdtrrt_ompl.problem.roadway import load_problem

    start = time.perf_counter()
    problem = load_problem(problem_path)
    scene = build_scene(problem)
    load_s = time.perf_counter() - start
    leaves = 0 if scene.octree is None else len(scene.octree.toBoxes())
    return {"load_s": load_s, "points": int(len(scene.points)), "octree_leaves": leaves}


def hermite_samples(t, q, qd, qdd, attached, substeps: int = SUBSTEPS):
    """Rows and quintic Hermite points between them: (q (m, dof), attached (m,))."""
    out_q, out_att = [q[0]], [attached[0]]
    for k in range(len(t) - 1):
        h = t[k + 1] - t[k]
        if attached[k] == attached[k + 1] and h > 0:
            for s in np.arange(1, substeps) / substeps:
                out_q.append(_quintic(s, h, q[k], qd[k], qdd[k], q[k + 1], qd[k + 1],
                                      qdd[k + 1]))
                out_att.append(attached[k])
        out_q.append(q[k + 1])
        out_att.append(attached[k + 1])
    return np.array(out_q), np.array(out_att, dtype=bool)


def _quintic(s, h, p0, v0, a0, p1, v1, a1):
    """The quintic with the given ends' position, velocity, acceleration at s in [0, 1]."""
    h00 = 1 - 10 * s**3 + 15 * s**4 - 6 * s**5
    h10 = s - 6 * s**3 + 8 * s**4 - 3 * s**5
    h20 = 0.5 * s**2 - 1.5 * s**3 + 1.5 * s**4 - 0.5 * s**5
    h01 = 10 * s**3 - 15 * s**4 + 6 * s**5
    h11 = -4 * s**3 + 7 * s**4 - 3 * s**5
    h21 = 0.5 * s**3 - s**4 + 0.5 * s**5
    return (h00 * p0 + h10 * h * v0 + h20 * h * h * a0 + h01 * p1 + h11 * h * v1
            + h21 * h * h * a1)


def clearance_probe(problem_path: str, plan_dir: str, scan: str) -> dict:
    """The plan's least clearance to the raw points (module docstring)."""
    from asdtrrt_ompl.collision.safety import clearances_of
    from asdtrrt_ompl.collision.world import build_robot
    from asdtrrt_ompl.outputs.trajectory_csv import read_trajectory_csv
    from asdtrrt_ompl.problem.roadway import load_problem
    from asdtrrt_ompl.studies.scan_scale.raw_clearance import (
        RawCloudDistance,
        body_spheres,
        crop,
        crop_box,
    )
    from asdtrrt_ompl.studies.scan_scale.scans import read_scan_mm

    problem = load_problem(problem_path)
    robot = build_robot(problem)
    table = read_trajectory_csv(Path(plan_dir) / "trajectory.csv")
    q, attached = hermite_samples(table.times, table.q, table.qd, table.qdd,
                                  table.pipe_attached)
    box = crop_box([body_spheres(robot, q[attached == a], bool(a)) for a in (False, True)])
    points = crop((c * 1e-3 for c in read_scan_mm(Path(scan))), box)
    measure = RawCloudDistance(robot, points)
    need = clearances_of(problem)
    least = (np.inf, "", np.nan)
    for k, (qk, held) in enumerate(zip(q, attached, strict=True)):
        for body, d in measure.distances(qk, bool(held)).items():
            margin = d - need.env(body, "point_cloud")
            if margin < least[0]:
                least = (margin, body, d, k)
    margin, body, distance, _ = least
    return {"least_cloud_clearance_mm": distance * 1e3, "body": body,
            "required_mm": (distance - margin) * 1e3, "margin_mm": margin * 1e3,
            "samples": int(len(q)), "points_near": int(len(points))}


def main(argv: list[str]) -> int:
    from asdtrrt_ompl.errors import AsdtrrtError

    try:
        if argv[:1] == ["load"] and len(argv) == 2:
            result = load_probe(argv[1])
        elif argv[:1] == ["clearance"] and len(argv) == 4:
            result = clearance_probe(*argv[1:])
        else:
            print("usage: probe load PROBLEM | probe clearance PROBLEM PLAN_DIR SCAN",
                  file=sys.stderr)
            return 2
    except AsdtrrtError as exc:
        print(f"error: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 2
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    status = main(sys.argv[1:])
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)     # without nanobind's leak report at interpreter exit
