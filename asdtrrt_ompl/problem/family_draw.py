"""One drawn scene of a roadway family: the base problem perturbed within the family's ranges.

:func:`draw_scene` takes one scene's NumPy ``Generator`` and returns the scene as the data
of an ordinary roadway problem file (mm, degrees: what :func:`scene_text` writes and
:func:`asdtrrt_ompl.problem.roadway.load_problem` reads) with the drawn parameters and the
scene's tightness.  It draws in the base scene's frame, where the bracket is on the +y wall,
and mirrors the whole scene in y (positions and orientations) when the bracket side drawn is
-y.  Whether a draw is usable (key poses reachable and free) is not decided here but by
:mod:`asdtrrt_ompl.task.family`, which redraws.

What moves with what: the vehicle carries the arm's mount, the pipe bin, the pipe in it and
the key poses home, a1, c1; the bracket carries d, e and f; wall clutter follows its wall,
roof clutter the roof.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
import yaml

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.family import FamilySpec
from asdtrrt_ompl.problem.fields import read_yaml

#: Largest pipe mass as a share of the arm's rated payload (eq (22) derates the limits by
#: the load share; the family stays well inside the arm's capacity).
MAX_LOAD_SHARE = 0.4
#: The bracket arms' spacing as a share of the pipe's length (the base scene: 2.4 m of 4 m).
BRACKET_SPACING = 0.6
VEHICLE_KEY_POSES = ("home", "a1", "c1")
BRACKET_KEY_POSES = ("d", "e", "f")


@dataclass(frozen=True)
class Base:
    """The base problem's data and the anchors the draw moves things relative to (mm)."""

    data: dict
    vehicle_xyz: tuple[float, float, float]
    vehicle_size: tuple[float, float, float]
    bracket_xyz: tuple[float, float, float]   # centre between the two bracket arms
    capacity: float                            # kg, robot.payload_capacity


@dataclass(frozen=True)
class DrawnScene:
    """A drawn scene: the problem file's data, the drawn parameters, its tightness."""

    data: dict
    params: dict
    gap_mm: float
    corridor_mm: float


def read_base(spec: FamilySpec) -> Base:
    """The family's base problem, checked to be a self-contained roadway scene the generator
    can perturb (one-line errors naming the family file's ``family.base``)."""
    top, _ = read_yaml(spec.base)
    data = top.data

    def refuse(what: str) -> ProblemError:
        return ProblemError(f"{spec.file}: family.base: {spec.base.name}: {what}")

    if "robot" not in data or not isinstance(data.get("scene"), dict):
        raise refuse("not a roadway problem (it needs 'robot' and 'scene')")
    scene = data["scene"]
    if "moveit_scene" in scene or (isinstance(scene.get("point_cloud"), dict)
                                   and "file" in scene["point_cloud"]):
        raise refuse("the scene refers to other files (moveit_scene, point_cloud.file); a "
                     "family base must be self-contained")
    try:
        obstacles = {o["name"]: o for o in scene["obstacles"]}
        arms = [obstacles["bracket_arm_1"]["xyz"], obstacles["bracket_arm_2"]["xyz"]]
        vehicle = scene["vehicle"]
        capacity = float(data["robot"]["payload_capacity"])
        bracket = tuple(float(np.mean([a[i] for a in arms])) for i in range(3))
        base = Base(data=data, vehicle_xyz=tuple(float(v) for v in vehicle["xyz"]),
                    vehicle_size=tuple(float(v) for v in vehicle["size"]),
                    bracket_xyz=bracket, capacity=capacity)
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise refuse(f"not the layout the generator perturbs (needs the obstacles "
                     f"bracket_arm_1/2, scene.vehicle, robot.payload_capacity): {exc!r}"
                     ) from None
    length_hi = spec.range("pipe.length")[1]
    mass_hi = length_hi / 1000 * spec.range("pipe.linear_mass")[1]
    if mass_hi > MAX_LOAD_SHARE * capacity:
        raise ProblemError(f"{spec.file}: family.ranges.pipe.linear_mass: a {length_hi:g} mm "
                           f"pipe would weigh up to {mass_hi:.0f} kg, over "
                           f"{MAX_LOAD_SHARE:g} x the arm's {capacity:g} kg payload")
    return base


class _Draw:
    """The scene's generator and the family's ranges."""

    def __init__(self, spec: FamilySpec, rng: np.random.Generator):
        self.spec, self.rng = spec, rng

    def __call__(self, key: str) -> float:
        lo, hi = self.spec.range(key)
        if isinstance(lo, int):
            return int(self.rng.integers(lo, hi + 1))
        return float(self.rng.uniform(lo, hi))

    def between(self, lo: float, hi: float) -> int:
        """A whole number in [lo, hi] (lo when the interval is empty)."""
        lo, hi = int(round(lo)), int(round(hi))
        return lo if hi <= lo else int(self.rng.integers(lo, hi + 1))


def draw_scene(spec: FamilySpec, base: Base, rng: np.random.Generator, name: str
               ) -> DrawnScene:
    """Draw one scene named ``name`` from ``rng`` (module docstring)."""
    draw = _Draw(spec, rng)
    W, H, L = draw("roadway.width"), draw("roadway.height"), draw("roadway.length")
    half = W // 2
    vsize = base.vehicle_size
    gap_wall = draw("vehicle.wall_gap")
    slack = max(0, int((L - vsize[0]) // 2) - 50)
    vx = L // 2 + int(np.clip(draw("vehicle.x_offset"), -slack, slack))
    vy = int(-half + gap_wall + vsize[1] / 2)
    shift = (vx - base.vehicle_xyz[0], vy - base.vehicle_xyz[1], 0.0)
    pipe_len = draw("pipe.length")
    mass = int(round(pipe_len / 1000 * draw("pipe.linear_mass")))
    zb = draw("bracket.height")
    bx = vx + draw("bracket.x_offset")
    side = spec.sides[int(rng.integers(len(spec.sides)))]
    arm_y = half - 200
    bracket_shift = (bx - base.bracket_xyz[0], arm_y - base.bracket_xyz[1],
                     zb - base.bracket_xyz[2])

    data = copy.deepcopy(base.data)
    data["name"] = name
    scene = data["scene"]
    scene["roadway"] = {**scene["roadway"], "length": L, "width": W, "height": H}
    scene["vehicle"] = {**scene["vehicle"], "xyz": [vx, vy, scene["vehicle"]["xyz"][2]]}
    data["robot"]["mount"]["xyz"] = _moved(data["robot"]["mount"]["xyz"], shift)
    data["pipe"] = {**data["pipe"], "length": pipe_len, "mass": mass}
    scene["grasp_pipe"]["xyz"] = _moved(scene["grasp_pipe"]["xyz"], shift)
    poses = data["task"]["key_poses"]
    for key, by in ((VEHICLE_KEY_POSES, shift), (BRACKET_KEY_POSES, bracket_shift)):
        for pose in key:
            if pose in poses:
                poses[pose]["tcp"] = _moved(poses[pose]["tcp"], by)
    obstacles = []
    for o in scene["obstacles"]:
        if o["name"].startswith("bin_"):
            o = {**o, "xyz": _moved(o["xyz"], shift)}
            if o["name"] == "bin_pipe_next":
                o["size"] = [o["size"][0], pipe_len]
            obstacles.append(o)
    spacing = int(round(BRACKET_SPACING * pipe_len))
    for i, dx in enumerate((-spacing // 2, spacing - spacing // 2), start=1):
        obstacles.append({"name": f"bracket_arm_{i}", "type": "box", "size": [100, 400, 100],
                          "xyz": [bx + dx, arm_y, zb]})
    edge = vy + int(vsize[1] / 2)
    clutter, counts, gap = _clutter(draw, L, W, H, zb, edge)
    obstacles += clutter
    scene["obstacles"] = obstacles
    cloud = dict(scene.get("point_cloud") or {"resolution": 50})
    radius = draw("cloud.bulge_radius")
    # The bulge sits on the bracket's rib beyond either end of the pipe laid on it.
    ends = (bx - pipe_len // 2 - radius - 100, bx + pipe_len // 2 + radius + 100)
    bulge_x = int(np.clip(ends[int(rng.integers(2))], 0, L))
    cloud.update(count=draw("cloud.count"), seed=int(rng.integers(0, 2**31 - 1)),
                 roughness=draw("cloud.roughness"),
                 bulge={"xyz": [bulge_x, half - 300, draw.between(1500, min(3500, H - 1000))],
                        "radius": radius})
    scene["point_cloud"] = cloud
    b = spec.benchmark
    data["benchmark"] = {**data.get("benchmark", {}), "runs": b.runs,
                         "time_limit": _whole(b.time_limit),
                         "quick": {"runs": b.quick_runs, "time_limit": _whole(b.quick_time_limit)}}
    if side == "-y":
        _mirror(data)
    params = {"roadway_width": W, "roadway_height": H, "roadway_length": L,
              "vehicle_wall_gap": gap_wall, "vehicle_x": vx, "bracket_height": zb,
              "bracket_x": bx, "bracket_side": side, "pipe_length": pipe_len,
              "pipe_mass": mass, **counts, "cloud_count": cloud["count"],
              "cloud_roughness": cloud["roughness"]}
    return DrawnScene(data=data, params=params, gap_mm=float(gap), corridor_mm=float(half - edge))


def _clutter(draw: _Draw, L: int, W: int, H: int, zb: int, edge: int):
    """The clutter obstacles (in the +y frame), their counts, and the corridor's vertical
    opening (:func:`corridor_gap`)."""
    half = W // 2
    out, counts = [], {}
    n = counts["roof_bolts"] = draw("roof_bolts.count")
    for i in range(n):
        out.append({"name": f"roof_bolt_{i + 1}", "type": "cylinder", "size": [20, 200],
                    "xyz": [draw.between(300, L - 300), draw.between(-half + 600, half - 600),
                            H - 100]})
    n = counts["installed_pipes"] = draw("installed_pipes.count")
    for i in range(n):
        r = draw("installed_pipes.radius")
        wall = 1 if draw.rng.integers(2) else -1
        z = draw.between(600, H - 900)
        if wall == 1 and zb - r - 250 < z < zb + r + 600:   # clear of the bracket
            z = zb + r + 600 if z >= zb else max(600, zb - r - 250)
        out.append({"name": f"installed_pipe_{i + 1}", "type": "cylinder", "size": [r, L],
                    "xyz": [L // 2, wall * (half - r - 75), z], "rpy": [0, 90, 0]})
    n = counts["cable_trays"] = draw("cable_trays.count")
    for i in range(n):
        wall = 1 if draw.rng.integers(2) else -1
        out.append({"name": f"cable_tray_{i + 1}", "type": "box", "size": [L, 400, 100],
                    "xyz": [L // 2, wall * (half - 200),
                            draw.between(max(2800, zb + 800), H - 700)]})
    hanging: list[float] = [H]
    n = counts["ducts"] = draw("ducts.count")
    for i in range(n):
        r = draw("ducts.radius")
        y = draw.between(-1500, 1500)
        out.append({"name": f"ventilation_duct_{i + 1}", "type": "cylinder", "size": [r, L],
                    "xyz": [L // 2, y, H - 100 - r], "rpy": [0, 90, 0]})
        if y + r > edge:                         # reaches into the corridor
            hanging.append(H - 100 - 2 * r)
    standing: list[float] = [0]
    n = counts["drill_masts"] = draw("drill_masts.count")
    for i in range(n):
        w, d, h = draw("drill_masts.width"), draw("drill_masts.depth"), draw("drill_masts.height")
        out.append({"name": f"drill_mast_{i + 1}", "type": "box", "size": [w, d, h],
                    "xyz": [draw.between(w / 2 + 100, L - w / 2 - 100),
                            draw.between(edge + d / 2 + 50, half - d / 2 - 600), h // 2]})
        standing.append(h)
    n = counts["fans"] = draw("fans.count")
    for i in range(n):
        sx, sy, hf = draw("fans.size"), draw("fans.size"), draw("fans.height")
        top = H - draw("fans.drop")
        out.append({"name": f"ventilation_fan_{i + 1}", "type": "box", "size": [sx, sy, hf],
                    "xyz": [draw.between(sx / 2 + 100, L - sx / 2 - 100),
                            draw.between(edge + sy / 2 + 100, half - sy / 2 - 300),
                            top - hf // 2]})
        hanging.append(top - hf)
    return out, counts, corridor_gap(hanging, standing)


def corridor_gap(hanging: list[float], standing: list[float]) -> float:
    """The scene's tightness [mm]: the vertical opening of the corridor between the vehicle
    and the bracket wall, the lowest bottom of what hangs in it (fans, a duct reaching into
    it; else the roof) minus the highest top of what stands in it (drill masts; else the
    floor).  The carried pipe, nearly as long as the stretch, overlaps all of them along the
    roadway, so it must pass through this opening on its way to the bracket."""
    return float(min(hanging) - max(standing))


def _moved(xyz, by) -> list:
    return [int(round(float(v) + float(d))) for v, d in zip(xyz, by, strict=True)]


def _mirror_rpy(rpy) -> list:
    """Orientation mirrored in the xz plane: M R M with M = diag(1, -1, 1) turns fixed-axis
    roll, pitch, yaw (a, b, c) into (-a, b, -c)."""
    a, b, c = (float(v) for v in rpy)
    flip = [0.0 if v == 0 else (v if abs(v) == 180 else -v) for v in (a, c)]
    return [_whole(flip[0]), _whole(b), _whole(flip[1])]


def _whole(v: float):
    return int(v) if float(v).is_integer() else v


def _mirror_xyz(xyz) -> list:
    return [xyz[0], -xyz[1] if xyz[1] else 0, xyz[2]]


def _mirror(data: dict) -> None:
    """Mirror the scene in y (the bracket goes to the -y wall), in place."""
    scene = data["scene"]
    mount = data["robot"]["mount"]
    mount["xyz"] = _mirror_xyz(mount["xyz"])
    mount["rpy"] = _mirror_rpy(mount.get("rpy", [0, 0, 0]))
    scene["vehicle"]["xyz"] = _mirror_xyz(scene["vehicle"]["xyz"])
    for o in scene["obstacles"]:
        o["xyz"] = _mirror_xyz(o["xyz"])
        if "rpy" in o:
            o["rpy"] = _mirror_rpy(o["rpy"])
    gp = scene["grasp_pipe"]
    gp["xyz"], gp["rpy"] = _mirror_xyz(gp["xyz"]), _mirror_rpy(gp["rpy"])
    bulge = scene["point_cloud"].get("bulge")
    if bulge:
        bulge["xyz"] = _mirror_xyz(bulge["xyz"])
    for pose in data["task"]["key_poses"].values():
        if "tcp" in pose:
            pose["tcp"] = _mirror_xyz(pose["tcp"])
            pose["rpy"] = _mirror_rpy(pose["rpy"])


def scene_text(scene: DrawnScene, header: str) -> str:
    """The scene as a problem file: ``header`` (comment lines) then the YAML (a pure
    function of the data: the same scene gives the same bytes)."""
    body = yaml.safe_dump(scene.data, sort_keys=False, default_flow_style=None, width=100,
                          allow_unicode=False)
    lines = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return lines + body


__all__ = ["BRACKET_SPACING", "MAX_LOAD_SHARE", "Base", "DrawnScene", "corridor_gap",
           "draw_scene", "read_base", "scene_text"]
