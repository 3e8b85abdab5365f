"""The ``check`` command: validate a problem file (roadway, 2-D map or roadway family) and
summarise it.

A roadway problem is summarised (robot, pipe, scene) and every key pose is solved and
checked; a 2-D map's bounds, obstacles, start and goal are shown with the clearance of start
and goal.  The kind is told by the file's top-level keys
(:func:`asdtrrt_ompl.bench.problem_kind`, the rule ``benchmark/run.py`` uses).
"""

from __future__ import annotations

import sys


def check_command(args) -> int:
    """Validate the file and summarise it; exit 0 when it can be planned on.

    Roadway: exit 0 when every key pose is reachable and collision-free, else 1 with one
    line on stderr naming the first failing pose.  2-D map: exit 0 (the loader already
    refuses a start or goal outside the bounds or inside an obstacle).
    """
    from asdtrrt_ompl.bench import problem_kind

    kind = problem_kind(args.problem)
    if kind in ("plane2d", "family") and getattr(args, "clearance", None) is not None:
        from asdtrrt_ompl.errors import UsageError

        raise UsageError(f"{args.problem}: --clearance applies to roadway problems (a 2-D "
                         "map or a family file has no safety section of its own)")
    if kind == "plane2d":
        return _check_plane2d(args.problem)
    if kind == "family":
        return _check_family(args.problem)
    return _check_roadway(args.problem, getattr(args, "clearance", None),
                          getattr(args, "robot_urdf", None))


def _check_family(path) -> int:
    """A roadway family file: its fields and base (the scenes are checked as they are
    drawn, by ``family`` and the benchmark)."""
    from asdtrrt_ompl.problem.family import load_family
    from asdtrrt_ompl.problem.family_draw import read_base

    spec = load_family(path)
    read_base(spec)
    print(f"family   {spec.name}  ({spec.file}): {spec.count} scenes from seed {spec.seed}, "
          f"base {spec.base.name}, bracket sides {', '.join(spec.sides)}")
    for key, (lo, hi) in spec.ranges:
        print(f"range    {key:24s} [{lo:g}, {hi:g}]")
    print(f"check passed: the family file is valid; 'family {path} --out DIR' draws and "
          "checks its scenes")
    return 0


def _check_plane2d(path) -> int:
    import numpy as np

    from asdtrrt_ompl.problem.plane2d import Plane2DGeometry, cloud_size, load_plane2d

    problem = load_plane2d(path)
    geometry = Plane2DGeometry(problem)
    print(f"problem  {problem.name}  ({problem.file}): 2-D map, lengths in mm")
    print(f"bounds   {list(problem.low)} .. {list(problem.high)} "
          f"({problem.max_extent:g} mm across)")
    print(f"checks   motions sampled every {problem.collision_resolution:g} mm; APF cloud "
          f"every {problem.cloud_spacing:g} mm ({cloud_size(problem)} points)")
    n_points = len(problem.points)
    print(f"obstacle {len(problem.rectangles)} rectangles, {len(problem.circles)} circles, "
          f"{n_points} points" + (f" (discs of radius {problem.point_radius:g})"
                                  if n_points else "")
          + ("" if problem.rectangles or problem.discs else " (an empty map)"))
    for key, xy in (("start", problem.start), ("goal", problem.goal)):
        p = np.asarray(xy, dtype=float)
        clearance = geometry.signed_distance(p)
        state = "free" if geometry.is_free(p) else "IN AN OBSTACLE"
        shown = "no obstacle" if clearance == float("inf") else f"{clearance:.2f} mm"
        print(f"{key:8s} {list(xy)} {state}, clearance {shown}")
    straight = geometry.segment_free(np.asarray(problem.start), np.asarray(problem.goal))
    print(f"straight start -> goal is {'free' if straight else 'blocked'}")
    b = problem.benchmark
    print(f"bench    {b.runs} runs of at most {b.time_limit:g} s, initial step "
          f"{b.initial_step:g} mm, at most {b.max_iterations} iterations")
    print("check passed: the map is valid and start and goal are free")
    return 0


def _check_roadway(path, clearance: float | None = None, robot_urdf=None) -> int:
    import numpy as np

    from asdtrrt_ompl.collision.nearest import pair_clearances
    from asdtrrt_ompl.collision.world import build_world
    from asdtrrt_ompl.errors import SegmentError
    from asdtrrt_ompl.problem.roadway import load_problem, to_display_units
    from asdtrrt_ompl.problem.safety import describe, with_clearance
    from asdtrrt_ompl.task.segments import task_segments
    from asdtrrt_ompl.task.straight import least_on_chords, straight_segment

    problem = load_problem(path, robot_urdf=robot_urdf)
    if clearance is not None:
        problem = with_clearance(problem, clearance)
    world = build_world(problem)
    scene = world.scene
    rs = problem.robot
    print(f"problem  {problem.name}  ({problem.file})")
    print(f"robot    {rs.name}: {len(rs.joints)} joints "
          f"({', '.join(f'{j.name}:{j.joint_type[0].upper()}' for j in rs.joints)}), "
          + (f"from {rs.urdf.urdf}" + (f" + {rs.urdf.srdf.name}" if rs.urdf.srdf else "")
             + ", first joint at" if rs.urdf is not None else "mount at")
          + f" {np.round(np.array(rs.mount_xyz) * 1000).astype(int).tolist()} mm")
    for j in rs.joints:
        unit, scale = ("deg", 180 / np.pi) if j.joint_type == "revolute" else ("mm", 1000)
        print(f"         {j.name:3s} [{j.lower * scale:8.1f}, {j.upper * scale:8.1f}] {unit}, "
              f"v_max {j.max_velocity * scale:.0f} {unit}/s, "
              f"a_max {j.max_acceleration * scale:.0f} {unit}/s^2")
    _print_matrix(getattr(world.robot, "collision_matrix", None))
    p = problem.pipe
    print(f"pipe     {p.length * 1000:.0f} mm x OD {p.outer_diameter * 1000:.0f} mm, "
          f"wall {p.wall_thickness * 1000:.0f} mm, {p.mass:.0f} kg "
          f"(limits derated x{1 - p.mass / rs.payload_capacity:.3f}, eq (22))")
    sc = problem.scene
    print(f"scene    roadway {sc.roadway_length * 1000:.0f} x {sc.roadway_width * 1000:.0f} x "
          f"{sc.roadway_height * 1000:.0f} mm, "
          f"{len(scene.obstacles)} primitives, {len(scene.points)} cloud points")
    if scene.cloud is not None:
        c = scene.cloud
        print(f"cloud    {c.source}: {c.raw_points} points -> {c.voxels} voxels of "
              f"{c.resolution * 1000:g} mm in {c.load_time_s:.2f} s, spanning "
              f"{c.extent_text()}"
              + (f" ({c.cropped_points} outside the crop box dropped)" if c.cropped_points
                 else ""))
    print(f"safety   {describe(problem.safety)} (+{world.clearances.pipe_allowance * 1000:.1f}"
          f" mm for the held pipe's swing); contacts exempt on their lines only")
    failures = world.key_pose_failures()
    for kp in world.key.values():
        if kp.q is None:
            print(f"task     {kp.name:5s} FAILED: {kp.reason}")
            continue
        checker = world.checker_named(kp.checker)
        pairs = pair_clearances(checker, kp.q)
        env = next((p for p in pairs if not p.arm_and_pipe and (p.body, p.obstacle)
                    not in checker.exempt), None)
        print(f"task     {kp.name:5s} ok  pipe {'attached' if kp.pipe_attached else 'free    '} "
              + (f"clearance {env.distance * 1000:7.1f} mm ({env.body} - {env.obstacle})"
                 if env is not None else "clearance -")
              + f", least margin {_margin(pairs[0], checker)}  q = "
              f"{np.round(to_display_units(rs, kp.q), 1).tolist()}")
    if not failures:
        for name, kind, a, b, attached in task_segments(world):
            if kind != "straight":
                continue
            try:
                W = straight_segment(world, name, world.q(a), world.q(b), attached)
            except SegmentError as exc:
                failures.append(str(exc))
                print(f"line     {name:5s} FAILED: {exc}")
                continue
            from asdtrrt_ompl.task.segments import segment_checker_name

            checker = world.checker_named(segment_checker_name(name, attached))
            worst = least_on_chords(checker, W, samples=8)
            print(f"line     {name:5s} ok  {len(W)} waypoints, least margin "
                  f"{_margin(worst, checker)}")
    if failures:
        print(f"check failed: {failures[0]}" + (f" (and {len(failures) - 1} more)"
                                                if len(failures) > 1 else ""), file=sys.stderr)
        return 1
    print("check passed: every key pose is reachable and keeps its clearance, and so does "
          "every straight line")
    return 0


def _print_matrix(matrix) -> None:
    """The self pairs a URDF arm without an SRDF does not check (or checks though MoveIt
    would not: ``Never``), one line each."""
    if matrix is None:
        return
    print(f"self     no SRDF: link pairs disabled as MoveIt's setup assistant does "
          f"({matrix.describe()})")
    width = max((len(p.link1) for p in matrix.pairs), default=0)
    for p in matrix.pairs:
        what = "still checked here (a sampled guess)" if p.checked else "not checked"
        print(f"         {p.link1:{width}s} - {p.link2:{width}s}  {p.reason:8s} {what}")


def _margin(p, checker) -> str:
    """A pair's margin, distance and requirement for the check's lines."""
    if p is None:
        return "-"
    exempt = (p.body, p.obstacle) in checker.exempt
    why = "exempt contact" if exempt else f"needs {p.required * 1000:.1f} mm"
    return (f"{p.margin * 1000:.1f} mm ({p.body} {p.distance * 1000:.1f} mm from "
            f"{p.obstacle}, {why})")


__all__ = ["check_command"]
