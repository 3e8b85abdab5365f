"""Required distances of a checker's pairs: the safety clearance, the self clearance and the
pipe's swing allowance (eq (21)).

A checker proves, for every pair it checks, ``distance >= required`` (its *margin*,
``distance - required``, is positive).  :class:`Clearances` says what each pair requires:

* a robot body against a scene object or the point cloud: ``clearance``;
* the arm against the pipe lying in the bin (before the grasp), an arm link against another
  and the held pipe against the arm: ``self_clearance`` (eq (21)'s ε between arm and pipe);
* every pair of the held pipe also gets ``pipe_allowance``, its swing in the clamp.

The swing model (:func:`swing_allowance`): the pipe may rotate in the clamp by up to θ
about any axis through the clamp centre (the pipe's middle), the clamp itself staying
where the kinematics put it.  A point at distance r from that centre then moves along a
circular arc whose chord is at most ``2 r sin(θ/2)`` (the end point of a rotation by θ),
and r is at most the distance from the centre to the rim of an end face,
``sqrt((L/2)² + R²)``.  So a held pipe whose nominal pose keeps ``ε + 2 r_max sin(θ/2)`` from
an obstacle keeps ε in every swung pose.  This is at least the ``(L/2) sin θ`` the pipe's
ends move sideways, and the same allowance holds for the whole pipe: the points near the
clamp move less, so splitting the pipe into segments with their own allowance would buy
at most 17 mm (at 0.5°) near the middle, at the price of more bodies in every check.  A
twist about the pipe's own axis moves no point of its surface off the cylinder.

Pairs named in ``exempt`` are the task's contacts (the gripper with the pipe it grasps on
the grasp line, the held pipe with its lift and place supports on the lift and place
lines): a checker built with them does not check those pairs at all; every other pair keeps
its required distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from asdtrrt_ompl.model.scene import GRASP_PIPE

#: The held pipe's body name (the robot's ``pipe`` collision body).
PIPE = "pipe"
#: The point cloud's name as an obstacle.
POINT_CLOUD = "point_cloud"


def swing_allowance(length: float, radius: float, swing: float) -> float:
    """How far [m] any point of a pipe of ``length`` and ``radius`` held at its middle moves
    when it turns by ``swing`` [rad] in the clamp: ``2 sqrt((L/2)² + R²) sin(θ/2)``."""
    if not 0.0 <= swing < math.pi:
        raise ValueError(f"swing must be in [0, pi), got {swing}")
    return 2.0 * math.hypot(0.5 * length, radius) * math.sin(0.5 * swing)


@dataclass(frozen=True)
class Clearances:
    """What a checker requires of its pairs (module docstring), in metres.

    Attributes
    ----------
    clearance : float
        Robot body against a scene object (but the grasp pipe) or the point cloud.
    self_clearance : float
        Arm link against arm link, the arm against the grasp pipe or the held pipe.
    pipe_allowance : float
        Added to every pair of the held pipe (its swing, :func:`swing_allowance`).
    """

    clearance: float = 0.0
    self_clearance: float = 0.0
    pipe_allowance: float = 0.0

    def __post_init__(self):
        for name in ("clearance", "self_clearance", "pipe_allowance"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value}")

    @property
    def is_zero(self) -> bool:
        """True when every pair requires only contact-freedom (the paper's setting)."""
        return self.clearance == 0.0 and self.self_clearance == 0.0 and \
            self.pipe_allowance == 0.0

    def env(self, body: str, obstacle: str) -> float:
        """Required distance of robot body ``body`` from scene object ``obstacle`` (or the
        point cloud)."""
        base = self.self_clearance if obstacle == GRASP_PIPE else self.clearance
        return base + (self.pipe_allowance if body == PIPE else 0.0)

    def self_pair(self, a: str, b: str) -> float:
        """Required distance between robot bodies ``a`` and ``b``."""
        return self.self_clearance + (self.pipe_allowance if PIPE in (a, b) else 0.0)

    def describe(self, body: str, obstacle: str, self_pair: bool) -> str:
        """Where the pair's required distance comes from, for messages (mm)."""
        grasp = obstacle == GRASP_PIPE
        base, what = ((self.self_clearance, "safety.self_clearance") if self_pair or grasp
                      else (self.clearance, "safety.clearance"))
        text = f"{what} {base * 1000:g} mm"
        if PIPE in (body, obstacle) and not grasp and self.pipe_allowance > 0.0:
            text += f" + {self.pipe_allowance * 1000:.1f} mm pipe swing"
        return text


def clearances_of(problem) -> Clearances:
    """The :class:`Clearances` of a roadway problem's ``safety`` section."""
    s, pipe = problem.safety, problem.pipe
    return Clearances(clearance=s.clearance, self_clearance=s.self_clearance,
                      pipe_allowance=swing_allowance(pipe.length, pipe.radius, s.pipe_swing))


__all__ = ["Clearances", "PIPE", "POINT_CLOUD", "clearances_of", "swing_allowance"]
