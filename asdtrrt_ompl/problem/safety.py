"""The roadway file's ``safety`` section (eq (21)'s clearance ε) and the task's contacts.

``safety: {clearance, self_clearance, pipe_swing_deg}`` (mm, mm, degrees):

* ``clearance`` — the distance the arm, the gripper and the carried pipe keep from every
  obstacle, the roadway's shell, the vehicle and the point cloud;
* ``self_clearance`` — the distance between arm links, and between the arm and the pipe:
  eq (21)'s ε, for the pipe lying in the bin before the grasp and for the held pipe;
* ``pipe_swing_deg`` — how far the pipe may rotate in the clamp.  The collision layer turns
  it into an allowance added to every required distance of the held pipe
  (:func:`asdtrrt_ompl.collision.safety.swing_allowance`).

A file without the section gets the defaults below (``0`` everywhere is the paper's
setting, contact-freedom only).  The command line's ``--clearance`` goes through
:func:`with_clearance`, validated as the file's value is.

``task.contacts: {lift_support: [...], place_support: [...]}`` names the obstacles the task
touches on purpose: the held pipe leaves the lift support (the bin floor) on the straight
lift line c2 → a2 and meets the place support (the bracket) on the straight place line
d → e.  Only those pairs (and the gripper with the pipe it grasps on the grasp line) are
exempt from the clearance, and only on those lines.

One cheap rule refuses what cannot work at load (:func:`check_clearance_fits`): a clearance
of half the roadway's smaller cross-section side or more, which no point of the roadway
keeps from the walls, floor and roof.  Everything finer (a key pose or a straight line that
comes closer) is found when the world is built, with the pose, the bodies and the distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.fields import Fields, check_number, show
from asdtrrt_ompl.problem.roadway_rules import MAX_LENGTH_MM
from asdtrrt_ompl.problem.units import DEG, MM

#: Default clearance [mm]: the planner keeps 50 mm from every obstacle and the cloud.
DEFAULT_CLEARANCE_MM = 50.0
#: Default self clearance [mm] between arm links and between the arm and the pipe.
DEFAULT_SELF_CLEARANCE_MM = 10.0
#: Default swing [deg] of the pipe in the clamp.
DEFAULT_PIPE_SWING_DEG = 0.5
#: Largest swing [deg] accepted: beyond it a clamp is not holding the pipe.
MAX_PIPE_SWING_DEG = 45.0

SAFETY_FIELDS = ("clearance", "self_clearance", "pipe_swing_deg")
#: The name of ``scene.vehicle`` as an obstacle (its deck carries the pipe bin).
VEHICLE_NAME = "vehicle"
CONTACT_FIELDS = ("lift_support", "place_support")


@dataclass(frozen=True)
class SafetySpec:
    """The safety section in SI.

    Attributes
    ----------
    clearance : float
        Distance [m] from every obstacle and the point cloud.
    self_clearance : float
        Distance [m] between arm links and between the arm and the pipe.
    pipe_swing : float
        The pipe's possible rotation in the clamp [rad].
    clearance_source : str
        Where ``clearance`` came from, for messages: ``"safety.clearance"`` or
        ``"--clearance"``.
    """

    clearance: float = DEFAULT_CLEARANCE_MM * MM
    self_clearance: float = DEFAULT_SELF_CLEARANCE_MM * MM
    pipe_swing: float = DEFAULT_PIPE_SWING_DEG * DEG
    clearance_source: str = "safety.clearance"


@dataclass(frozen=True)
class ContactSpec:
    """Obstacles the task touches on purpose (names of ``scene.obstacles``).

    Attributes
    ----------
    lift_support : tuple of str
        What the held pipe rests on before the lift (exempt on the lift line c2 → a2):
        the bin floor, and the vehicle whose deck carries it.
    place_support : tuple of str
        What the held pipe is laid on (exempt on the place line d → e).
    """

    lift_support: tuple[str, ...] = ()
    place_support: tuple[str, ...] = ()


def read_safety(top: Fields, scene) -> SafetySpec:
    """The ``safety`` section of ``top`` (defaults where absent), checked against ``scene``
    (a :class:`~asdtrrt_ompl.problem.roadway.SceneSpec`).

    Raises
    ------
    ProblemError
        A bad value, an unknown field, or a clearance no point of the roadway keeps.
    """
    if not top.has("safety") or top.raw("safety") is None:
        spec = SafetySpec()
    else:
        f = top.sub("safety")
        limits = {"minimum": 0, "maximum": MAX_LENGTH_MM}
        spec = SafetySpec(
            clearance=f.number("clearance", DEFAULT_CLEARANCE_MM, **limits) * MM,
            self_clearance=f.number("self_clearance", DEFAULT_SELF_CLEARANCE_MM,
                                    **limits) * MM,
            pipe_swing=f.number("pipe_swing_deg", DEFAULT_PIPE_SWING_DEG, minimum=0,
                                maximum=MAX_PIPE_SWING_DEG) * DEG)
        f.reject_unknown()
    check_clearance_fits(top.file, spec, scene)
    return spec


def check_clearance_fits(file: str, spec: SafetySpec, scene) -> None:
    """Refuse a clearance that no point of the roadway keeps (module docstring)."""
    side = min(scene.roadway_width, scene.roadway_height)
    if 2.0 * spec.clearance >= side:
        raise ProblemError(
            f"{file}: {spec.clearance_source}: {spec.clearance / MM:g} mm cannot be kept "
            f"anywhere in the roadway: its cross-section is {scene.roadway_width / MM:g} x "
            f"{scene.roadway_height / MM:g} mm, so no point is more than {0.5 * side / MM:g} "
            "mm from the walls, floor and roof")


def with_clearance(problem, clearance_mm, source: str = "--clearance"):
    """``problem`` with its safety clearance replaced by ``clearance_mm`` [mm].

    Validated as the file's ``safety.clearance`` is (a number, 0 or more, at most
    :data:`~asdtrrt_ompl.problem.roadway_rules.MAX_LENGTH_MM`, and the fit rule); messages
    name the file and ``source``.  A new problem object (so a new world).
    """
    file = problem.scene.source or str(problem.file)
    value = check_number(clearance_mm, file, f"safety.clearance ({source})", minimum=0,
                         maximum=MAX_LENGTH_MM)
    safety = replace(problem.safety, clearance=value * MM,
                     clearance_source=f"safety.clearance ({source})")
    check_clearance_fits(file, safety, problem.scene)
    return replace(problem, safety=safety)


def read_contacts(task: Fields, obstacle_names) -> ContactSpec:
    """``task.contacts`` (absent: no contact is exempt), each name one of
    ``obstacle_names`` (the file's ``scene.obstacles``) or ``vehicle``, none twice."""
    if not task.has("contacts") or task.raw("contacts") is None:
        return ContactSpec()
    f = task.sub("contacts")
    known = (*obstacle_names, VEHICLE_NAME)
    lists = {}
    for key in CONTACT_FIELDS:
        value = f.raw(key, [])
        if not isinstance(value, list):
            raise f.error(key, f"expected a list of obstacle names, got {show(value)}")
        names = []
        for i, name in enumerate(value):
            if not isinstance(name, str) or name not in known:
                raise f.error(f"{key}[{i}]", f"{show(name)} is not an obstacle of "
                                             "scene.obstacles nor the vehicle"
                              + (f" (known: {show(', '.join(known))})" if known else ""))
            if name in names:
                raise f.error(f"{key}[{i}]", f"{show(name)} is listed twice")
            names.append(name)
        lists[key] = tuple(names)
    f.reject_unknown()
    return ContactSpec(**lists)


def describe(spec: SafetySpec) -> str:
    """One line for ``check`` and logs."""
    return (f"clearance {spec.clearance / MM:g} mm, self clearance "
            f"{spec.self_clearance / MM:g} mm, pipe swing {math.degrees(spec.pipe_swing):g} deg")


__all__ = ["CONTACT_FIELDS", "DEFAULT_CLEARANCE_MM", "DEFAULT_PIPE_SWING_DEG",
           "DEFAULT_SELF_CLEARANCE_MM", "ContactSpec", "SAFETY_FIELDS", "SafetySpec",
           "check_clearance_fits", "describe", "read_contacts", "read_safety",
           "with_clearance"]
