"""AS-DTRRT's obstacle information for the arm: workspace forces mapped through Jᵀ F.

AS-DTRRT (paper §3.1) asks an *environment* (``planners/environment.py``) for the repulsive
force of eq (8) at a state and for ``N_obs``, the number of obstacle points near it (eq (11)).
For the arm the state is a joint vector (6-D, free arm) or a reduced carrying state
s = (θ1, θ2, d3, φ) (``carry.py``), and obstacles act on the bodies, so:

* **Obstacle points**: the scene's point cloud plus samples of the primitives' surfaces
  every :data:`SURFACE_SPACING` (the grasp pipe left out once it is attached), in a KD-tree
  (:class:`~asdtrrt_ompl.collision.guidance.GuidancePoints`: a world builds each once and
  every environment of it shares them, so a segment or a run costs no rebuild).
* **Control points** along the axes of the booms, the wrist, the gripper and (if attached)
  the 4 m pipe, at most :data:`CONTROL_SPACING` apart, each with the radius of its body.
* **Repulsion**: for each control point p_i the nearest obstacle point o_i; if its surface
  distance d_i = |p_i − o_i| − r_i is within d0, the workspace force
  F_i = |F_rep|(d_i) (p_i − o_i)/|p_i − o_i| with eq (8)'s magnitude
  (:func:`~asdtrrt_ompl.planners.environment.repulsive_magnitude`), mapped to joint space by
  the point's linear Jacobian, τ = mean_i J_iᵀ F_i (Pinocchio, world-aligned).  In the
  reduced space τ is chained through the numerical Jacobian of the wrist map,
  g = (∂q/∂s)ᵀ τ.  The result is divided by the length scale L (below) so that a unit
  workspace push is about a unit push in state units.
* **N_obs**: obstacle points within the neighbourhood radius (plus the body radius) of any
  control point (each point counted once).
* **Required distances** (``margins``, the validity checker's per body: the safety
  clearance): a body that must keep ε from obstacles has its control points' radii grown by
  ε, so d_i is the distance to the band the checker forbids and the repulsion acts before
  the search runs into it (without it the guidance pushes the trees into the band, where
  every step is blocked).

Units.  AS-DTRRT passes d0 and the neighbourhood radius in state units; they are turned into
workspace lengths with the same length scale L [m per state unit] the task uses to turn the
protocol's 100 mm step into a configuration-space step
(:func:`asdtrrt_ompl.collision.world.lever_arm`), so the planner's
defaults d0 = S0/2 and radius = 2 S0 become 50 mm and 200 mm of workspace.
"""

from __future__ import annotations

from collections.abc import Callable

import coal
import numpy as np
import pinocchio as pin

from asdtrrt_ompl.collision.guidance import (
    BOX_CELL,
    SURFACE_SPACING,
    GuidancePoints,
    grid_1d,
    obstacle_points,
    surface_points,
)
from asdtrrt_ompl.planners.environment import repulsive_magnitude

#: Largest spacing [m] of the control points along a body.
CONTROL_SPACING = 0.25

#: Bodies that carry control points (the column only turns about its own axis).
CONTROL_BODIES = ("outer_boom", "inner_boom", "wrist", "gripper", "pipe")


class ArmEnvironment:
    """Repulsion (eq (8)) and obstacle density (eq (11)) for AS-DTRRT on the arm.

    Parameters
    ----------
    robot : asdtrrt_ompl.model.robot.Robot
    scene : asdtrrt_ompl.model.scene.Scene
    pipe_attached : bool
        Whether the pipe is carried (adds its control points, drops the grasp pipe).
    length_scale : float
        L [m of workspace per state unit] (module docstring).
    state_to_q : callable, optional
        State array → joint values (or None where undefined); default: the state is q.
    state_jacobian : callable, optional
        State array → ∂q/∂s (6 × dim) or None; default identity.  For the reduced space,
        :meth:`asdtrrt_ompl.collision.carry.CarrySpace.jacobian`.
    surface_spacing, control_spacing : float
        See :data:`SURFACE_SPACING`, :data:`CONTROL_SPACING`.
    margins : mapping of str to float, optional
        Per body name, the distance [m] it must keep from obstacles (module docstring).
    obstacles : GuidancePoints, optional
        The indexed obstacle points to use (shared, e.g.
        :meth:`World.guidance <asdtrrt_ompl.collision.world.World.guidance>`); by default
        they are built from ``scene`` with ``surface_spacing``.  Their ``pipe_attached``
        must be this environment's.
    """

    def __init__(self, robot, scene, pipe_attached: bool, *, length_scale: float,
                 state_to_q: Callable[[np.ndarray], np.ndarray | None] | None = None,
                 state_jacobian: Callable[[np.ndarray], np.ndarray | None] | None = None,
                 surface_spacing: float = SURFACE_SPACING,
                 control_spacing: float = CONTROL_SPACING,
                 margins: dict[str, float] | None = None,
                 obstacles: GuidancePoints | None = None):
        if not length_scale > 0:
            raise ValueError(f"length_scale must be positive, got {length_scale}")
        if obstacles is None:
            obstacles = GuidancePoints.build(scene, pipe_attached, surface_spacing)
        elif obstacles.pipe_attached != bool(pipe_attached):
            raise ValueError("the shared obstacle points were indexed with the pipe "
                             f"{'attached' if obstacles.pipe_attached else 'free'}")
        self.robot = robot
        self.pipe_attached = bool(pipe_attached)
        self.length_scale = float(length_scale)
        self.state_to_q = state_to_q
        self.state_jacobian = state_jacobian
        self.obstacles = obstacles
        self.points = obstacles.points
        self._tree = obstacles.tree
        self._boxes = obstacles.boxes
        self._model = robot.model
        self._data = robot.model.createData()
        self._controls = self._control_points(control_spacing, margins or {})
        # The control points grouped by joint, as constant points in the joint's frame, so
        # one matrix product per joint places them all (and one cross product per joint
        # gives their Jacobians).
        joints = sorted({jid for jid, _, _, _ in self._controls})
        self._groups = []
        for jid in joints:
            rows = [i for i, c in enumerate(self._controls) if c[0] == jid]
            local = np.array([np.asarray(self._controls[i][1].act(self._controls[i][2]))
                              for i in rows])
            self._groups.append((jid, np.array(rows), local))
        self._radii = np.array([c[3] for c in self._controls])
        self.calls = 0

    def _control_points(self, spacing: float, margins: dict[str, float]):
        """(joint id, placement in joint, local point, radius) along every control body (the
        radius grown by the body's margin)."""
        out = []
        # A URDF arm names its own bodies (everything but what turns with joint 1 alone).
        names = getattr(self.robot, "control_bodies", CONTROL_BODIES)
        bodies = [b for b in names if b != "pipe" or self.pipe_attached]
        for obj in self.robot.collision_model.geometryObjects:
            if obj.name not in bodies:
                continue
            g = obj.geometry
            if isinstance(g, coal.Sphere):
                zs, r = np.zeros(1), g.radius
            elif isinstance(g, coal.Cylinder | coal.Capsule):
                hl = g.halfLength
                zs, r = grid_1d(-hl, hl, spacing), g.radius
            elif isinstance(g, coal.Box):
                h = np.array(g.halfSide)
                zs, r = grid_1d(-h[2], h[2], spacing), float(np.hypot(h[0], h[1]))
            else:  # pragma: no cover - the robot only has these shapes
                continue
            r += float(margins.get(obj.name, 0.0))
            for z in zs:
                out.append((int(obj.parentJoint), obj.placement, np.array([0.0, 0.0, z]), r))
        return out

    # -- helpers --------------------------------------------------------------------------
    def _q(self, x: np.ndarray) -> np.ndarray | None:
        x = np.asarray(x, dtype=float)
        return x if self.state_to_q is None else self.state_to_q(x)

    def _points(self, q: np.ndarray, jacobians: bool):
        """Control points (N, 3), their radii and (optionally) linear Jacobians (N, 3, nq).

        A point p fixed to joint j moves with ``v + ω × (p − o_j)`` for the joint's
        world-aligned twist Jacobian ``[v; ω]``, so its linear Jacobian is
        ``J_v − [p − o_j]_× J_ω``, evaluated for all of a joint's points at once.
        """
        model, data = self._model, self._data
        if jacobians:
            pin.computeJointJacobians(model, data, q)
        else:
            pin.forwardKinematics(model, data, q)
        n = len(self._controls)
        P = np.empty((n, 3))
        J = np.empty((n, 3, model.nv)) if jacobians else None
        for jid, rows, local in self._groups:
            oMi = data.oMi[jid]
            R, o = np.asarray(oMi.rotation), np.asarray(oMi.translation)
            pts = local @ R.T + o
            P[rows] = pts
            if jacobians:
                Jj = pin.getJointJacobian(model, data, jid, pin.LOCAL_WORLD_ALIGNED)
                r = pts - o
                # [r]_x @ Jw for every point: cross products of r with the columns of Jw.
                J[rows] = Jj[None, :3, :] - np.cross(r[:, :, None], Jj[None, 3:, :], axis=1)
        return P, self._radii, J

    def control_points(self, q) -> np.ndarray:
        """World positions (N, 3) of the control points at joint values ``q``."""
        return self._points(np.asarray(q, dtype=float), False)[0]

    def _force(self, x: np.ndarray, q: np.ndarray, P, R, J, phi_rep: float, d0: float):
        d0w = d0 * self.length_scale
        dist = np.full(len(P), np.inf)
        idx = np.zeros(len(P), dtype=int)
        ask = self._boxes.any_within(P, d0w + R)  # the rest have no point that near
        if ask.any():
            dist[ask], idx[ask] = self._tree.query(P[ask],
                                                   distance_upper_bound=d0w + float(R.max()))
        near = np.isfinite(dist)
        if not near.any():
            return np.zeros(len(x))
        d = dist[near] - R[near]
        inside = d <= d0w
        if not inside.any():
            return np.zeros(len(x))
        sel = np.flatnonzero(near)[inside]
        diff = P[sel] - self.points[idx[sel]]
        unit = diff / np.maximum(np.linalg.norm(diff, axis=1), 1e-12)[:, None]
        mag = repulsive_magnitude(d[inside], phi_rep, d0w)
        tau = np.einsum("nij,ni->j", J[sel], unit * mag[:, None]) / len(sel)
        if self.state_jacobian is not None:
            Js = self.state_jacobian(x)
            if Js is None:
                return np.zeros(len(x))
            tau = Js.T @ tau
        return tau / self.length_scale

    def _count(self, P, R, radius: float) -> float:
        rw = radius * self.length_scale
        ask = self._boxes.any_within(P, rw + R)  # the rest have no point that near
        if not ask.any():
            return 0.0
        hits = self._tree.query_ball_point(P[ask], (rw + R)[ask], return_sorted=False)
        found = [h for h in hits if h]
        return float(len(np.unique(np.concatenate(found)))) if found else 0.0

    # -- the Environment protocol ---------------------------------------------------------
    def repulsion(self, x: np.ndarray, phi_rep: float, d0: float) -> np.ndarray:
        """``-grad U_rep`` of eq (8) as a state-space direction (module docstring)."""
        self.calls += 1
        x = np.asarray(x, dtype=float)
        q = self._q(x)
        if q is None:
            return np.zeros(len(x))
        P, R, J = self._points(q, True)
        return self._force(x, q, P, R, J, phi_rep, d0)

    def obstacle_count(self, x: np.ndarray, radius: float) -> float:
        """``N_obs`` of eq (11): obstacle points near any control point."""
        self.calls += 1
        q = self._q(np.asarray(x, dtype=float))
        if q is None:
            return 0.0
        P, R, _ = self._points(q, False)
        return self._count(P, R, radius)

    def query(self, x: np.ndarray, phi_rep: float, d0: float,
              radius: float) -> tuple[np.ndarray, float]:
        """Repulsion and ``N_obs`` from one kinematics pass."""
        self.calls += 1
        x = np.asarray(x, dtype=float)
        q = self._q(x)
        if q is None:
            return np.zeros(len(x)), 0.0
        P, R, J = self._points(q, True)
        return self._force(x, q, P, R, J, phi_rep, d0), self._count(P, R, radius)

    def __repr__(self) -> str:
        return (f"ArmEnvironment({len(self.points)} obstacle points, {len(self._controls)} "
                f"control points, pipe {'attached' if self.pipe_attached else 'free'}, "
                f"L={self.length_scale:.3f} m)")


__all__ = ["BOX_CELL", "SURFACE_SPACING", "ArmEnvironment", "obstacle_points",
           "surface_points"]
