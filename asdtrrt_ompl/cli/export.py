"""The ``export`` command: the arm as URDF and the collision scene as JSON + point cloud."""

from __future__ import annotations

from pathlib import Path


def export_command(args) -> int:
    """URDF of the arm and scene.json + scene_points.npy of the collision world."""
    from asdtrrt_ompl.collision.world import build_robot, build_scene
    from asdtrrt_ompl.model.scene_io import export_scene
    from asdtrrt_ompl.model.urdf import export_urdf
    from asdtrrt_ompl.problem.roadway import load_problem

    problem = load_problem(args.problem)
    robot, scene = build_robot(problem), build_scene(problem)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    export_urdf(robot, out / "robot.urdf")
    export_scene(scene, out)
    print(f"wrote {out / 'robot.urdf'}, {out / 'scene.json'}, {out / 'scene_points.npy'}")
    return 0


__all__ = ["export_command"]
