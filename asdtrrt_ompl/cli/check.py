"""The ``check`` command: validate a problem file, summarise it, check every key pose."""

from __future__ import annotations

import sys


def check_command(args) -> int:
    """Validate the file, summarise robot, scene and task, check every key pose.

    Exit 0 when every key pose is reachable and collision-free, else 1 with one line on
    stderr naming the first failing pose.
    """
    import numpy as np

    from asdtrrt_ompl.collision.world import build_world
    from asdtrrt_ompl.problem.roadway import load_problem, to_display_units

    problem = load_problem(args.problem)
    world = build_world(problem)
    scene = world.scene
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
    failures = []
    for kp in world.key.values():
        if kp.q is None:
            failures.append(f"key pose {kp.name}: {kp.reason}")
            print(f"task     {kp.name:5s} FAILED: {kp.reason}")
            continue
        clearance = world.checker(kp.pipe_attached).clearance(kp.q)
        print(f"task     {kp.name:5s} ok  pipe {'attached' if kp.pipe_attached else 'free    '} "
              f"clearance {clearance * 1000:7.1f} mm  q = "
              f"{np.round(to_display_units(rs, kp.q), 1).tolist()}")
    if failures:
        print(f"check failed: {failures[0]}" + (f" (and {len(failures) - 1} more)"
                                                if len(failures) > 1 else ""), file=sys.stderr)
        return 1
    print("check passed: every key pose is reachable and collision-free")
    return 0


__all__ = ["check_command"]
