"""The roadway file's rules beyond types and signs: bounds, and where things must be.

Used by :mod:`asdtrrt_ompl.problem.roadway` while it loads a file.  Positions come in SI (m)
and messages show them in the file's mm.  A thing "in the roadway" lies between the walls,
floor and roof (their thickness included); along x the section is open.
"""

from __future__ import annotations

from asdtrrt_ompl.problem.fields import Fields
from asdtrrt_ompl.problem.units import DEG, MM

#: Largest length or coordinate [mm] of the file (100 m: a roadway section, not a mine).
MAX_LENGTH_MM = 1e5
#: Largest revolute joint limit [deg] (a few turns either way).
MAX_ANGLE_DEG = 3600.0
#: Largest joint speed [deg/s or mm/s] and acceleration [deg/s^2 or mm/s^2].
MAX_RATE = 1e6
#: Largest mass or payload [kg].
MAX_MASS = 1e6
#: The least usable joint speed [deg/s, mm/s] and acceleration [deg/s^2, mm/s^2] of a
#: revolute and a prismatic joint, unloaded and derated by eq (22) while the pipe is carried
#: (``v_max (1 - m/m_max)``).  Below it the task is impractically slow and costly to
#: compute: the retimed trajectory and its dense re-check scale with 1/speed (760 of 800 kg
#: leaves the shipped arm 1 deg/s: a 180 s task retimed in 17 s; 799.9 kg leaves
#: 0.0025 deg/s: hours of motion, and no output for many minutes while it is retimed).  Such
#: a file is refused rather than warned about: no use of such a plan is known, and the user
#: would only wait for it.
MIN_SPEED = {"revolute": 0.5, "prismatic": 5.0}
#: Most primitive obstacles (each costs collision-grid and checker time; 3000 take over a
#: minute to check; dense clutter belongs in the point cloud).
MAX_OBSTACLES = 500
#: Leaves either side of the origin that an OcTree (16 levels, as coal's) can hold.
OCTREE_HALF_SPAN = 2**15
#: Height [m] of the generated cloud's scanner above the middle of the vehicle deck (the
#: sensor model is :mod:`asdtrrt_ompl.model.pointcloud`; the loader checks that the scanner
#: is inside the roadway, which fails at once when sizes are given in metres).
SENSOR_HEIGHT = 0.8


def usable_limits(f: Fields, joints, capacity: float, mass: float) -> None:
    """Every joint's speed and acceleration, unloaded and derated by eq (22) for the pipe,
    is at least :data:`MIN_SPEED`; the pipe is lighter than the payload capacity.

    ``joints`` are :class:`~asdtrrt_ompl.problem.roadway.JointSpec` (SI).
    """
    if mass >= capacity:
        raise f.error("pipe.mass", f"{mass:g} kg is not below the arm's "
                                   f"robot.payload_capacity {capacity:g} kg "
                                   "(eq (22) derates the limits by 1 - mass/capacity)")
    share = 1.0 - mass / capacity
    for i, joint in enumerate(joints):
        unit, scale = ("deg", DEG) if joint.joint_type == "revolute" else ("mm", MM)
        least = MIN_SPEED[joint.joint_type]
        for key, value, per in (("max_velocity", joint.max_velocity, "/s"),
                                ("max_acceleration", joint.max_acceleration, "/s^2")):
            given = value / scale
            if given < least:
                raise f.error(f"robot.joints[{i}].{key}", f"{given:g} {unit}{per} is below "
                              f"the least usable {least:g} {unit}{per} (slower, the task "
                              "takes hours and its retiming as long)")
            if given * share < least:
                raise f.error("pipe.mass", f"{mass:g} kg of robot.payload_capacity "
                              f"{capacity:g} kg leaves joint {joint.name} {given * share:.3g} "
                              f"{unit}{per} of its {given:g} {unit}{per} while carrying "
                              f"(eq (22): {key} x (1 - mass/capacity)), below the least "
                              f"usable {least:g} {unit}{per}: lighten the pipe or raise the "
                              "capacity")


def centre_in_roadway(f: Fields, key: str, xyz, box, roadway: str = "roadway") -> None:
    """A point lies between the walls, floor and roof (their thickness included).

    Along x the section is open, so up to one roadway length beyond either end is allowed;
    further out the thing is not in this roadway (and would blow up the collision grids).
    """
    length, width, height, wall = box
    y_max, eps = 0.5 * width + wall, 1e-9 * max(length, width, height)
    inside = (-length - eps <= xyz[0] <= 2 * length + eps and abs(xyz[1]) <= y_max + eps
              and -wall - eps <= xyz[2] <= height + wall + eps)
    if not inside:
        raise f.error(key, f"{[round(v / MM, 3) for v in xyz]} mm is not inside the "
                           f"{roadway} (x {-length / MM:g}..{2 * length / MM:g}, y "
                           f"+-{y_max / MM:g}, z {-wall / MM:g}..{(height + wall) / MM:g} mm, "
                           "walls included)")


def scanner_inside(f: Fields, xyz, size, length: float, width: float, height: float) -> None:
    """The generated cloud's scanner (SENSOR_HEIGHT above the deck centre) is in the roadway."""
    z = xyz[2] + 0.5 * size[2] + SENSOR_HEIGHT
    if z >= height:
        raise f.error("vehicle", f"the point-cloud scanner, {SENSOR_HEIGHT / MM:g} mm above "
                                 f"the deck at {(xyz[2] + 0.5 * size[2]) / MM:g} mm, would be "
                                 f"at or above the roof ({height / MM:g} mm): are the sizes "
                                 "in mm?")


def vehicle_fits(f: Fields, xyz, size, length: float, width: float, height: float) -> None:
    """The vehicle stands on or above the floor, below the roof, between the walls.

    Its ends may stick out of the modelled section along x (the roadway goes on there), but
    its centre lies inside it.
    """
    lo = [c - 0.5 * s for c, s in zip(xyz, size, strict=True)]
    hi = [c + 0.5 * s for c, s in zip(xyz, size, strict=True)]
    eps = 1e-9 * max(length, width, height)
    problems = []
    if not 0.0 <= xyz[0] <= length:
        problems.append(f"its centre x {xyz[0] / MM:g} mm is outside 0..{length / MM:g}")
    if lo[1] < -0.5 * width - eps or hi[1] > 0.5 * width + eps:
        problems.append(f"it spans y {lo[1] / MM:g}..{hi[1] / MM:g} mm, beyond the walls at "
                        f"+-{0.5 * width / MM:g}")
    if lo[2] < -eps or hi[2] > height + eps:
        problems.append(f"it spans z {lo[2] / MM:g}..{hi[2] / MM:g} mm, outside floor..roof "
                        f"0..{height / MM:g}")
    if problems:
        raise f.error("vehicle", "does not fit in scene.roadway: " + "; ".join(problems)
                      + " (all lengths are mm)")
