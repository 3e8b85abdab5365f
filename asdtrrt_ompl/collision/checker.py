"""Collision checking of the arm (+ the carried pipe) in the roadway: states and distances.

One Pinocchio ``GeometryModel`` holds the robot's bodies and the scene (primitives and the
point-cloud OcTree on the universe joint) with the pairs robot × scene and the robot's
self-collision pairs, so a state check is one C++ call (``pin.computeCollisions`` through a
naive broad-phase manager with ``stop_at_first``: world AABBs of every pair are compared in
C++ and coal's narrow phase runs only on registered pairs whose boxes overlap, which cannot
change the answer; its return value is the answer, stale results are never read).  Answers
are remembered by the configuration's bytes: a planner checks its tree nodes again and again
as the ends of new motions.

Distances (``clearance``, ``distances``, the motion certificate) start from the cheap lower
bounds of :mod:`asdtrrt_ompl.collision.bounds` (sphere covers of the bodies looked up in
distance grids over the scene).  Only the spheres and pairs that could decide the answer are
refined: exact sphere-obstacle distances (closed forms), the KD-tree over the leaf centres,
and coal's exact distance for the few pairs left (branch and bound, so ``clearance`` is the
same minimum as measuring every pair).

Before the grasp the pipe lying in the bin (``"grasp_pipe"``) is an obstacle and the robot's
``"pipe"`` body is inert; with ``pipe_attached=True`` the grasp pipe leaves the scene and the
robot's pipe is checked against the scene and against the column and booms (not against the
gripper, which holds it).

Required distances (eq (21)'s clearance, :mod:`asdtrrt_ompl.collision.safety`).  Every
pair the checker checks has a required distance (``self_required``, ``env_required``,
``cloud_required``; all 0 by default, the paper's contact-freedom).  A state is valid when
every pair keeps it: each pair's coal collision request carries it as its security margin,
so the one ``computeCollisions`` call answers "some pair is closer than it must be" (coal
inflates the broad phase's boxes by the margin too).  The swept certificate works on the
*margin* ``distance - required`` of every group, so a certified motion keeps every required
distance everywhere along it.  ``clearance()`` and ``distances()`` keep returning distances
(in metres of real distance, whatever is required); :mod:`asdtrrt_ompl.collision.nearest`
reports pairs with their required distance and margin.  Pairs named ``exempt`` (the task's
contacts on its straight lines) require only contact-freedom, as every pair does in the
paper's setting.

Swept motions are certified by conservative advancement
(:mod:`asdtrrt_ompl.collision.certificate`); :meth:`CollisionChecker.check_motion`,
:meth:`~CollisionChecker.check_path` and :meth:`~CollisionChecker.reach_bound` hand over to it.

This module holds the checker's queries (states, distances, motions) and the order its
construction runs in; what it checks (the pairs left out as invariant, the exempt pairs, the
required distances, the geometry model with its security margins) is decided by
:mod:`asdtrrt_ompl.collision.checked_pairs`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.collision.bounds import BoundState, LowerBounds
from asdtrrt_ompl.collision.certificate import MotionCertificate
from asdtrrt_ompl.collision.checked_pairs import (
    check_exempt,
    collision_geometry,
    invariant_pairs,
    required_distances,
)
from asdtrrt_ompl.collision.nearest import BodyDistance, body_distances
from asdtrrt_ompl.collision.safety import POINT_CLOUD, Clearances
from asdtrrt_ompl.model.scene import GRASP_PIPE, Scene

#: The default requirements: contact-freedom only (the paper's setting).
NO_CLEARANCES = Clearances()

#: Clearance [m] at or below which a configuration on a motion fails the certificate.  Every
#: checked configuration keeps more than this; between them the distance stays > 0.
DEFAULT_TOLERANCE = 1e-3

#: clearance() confirms a positive result below this [m] with a collision check (GJK
#: distance and collision tests agree only to their tolerance).
PROBE_BELOW = 1e-3

#: State checks remembered (by the configuration's bytes; the oldest dropped first): a
#: planner checks its tree nodes again as the ends of new motions.
STATE_MEMO_SIZE = 4096


class CollisionChecker:
    """Arm (+ attached pipe) against the scene and itself.

    Parameters
    ----------
    robot : asdtrrt_ompl.model.robot.Robot
        Needs ``model``, ``collision_model`` (bodies named ``column`` … ``gripper``,
        ``pipe``), ``self_collision_pairs(pipe_attached)``, ``reach_bounds(pipe_attached,
        body)``, ``lower`` and ``upper``.
    scene : Scene
        The collision world.
    pipe_attached : bool
        Whether the robot holds the pipe (see the module docstring).
    tolerance : float
        Margin [m] (distance less the required distance) a configuration on a certified
        motion must exceed.
    clearances : Clearances
        The required distance of every pair (default: 0, contact-freedom only).
    exempt : iterable of (str, str)
        (robot body, scene object or robot body) pairs exempt from their required distance:
        contacts the task makes on purpose.  They stay contact-free (required distance 0).

    Attributes
    ----------
    geometry_model, geometry_data
        Bodies and scene; collision pairs in the order ``self_pairs``, ``env_pairs``, then
        ``cloud_bodies`` against the point cloud (the bounds and the certificate address
        env pair k as pair ``len(self_pairs) + k``).
    self_required, env_required, cloud_required : numpy.ndarray
        The required distance [m] of every self pair, env pair and cloud body.
    bounds : asdtrrt_ompl.collision.bounds.LowerBounds
        The cheap lower bounds of the bodies' distances.
    certificate : asdtrrt_ompl.collision.certificate.MotionCertificate
        The swept-motion checks.
    n_state_checks, n_distance_calls, n_motion_checks : int
        Counters (see :meth:`reset_counters`).
    """

    def __init__(self, robot, scene: Scene, pipe_attached: bool, *,
                 tolerance: float = DEFAULT_TOLERANCE,
                 clearances: Clearances = NO_CLEARANCES,
                 exempt: Iterable[tuple[str, str]] = ()):
        if not tolerance >= 0:
            raise ValueError(f"tolerance must be >= 0, got {tolerance}")
        self.robot = robot
        self.scene = scene
        self.pipe_attached = bool(pipe_attached)
        self.tolerance = float(tolerance)
        self.clearances = clearances
        self.exempt = frozenset(tuple(p) for p in exempt)
        self.model = robot.model
        self.data = robot.model.createData()
        self.lower = np.array(robot.lower, dtype=float)
        self.upper = np.array(robot.upper, dtype=float)
        self._lo = [float(v) for v in self.lower]
        self._hi = [float(v) for v in self.upper]

        robot_objs = [o for o in robot.collision_model.geometryObjects
                      if o.name != "pipe" or self.pipe_attached]
        if self.pipe_attached and not any(o.name == "pipe" for o in robot_objs):
            raise ValueError("pipe_attached=True but the robot has no 'pipe' body")
        self.body_names = tuple(o.name for o in robot_objs)
        self.scene_objects = tuple(o for o in scene.objects
                                   if not (self.pipe_attached and o.name == GRASP_PIPE))
        has_cloud = scene.octree is not None

        # -- pairs: self pairs first (cheap, often the first to hit), then robot x scene.
        self.self_pairs = tuple(tuple(p) for p in robot.self_collision_pairs(self.pipe_attached))
        for a, b in self.self_pairs:
            if a not in self.body_names or b not in self.body_names:
                raise ValueError(f"self-collision pair {(a, b)} names an unknown body")
        excluded = invariant_pairs(self.model, robot_objs, self.scene_objects, scene.octree,
                                   clearances)
        scene_names = [o.name for o in self.scene_objects]
        self.env_pairs = tuple((b, s) for b in self.body_names for s in scene_names
                               if (b, s) not in excluded)
        self.cloud_bodies = tuple(b for b in self.body_names
                                  if has_cloud and (b, POINT_CLOUD) not in excluded)
        check_exempt(self.exempt, self.self_pairs, self.env_pairs, self.cloud_bodies)
        self.self_required, self.env_required, self.cloud_required = required_distances(
            clearances, self.exempt, self.self_pairs, self.env_pairs, self.cloud_bodies)
        required = np.concatenate([self.self_required, self.env_required,
                                   self.cloud_required]).tolist()
        self.geometry_model, self.geometry_data = collision_geometry(
            robot_objs, self.scene_objects, scene.octree, self.self_pairs, self.env_pairs,
            self.cloud_bodies, required)
        self._n_self = len(self.self_pairs)
        self._n_env = len(self.env_pairs)
        self._env_pair_ids = np.arange(self._n_env)
        bidx = {n: i for i, n in enumerate(self.body_names)}
        self._self_idx = np.array([[bidx[a], bidx[b]] for a, b in self.self_pairs],
                                  dtype=int).reshape(-1, 2)
        # -- broad phase of the state check: pin's naive manager compares the world AABBs of
        # every object pair in C++ and calls coal's narrow phase only for the registered,
        # active pairs whose boxes overlap.  Disjoint AABBs cannot collide, so the answer is
        # exactly coal's pairwise one (tests/test_checker.py compares them pair by pair).
        self._manager = pin.BroadPhaseManager_NaiveCollisionManager(
            self.model, self.geometry_model, self.geometry_data)
        self.bounds = LowerBounds.build(robot_objs, self.env_pairs, self.cloud_bodies,
                                        self.scene_objects, scene.octree)
        self._state_memo: dict[bytes, bool] = {}
        self.certificate = MotionCertificate(self)
        self.reset_counters()

    # -- counters --------------------------------------------------------------------------
    def reset_counters(self) -> None:
        """Zero the state-check, distance-call and motion-check counters."""
        self.n_state_checks = 0
        self.n_distance_calls = 0
        self.n_motion_checks = 0

    def clear_memo(self) -> None:
        """Forget the remembered state checks and the certificate's remembered clearances
        (for timing from a cold start)."""
        self._state_memo.clear()
        self.certificate.clear_cache()

    # -- states ----------------------------------------------------------------------------
    def in_limits(self, q: Sequence[float]) -> bool:
        """True if the 6 joint values of ``q`` are within the limits (NaN is not)."""
        lo, hi = self._lo, self._hi
        q0, q1, q2, q3, q4, q5 = (q.tolist() if isinstance(q, np.ndarray) else q)[:6]
        return (lo[0] <= q0 <= hi[0] and lo[1] <= q1 <= hi[1] and lo[2] <= q2 <= hi[2]
                and lo[3] <= q3 <= hi[3] and lo[4] <= q4 <= hi[4] and lo[5] <= q5 <= hi[5])

    def is_valid(self, q: Sequence[float]) -> bool:
        """True if ``q`` is within the joint limits and collision-free.

        Answers are remembered by the configuration's bytes (:data:`STATE_MEMO_SIZE`); a
        remembered answer leaves the placements in ``data`` / ``geometry_data`` as they
        are (nothing reads them after a state check).
        """
        self.n_state_checks += 1
        q = np.asarray(q, dtype=float)
        key = q.tobytes()
        memo = self._state_memo
        ok = memo.get(key)
        if ok is None:
            ok = self.in_limits(q) and not pin.computeCollisions(
                self.model, self.data, self._manager, q, True)
            memo[key] = ok
            if len(memo) > STATE_MEMO_SIZE:
                del memo[next(iter(memo))]
        return ok

    def in_collision(self, q: Sequence[float]) -> bool:
        """True if ``q`` collides (joint limits are not looked at)."""
        self.n_state_checks += 1
        return bool(pin.computeCollisions(self.model, self.data, self._manager,
                                          np.asarray(q, dtype=float), True))

    # -- distances -------------------------------------------------------------------------
    def bound_state(self, q: np.ndarray, evaluated: BoundState | None = None) -> BoundState:
        """Placements and the cheap lower bounds of one configuration (a distance call).

        Updates the geometry placements (for the exact coal refinements that may follow)
        and returns the bounds of :meth:`LowerBounds.evaluate
        <asdtrrt_ompl.collision.bounds.LowerBounds.evaluate>`, or ``evaluated`` if given
        (the bounds of ``q`` from :meth:`bound_states`).
        """
        self.n_distance_calls += 1
        pin.updateGeometryPlacements(self.model, self.data, self.geometry_model,
                                     self.geometry_data, q)
        return self.bounds.evaluate(self.data.oMi) if evaluated is None else evaluated

    def bound_states(self, Q: Sequence[np.ndarray]) -> list[BoundState]:
        """The cheap lower bounds of many configurations at once (equal to
        :meth:`bound_state`'s; geometry placements are not updated, nothing is counted)."""
        model, data, joints = self.model, self.data, self.bounds.cover.joints
        J = np.empty((len(Q), 4 * len(joints), 3))
        for k, q in enumerate(Q):
            pin.forwardKinematics(model, data, q)
            oMi = data.oMi
            J[k] = np.concatenate([oMi[j].homogeneous[:3].T for j in joints])
        return self.bounds.evaluate_many(J)

    def self_distances(self, want_witness: bool = False):
        """Exact (coal) distance of every self pair (placements must be up to date).

        Returns the distances (in ``self_pairs`` order) and, if wanted, per pair the second
        body's name and the witness points on the first and second body (else ``None``).
        """
        gm, gd = self.geometry_model, self.geometry_data
        if not want_witness:
            # computeDistance returns the pair's result (gd.distanceResults[s]).
            return ([pin.computeDistance(gm, gd, s).min_distance for s in range(self._n_self)],
                    [None] * self._n_self)
        out = [0.0] * self._n_self
        wit: list = [None] * self._n_self
        for s in range(self._n_self):
            res = pin.computeDistance(gm, gd, s)
            out[s] = res.min_distance
            wit[s] = (self.body_names[self._self_idx[s, 1]],
                      np.array(res.getNearestPoint1()), np.array(res.getNearestPoint2()))
        return out, wit

    def clearance(self, q: Sequence[float]) -> float:
        """Signed minimum distance [m] from the robot to the scene and between its bodies.

        Exact (coal) for primitives and self-collision; for the point cloud a lower bound
        conservative by at most about half a leaf diagonal + 5 mm (see
        :meth:`distances`).  Negative (or zero) when the configuration collides.

        The same minimum as measuring every pair, found by branch and bound: an upper
        bound from the distance grids selects the few cover spheres whose grid bound is
        below it; their exact sphere-obstacle distances bound each pair from below, and coal
        measures only the pairs whose bound is below the nearest distance found
        (:meth:`nearest_env_pair`).
        """
        q = np.asarray(q, dtype=float)
        bounds = self.bounds
        state = self.bound_state(q)
        self_gaps, _ = self.self_distances()
        nearest = min(self_gaps) if self_gaps else math.inf
        upper = min(nearest, bounds.upper_bound(state))
        if not len(state.sphere) or not float(state.body.min()) < upper:
            return self._probe(q, nearest)
        if bounds.cloud.kdtree is not None:
            cloud, _ = bounds.cloud_bound(state, upper)
            nearest = min(nearest, cloud)
        if self._n_env:
            nearest, _ = self.nearest_env_pair(bounds.env_pair_bounds(state, upper),
                                               self._env_pair_ids, nearest)
        return self._probe(q, min(nearest, upper))

    def nearest_env_pair(self, pair_bounds: np.ndarray, pairs: np.ndarray, nearest: float,
                         limit: float = math.inf, required: Sequence[float] | None = None
                         ) -> tuple[float, int]:
        """Branch and bound over env pairs: the nearest exact distance below ``nearest``.

        coal measures the env pairs ``pairs`` (indices into ``env_pairs``) in increasing
        order of their lower bounds ``pair_bounds`` and stops at the first bound at or
        above the nearest distance found so far (from ``nearest`` on): no pair after it can
        be nearer.  A bound at or below 0 says the pair may collide: those pairs go first,
        in their given order.  The placements must be up to date (:meth:`bound_state`).

        Returns the nearest distance and the env pair that has it (-1 if none is below the
        given ``nearest``; its witness points are in ``geometry_data.distanceResults``).  If
        a bound at or above ``limit`` is met first, that bound is returned instead: a value
        only known to be a lower bound, which is all a caller with that limit needs.

        With ``required`` (per env pair) everything is a margin: ``pair_bounds`` bound
        ``distance - required`` from below, and so do ``nearest`` and the result.
        """
        order_bounds = np.where(pair_bounds > 0.0, pair_bounds, -np.inf)
        gm, gd, first = self.geometry_model, self.geometry_data, self._n_self
        nearest_pair = -1
        for o in np.argsort(order_bounds, kind="stable").tolist():
            bound = float(order_bounds[o])
            if bound >= nearest:
                break
            if bound >= limit:
                return bound, nearest_pair
            pair = int(pairs[o])
            pin.computeDistance(gm, gd, first + pair)
            distance = gd.distanceResults[first + pair].min_distance
            if required is not None:
                distance -= required[pair]
            if distance < nearest:
                nearest, nearest_pair = distance, pair
        return nearest, nearest_pair

    def _probe(self, q: np.ndarray, clearance: float) -> float:
        """``clearance``, or 0 where a tiny positive value hides a collision."""
        clearance = float(clearance)
        if 0.0 < clearance < PROBE_BELOW and self.in_collision(q):
            self.n_state_checks -= 1              # an internal consistency probe
            return 0.0
        return clearance

    def distances(self, q: Sequence[float]) -> dict[str, BodyDistance]:
        """Per robot body: distance to its nearest obstacle, with witness points; see
        :func:`asdtrrt_ompl.collision.nearest.body_distances`."""
        return body_distances(self, q)

    # -- motions (see asdtrrt_ompl.collision.certificate) ----------------------------------
    def check_motion(self, q_a: Sequence[float], q_b: Sequence[float]) -> bool:
        """Certify the straight joint-space motion q_a → q_b (the whole motion); see
        :meth:`MotionCertificate.check_motion
        <asdtrrt_ompl.collision.certificate.MotionCertificate.check_motion>`."""
        return self.certificate.check_motion(q_a, q_b)

    def check_path(self, interpolate: Callable[[float], np.ndarray], *,
                   max_step: float | None = None,
                   curve_points: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
                   | None = None) -> bool:
        """Certify the curve q(t) = interpolate(t), t in [0, 1], by dense chords; see
        :meth:`MotionCertificate.check_path
        <asdtrrt_ompl.collision.certificate.MotionCertificate.check_path>` (``curve_points``:
        the same curve at many t at once)."""
        return self.certificate.check_path(interpolate, max_step=max_step,
                                           curve_points=curve_points)

    def reach_bound(self, dq: Sequence[float]) -> float:
        """Bound [m] on how far any point of any checked body moves along the straight
        joint-space motion by ``dq`` (the largest per-body sum of R_i |dq_i|)."""
        return self.certificate.reach_bound(dq)

    def reach_bounds_of(self, dQ: np.ndarray) -> np.ndarray:
        """:meth:`reach_bound` of every row of ``dQ`` (K, 6) at once (equal values)."""
        return self.certificate.reach_bounds_of(dQ)


__all__ = ["BodyDistance", "CollisionChecker", "DEFAULT_TOLERANCE", "POINT_CLOUD",
           "STATE_MEMO_SIZE"]
