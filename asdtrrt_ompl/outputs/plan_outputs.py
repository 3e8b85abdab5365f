"""What the ``plan`` command writes: trajectory.csv, summary.json and the pictures.

The trajectory is sampled at the 100 ms control cycle (:data:`CONTROL_DT`, §4.2) for the
CSV; the joint curves (Fig 17), the end-effector path (Fig 20) and the key poses
(Figs 15-16) are drawn from a 20 ms sampling.  ``summary.json`` holds the re-check, the
limits of both phases, the planner step, every segment and the paper's targets.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.task.plan import (
    MAX_TILT,
    PAPER_EE_PATH_MM,
    PAPER_OPERATION_TIME_S,
    TaskPlan,
    TaskResult,
)

#: Control cycle [s] (§4.2).
CONTROL_DT = 0.1


def summary_dict(result: TaskResult, config, retime: str, seed: int, time_limit: float,
                 world: World) -> dict:
    """The content of summary.json for a successful ``result``."""
    plan = result.plan
    c = plan.checks
    duration = plan.trajectory.duration
    segs = []
    for s in plan.segments:
        segs.append({"name": s.name, "kind": s.kind, "pipe_attached": s.pipe_attached,
                     "planning_time_s": s.planning_time, "wall_time_s": s.wall_time,
                     **s.info})
    alt = plan.alternative.get("duration_s")
    tilt_ok = c["max_pipe_tilt_deg"] <= math.degrees(MAX_TILT)
    targets = {
        "duration_s <= 0.5 x 142 s": {"value": duration, "bound": 0.5 * PAPER_OPERATION_TIME_S,
                                      "pass": duration <= 0.5 * PAPER_OPERATION_TIME_S},
        "ee_path_length_mm <= 6280": {"value": c["ee_path_length_mm"],
                                      "bound": PAPER_EE_PATH_MM,
                                      "pass": c["ee_path_length_mm"] <= PAPER_EE_PATH_MM},
        "max_pipe_tilt_deg <= 0.5": {"value": c["max_pipe_tilt_deg"], "bound": 0.5,
                                     "pass": tilt_ok},
    }
    if retime == "toppra" and alt:
        targets["duration_s <= 0.8 x quintic (same path)"] = {
            "value": duration, "bound": 0.8 * alt, "pass": duration <= 0.8 * alt}
    return {
        "problem": str(world.problem.file.name), "planner": config.display_name,
        "planner_algorithm": config.planner, "retime": retime, "seed": seed,
        "time_limit_per_segment_s": time_limit,
        "planning_time_s": result.planning_time, "wall_time_s": result.wall_time,
        "ee_path_length_mm": c["ee_path_length_mm"], "duration_s": duration,
        "grasp_time_s": plan.grasp_time,
        "max_velocity_ratio": c["max_velocity_ratio"],
        "max_acceleration_ratio": c["max_acceleration_ratio"],
        "max_pipe_tilt_deg": c["max_pipe_tilt_deg"], "min_clearance_m": c["min_clearance_m"],
        "collision_free": c["collision_free"], "checks": c,
        "alternative_retime": plan.alternative,
        "limits": {"free_phase": {"v": plan.v_limits[0].tolist(), "a": plan.a_limits[0].tolist()},
                   "carried_phase": {"v": plan.v_limits[1].tolist(),
                                     "a": plan.a_limits[1].tolist()},
                   "pipe_mass_kg": world.problem.pipe.mass,
                   "payload_capacity_kg": world.problem.robot.payload_capacity,
                   "derating_eq22": 1 - world.problem.pipe.mass
                   / world.problem.robot.payload_capacity},
        "planner_step": {"initial_step_m": world.problem.benchmark.initial_step,
                         "lever_arm_m": world.lever_arm, "range_state_units": world.step},
        "segments": segs, "targets": targets,
    }


def write_outputs(out_dir: Path, result: TaskResult, world: World, summary: dict) -> None:
    """trajectory.csv, summary.json and the pictures into ``out_dir`` (must exist)."""
    from asdtrrt_ompl.outputs.plots import plot_ee_path_3d, plot_joint_curves
    from asdtrrt_ompl.outputs.task_plots import plot_key_poses
    from asdtrrt_ompl.outputs.trajectory_csv import write_trajectory_csv

    plan = result.plan
    traj, robot = plan.trajectory, world.robot
    times, q, qd, qdd = traj.sample_uniform(CONTROL_DT)
    ee = robot.fk_batch(q)[:, :3, 3]
    attached = times >= plan.grasp_time - 1e-9
    write_trajectory_csv(out_dir / "trajectory.csv", times, q, qd, qdd, ee, attached)
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    tf = np.append(np.arange(0.0, traj.duration, 0.02), traj.duration)
    qf, qdf, qddf = traj.sample(tf)
    att_f = tf >= plan.grasp_time - 1e-9
    vl = np.where(att_f[:, None], plan.v_limits[1], plan.v_limits[0])
    al = np.where(att_f[:, None], plan.a_limits[1], plan.a_limits[0])
    events = {"grasp": plan.grasp_time}
    knots = _segment_end_times(plan)
    for name, t in knots.items():
        events[name] = t
    plot_joint_curves(tf, qf, qdf, qddf, robot.joint_types, vl, al,
                      out_dir / "joint_curves.png", events=events,
                      title=f"{summary['planner']} + {summary['retime']}: joint curves (Fig 17)")
    key_points = {n: robot.fk(world.q(n))[:3, 3] for n in ("a1", "c1", "f", "d", "e")
                  if n in world.key}
    plot_ee_path_3d(robot.fk_batch(qf)[:, :3, 3], key_points, out_dir / "ee_path_3d.png",
                    pipe_attached=att_f,
                    title=f"end-effector path, {summary['ee_path_length_mm']:.0f} mm (Fig 20)")
    poses = [(n, world.q(n), world.key[n].pipe_attached)
             for n in ("a1", "c1", "a2", "f", "d", "e") if n in world.key]
    plot_key_poses(world, poses, out_dir / "key_poses.png", path=robot.fk_batch(qf)[:, :3, 3])


def _segment_end_times(plan: TaskPlan) -> dict:
    """Arrival time at each segment's end key pose (from the retimed knot times)."""
    kt = plan.trajectory.knot_times
    free = [s for s in plan.segments if not s.pipe_attached]
    n_free = sum(len(s.waypoints) - 1 for s in free) + 1
    out = {}
    for attached, base in ((False, 0), (True, n_free)):
        idx = base - 1
        first = True
        for s in plan.segments:
            if s.pipe_attached != attached:
                continue
            idx += len(s.waypoints) if first else len(s.waypoints) - 1
            first = False
            end = s.name.split("-")[1]
            if end != "c1" and idx < len(kt):
                out[end] = float(kt[idx])
    out["release"] = plan.trajectory.duration
    return out


def write_command(out_dir: Path, line: str) -> None:
    """command.txt: the command line that reproduces the outputs."""
    (out_dir / "command.txt").write_text(line + "\n")


__all__ = ["CONTROL_DT", "summary_dict", "write_command", "write_outputs"]
