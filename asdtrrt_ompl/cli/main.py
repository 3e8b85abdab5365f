"""Command line: ``python -m asdtrrt_ompl {check,workspace,export,plan} PROBLEM ...``.

Also installed as the console script ``asdtrrt``.  Bad input ends in one line on stderr
naming the file and the field, with exit status 2; a failed check or plan exits 1.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from asdtrrt_ompl.errors import CommandError, ProblemError


def _world(problem):
    """Robot and scene built from a problem (imported here: they are heavy)."""
    from asdtrrt_ompl.model.robot import Robot
    from asdtrrt_ompl.model.scene import Scene

    robot = Robot(problem.robot, problem.pipe)
    scene = Scene.from_spec(problem.scene, problem.pipe)
    return robot, scene


def cmd_check(args) -> int:
    """Validate the file, summarise robot, scene and task, check every key pose."""
    import numpy as np

    from asdtrrt_ompl.collision.checker import CollisionChecker
    from asdtrrt_ompl.collision.keyposes import key_pose_configurations
    from asdtrrt_ompl.problem.roadway import load_problem, to_display_units

    problem = load_problem(args.problem)
    robot, scene = _world(problem)
    rs = problem.robot
    print(f"problem  {problem.name}  ({problem.file})")
    print(f"robot    {rs.name}: {len(rs.joints)} joints "
          f"({', '.join(f'{j.name}:{j.joint_type[0].upper()}' for j in rs.joints)}), "
          f"mount at {np.round(np.array(rs.mount_xyz) * 1000).astype(int).tolist()} mm")
    for j in rs.joints:
        unit, scale = ("deg", 180 / np.pi) if j.joint_type == "revolute" else ("mm", 1000)
        print(f"         {j.name:3s} [{j.lower * scale:8.1f}, {j.upper * scale:8.1f}] {unit}, "
              f"v_max {j.max_velocity * scale:.0f} {unit}/s, "
              f"a_max {j.max_acceleration * scale:.0f} {unit}/s^2")
    p = problem.pipe
    print(f"pipe     {p.length * 1000:.0f} mm x OD {p.outer_diameter * 1000:.0f} mm, "
          f"wall {p.wall_thickness * 1000:.0f} mm, {p.mass:.0f} kg "
          f"(limits derated x{1 - p.mass / rs.payload_capacity:.3f}, eq 22)")
    sc = problem.scene
    print(f"scene    roadway {sc.roadway_length * 1000:.0f} x {sc.roadway_width * 1000:.0f} x "
          f"{sc.roadway_height * 1000:.0f} mm, "
          f"{len(scene.obstacles)} primitives, {len(scene.points)} cloud points")
    free = CollisionChecker(robot, scene, pipe_attached=False)
    carried = CollisionChecker(robot, scene, pipe_attached=True)
    failures = []
    configs = key_pose_configurations(problem, robot, free, carried)
    for kp in configs:
        if kp.q is None:
            failures.append(f"key pose {kp.name}: {kp.reason}")
            print(f"task     {kp.name:5s} FAILED: {kp.reason}")
            continue
        checker = carried if kp.pipe_attached else free
        clearance = checker.clearance(kp.q)
        print(f"task     {kp.name:5s} ok  pipe {'attached' if kp.pipe_attached else 'free    '} "
              f"clearance {clearance * 1000:7.1f} mm  q = "
              f"{np.round(to_display_units(rs, kp.q), 1).tolist()}")
    if failures:
        print(f"check failed: {failures[0]}" + (f" (and {len(failures) - 1} more)"
                                                if len(failures) > 1 else ""), file=sys.stderr)
        return 1
    print("check passed: every key pose is reachable and collision-free")
    return 0


def cmd_workspace(args) -> int:
    """The paper's Monte Carlo workspace (Fig 5) as a picture and CSV."""
    import numpy as np

    from asdtrrt_ompl.model.robot import Robot
    from asdtrrt_ompl.model.workspace import (
        pipe_axis_segment,
        plot_workspace,
        sample_workspace,
        write_workspace_csv,
    )
    from asdtrrt_ompl.problem.roadway import load_problem

    problem = load_problem(args.problem)
    robot = Robot(problem.robot, problem.pipe)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    free = sample_workspace(robot, args.samples, rng, pipe_constraint=False)
    level = sample_workspace(robot, args.samples, rng, pipe_constraint=True)
    write_workspace_csv(out / "workspace.csv", free.points, level.points)
    # The green line of Fig 5: the pipe's axis at one pipe-level sample.
    axis = pipe_axis_segment(robot, level.joints[0]) if len(level.joints) else None
    plot_workspace(free.points, level.points, out / "workspace.png", pipe_axis=axis,
                   title=f"{problem.name}: Monte Carlo workspace, {args.samples} samples each "
                         f"(seed {args.seed})")
    print(f"wrote {out / 'workspace.png'} and {out / 'workspace.csv'} "
          f"({len(free.points)} free, {len(level.points)} pipe-level samples)")
    return 0


def cmd_export(args) -> int:
    """URDF of the arm and scene.json + scene_points.npy of the collision world."""
    from asdtrrt_ompl.model.scene import export_scene
    from asdtrrt_ompl.model.urdf import export_urdf
    from asdtrrt_ompl.problem.roadway import load_problem

    problem = load_problem(args.problem)
    robot, scene = _world(problem)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    export_urdf(robot, out / "robot.urdf")
    export_scene(scene, out)
    print(f"wrote {out / 'robot.urdf'}, {out / 'scene.json'}, {out / 'scene_points.npy'}")
    return 0


def cmd_plan(args) -> int:
    """Plan, retime and write the whole pipe-installation task."""
    from asdtrrt_ompl.task.plan import plan_command

    return plan_command(args)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="asdtrrt", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("check", help="validate a problem and check its key poses")
    p.add_argument("problem")
    p.set_defaults(func=cmd_check)
    p = sub.add_parser("workspace", help="Monte Carlo workspace picture (paper Fig 5)")
    p.add_argument("problem")
    p.add_argument("--samples", type=int, default=10000)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_workspace)
    p = sub.add_parser("export", help="write robot.urdf, scene.json, scene_points.npy")
    p.add_argument("problem")
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_export)
    p = sub.add_parser("plan", help="plan and retime the pipe-installation task")
    p.add_argument("problem")
    p.add_argument("--planner", default="ASDTRRT")
    p.add_argument("--retime", choices=("toppra", "quintic"), default="toppra")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--time", type=float, default=None,
                   help="planning time limit per segment [s] (default: the problem's)")
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_plan)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "samples", 1) is not None and getattr(args, "samples", 1) < 1:
        parser.error("--samples must be at least 1")
    try:
        return args.func(args)
    except ProblemError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except CommandError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1


def entry_point() -> None:
    """Console-script entry: run :func:`main` and exit with its status.

    nanobind reports "leaked instances" of OMPL objects at interpreter exit (noise, see
    NOTES-ompl.md); leaving with ``os._exit`` after flushing keeps a command's output to
    what it printed itself.
    """
    import os

    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    entry_point()
