"""What the ``plan`` command writes: the trajectory, summary.json, the pictures, the replay.

The trajectory is sampled at the 100 ms control cycle (:data:`CONTROL_DT`, §4.2) for
``trajectory.csv``, for ``joint_trajectory.json`` (the same rows shaped as a ROS
``trajectory_msgs/JointTrajectory``, see :func:`joint_trajectory_msg`) and for
``replay.html`` (one animation key per row, :mod:`asdtrrt_ompl.outputs.replay`) and for the
ROS 2 bag ``rosbag/`` (:mod:`asdtrrt_ompl.outputs.ros_bag`: joint states, the trajectory,
the grasp and release, scene and least-clearance markers); the joint
curves (Fig 17), the end-effector path with the pipe-end traces (Figs 13, 20) and the key
poses (Figs 15-16) are drawn from a 20 ms sampling.  ``summary.json`` (the re-check, the
limits of both phases, the planner step, every segment and the paper's targets) is made
and read by :mod:`asdtrrt_ompl.outputs.summary`.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.task.plan import TaskPlan, TaskResult

#: Control cycle [s] (§4.2).
CONTROL_DT = 0.1


#: Key poses marked in the pictures and the replay, in task order.
KEY_POSES = ("a1", "c1", "a2", "f", "d", "e")


def joint_trajectory_msg(times, q, qd, qdd, joint_names, frame_id: str = "world") -> dict:
    """The samples as a ROS 2 ``trajectory_msgs/msg/JointTrajectory`` (a plain dict).

    ``header.stamp`` is zero (execute on receipt); each point has ``positions``,
    ``velocities``, ``accelerations`` (SI: rad or m per s^k), an empty ``effort`` and
    ``time_from_start`` as ``{sec, nanosec}``.  Written as JSON, the file is also valid
    YAML for ``ros2 topic pub`` and friends.
    """
    points = []
    for t, p, v, a in zip(times, q, qd, qdd, strict=True):
        ns = int(round(float(t) * 1e9))
        points.append({"positions": [float(x) for x in p],
                       "velocities": [float(x) for x in v],
                       "accelerations": [float(x) for x in a], "effort": [],
                       "time_from_start": {"sec": ns // 1_000_000_000,
                                           "nanosec": ns % 1_000_000_000}})
    return {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": frame_id},
            "joint_names": list(joint_names), "points": points}


def pipe_end_positions(robot, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World positions (n, 3) of the pipe's two ends when held at ``q`` (pipe axis = x6)."""
    T = robot.fk_batch(np.asarray(q, dtype=float))
    half = 0.5 * robot.pipe.length * T[:, :3, 0]
    return T[:, :3, 3] - half, T[:, :3, 3] + half


def write_outputs(out_dir: Path, result: TaskResult, world: World, summary: dict) -> None:
    """All files of the module docstring into ``out_dir`` (must exist)."""
    from asdtrrt_ompl.files import write_atomic
    from asdtrrt_ompl.outputs.plots import plot_ee_path_3d, plot_joint_curves
    from asdtrrt_ompl.outputs.replay import clearance_from_summary, write_replay
    from asdtrrt_ompl.outputs.task_plots import plot_key_poses, scene_outline
    from asdtrrt_ompl.outputs.trajectory_csv import read_trajectory_csv, write_trajectory_csv

    plan = result.plan
    traj, robot = plan.trajectory, world.robot
    times, q, qd, qdd = traj.sample_uniform(CONTROL_DT)
    ee = robot.fk_batch(q)[:, :3, 3]
    attached = times >= plan.grasp_time_s - 1e-9
    write_trajectory_csv(out_dir / "trajectory.csv", times, q, qd, qdd, ee, attached)
    trajectory_msg = joint_trajectory_msg(times, q, qd, qdd, robot.joint_names)
    write_atomic(out_dir / "joint_trajectory.json", json.dumps(trajectory_msg, indent=1) + "\n")
    write_atomic(out_dir / "summary.json", json.dumps(summary, indent=2) + "\n")
    write_plan_bag(out_dir, result, world, summary, times, q, qd, trajectory_msg)
    keys = {n: world.q(n) for n in KEY_POSES if n in world.key}
    # The replay is built from trajectory.csv as written, exactly as ``view`` rebuilds it,
    # so that ``view DIR --out X.html`` gives this page byte for byte.
    write_replay(out_dir / "replay.html", robot, world.scene,
                 *replay_inputs(read_trajectory_csv(out_dir / "trajectory.csv")),
                 title=replay_title(summary), key_points=replay_key_points(world.problem,
                                                                           robot),
                 clearance=clearance_from_summary(summary))
    tf = np.append(np.arange(0.0, traj.duration, 0.02), traj.duration)
    qf, qdf, qddf = traj.sample(tf)
    att_f = tf >= plan.grasp_time_s - 1e-9
    vl = np.where(att_f[:, None], plan.v_limits[1], plan.v_limits[0])
    al = np.where(att_f[:, None], plan.a_limits[1], plan.a_limits[0])
    events = {"grasp": plan.grasp_time_s}
    knots = _segment_end_times(plan)
    for name, t in knots.items():
        events[name] = t
    plot_joint_curves(tf, qf, qdf, qddf, robot.joint_types, vl, al,
                      out_dir / "joint_curves.png", events=events,
                      title=f"{summary['planner']} + {summary['retime']}: joint curves (Fig 17)")
    ee_f = robot.fk_batch(qf)[:, :3, 3]
    key_points = {n: robot.fk(qk)[:3, 3] for n, qk in keys.items() if n != "a2"}
    plot_ee_path_3d(ee_f, key_points, out_dir / "ee_path_3d.png", pipe_attached=att_f,
                    pipe_ends=pipe_end_positions(robot, qf),
                    outline=scene_outline(world.scene, with_grasp_pipe=False),
                    title=f"end-effector path, {summary['ee_path_length_mm']:.0f} mm, and the "
                          "pipe's ends (Figs 13, 20)")
    poses = [(n, world.q(n), world.key[n].pipe_attached)
             for n in KEY_POSES if n in world.key]
    plot_key_poses(world, poses, out_dir / "key_poses.png", path=ee_f)


def write_plan_bag(out_dir: Path, result: TaskResult, world: World, summary: dict, times, q,
                   qd, trajectory_msg: dict) -> Path:
    """``rosbag/``: the control-cycle rows, ``trajectory_msg`` (``joint_trajectory.json``),
    the grasp and release and the least clearance as a ROS 2 bag
    (:mod:`asdtrrt_ompl.outputs.ros_bag`)."""
    from asdtrrt_ompl.outputs.least_clearance import clearance_from_summary
    from asdtrrt_ompl.outputs.ros_bag import (
        BAG_DIR,
        plan_bag_messages,
        robot_urdf_text,
        write_bag,
    )

    plan, robot = result.plan, world.robot
    traj = plan.trajectory
    clearance = clearance_from_summary(summary)
    q_clearance = None
    if clearance is not None and 0.0 <= clearance["time_s"] <= traj.duration:
        q_clearance = traj.sample(np.array([clearance["time_s"]]))[0][0]
    messages = plan_bag_messages(
        robot, world.scene, robot_urdf_text(robot), times, q, qd, trajectory_msg,
        grasp_time_s=plan.grasp_time_s, release_time_s=traj.duration,
        q_release=traj.sample(np.array([traj.duration]))[0][0], clearance=clearance,
        q_clearance=q_clearance)
    return write_bag(out_dir / BAG_DIR, messages)


def replay_inputs(table) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(times, q, pipe_attached)`` of the replay from a trajectory table."""
    return table.times, table.q, table.pipe_attached


def replay_key_points(problem, robot) -> dict[str, np.ndarray]:
    """TCP positions [m] of the key poses marked in the replay, from the problem file."""
    return {n: robot.key_pose_transform(problem.task.key_poses[n])[:3, 3]
            for n in KEY_POSES if n in problem.task.key_poses}


def replay_title(summary: dict) -> str:
    """The replay page's title line from a ``summary.json`` dict."""
    return (f"{Path(summary.get('problem', 'problem')).stem}: {summary.get('planner', '?')} + "
            f"{summary.get('retime', '?')}, seed {summary.get('seed', '?')}: "
            f"{float(summary.get('duration_s', float('nan'))):.2f} s, TCP path "
            f"{float(summary.get('ee_path_length_mm', float('nan'))):.0f} mm")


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
    from asdtrrt_ompl.files import write_atomic

    write_atomic(out_dir / "command.txt", line + "\n")


__all__ = ["CONTROL_DT", "KEY_POSES", "joint_trajectory_msg", "pipe_end_positions",
           "replay_inputs", "replay_key_points", "replay_title", "write_command",
           "write_outputs", "write_plan_bag"]
