"""What a checker reports about one configuration: nearest obstacles, distances, margins.

Three views, all in metres of real distance:

* :func:`body_distances` — per robot body its nearest obstacle with witness points (the
  point cloud by a lower bound), what ``CollisionChecker.distances`` returns;
* :func:`pair_clearances` — every pair the checker checks, exactly (coal, the point cloud's
  OcTree leaves as boxes), with its required distance and margin: for key poses, refusals
  and ``check``;
* :func:`least_clearances` — the least exact distance to the environment (every checked
  scene object but the grasp pipe, and the point cloud) and the least between the arm's
  bodies or between the arm and a pipe (the self pairs and the grasp pipe in the bin), over
  the pairs that are not exempt (the checker's contacts), by branch and bound: for measuring
  a trajectory densely.

None of them is used to decide validity; the checker's state check and certificate do that.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from asdtrrt_ompl.collision.safety import POINT_CLOUD
from asdtrrt_ompl.model.scene import GRASP_PIPE


@dataclass(frozen=True)
class BodyDistance:
    """Nearest obstacle of one robot body: a value of the dict that
    :func:`body_distances` returns.

    Attributes
    ----------
    body : str
        Robot body name.
    distance : float
        Signed distance [m] (negative: penetration).  For the point cloud a lower bound
        (see :func:`body_distances`).
    obstacle : str
        Name of the nearest scene object, robot body (self-collision) or ``"point_cloud"``.
    point_body, point_obstacle : numpy.ndarray
        Witness points in the world [m]: on the body and on the obstacle.
    """

    body: str
    distance: float
    obstacle: str
    point_body: np.ndarray
    point_obstacle: np.ndarray


@dataclass(frozen=True)
class PairClearance:
    """One checked pair at one configuration.

    Attributes
    ----------
    body : str
        The robot body.
    obstacle : str
        A scene object, another robot body or ``"point_cloud"``.
    distance : float
        Exact signed distance [m].
    required : float
        The distance the checker requires of the pair [m].
    self_pair : bool
        True for a pair of two robot bodies.
    """

    body: str
    obstacle: str
    distance: float
    required: float
    self_pair: bool

    @property
    def margin(self) -> float:
        """``distance - required`` [m]: positive when the pair keeps its distance."""
        return self.distance - self.required

    @property
    def arm_and_pipe(self) -> bool:
        """A pair of the arm's own bodies or of the arm and a pipe (self clearance)."""
        return self.self_pair or self.obstacle == GRASP_PIPE


def body_distances(checker, q: Sequence[float]) -> dict[str, BodyDistance]:
    """Per robot body: distance to its nearest obstacle, with witness points.

    A body's obstacles are the scene objects, the point cloud and the bodies it forms a
    self-collision pair with (the more distal body of a pair reports it, and so does
    the proximal one).  Distances to the point cloud are lower bounds: the leaf centre
    nearest to the body's bounding spheres, less the leaf's half diagonal; the witness
    points then lie on the bounding sphere and towards the leaf.  The primitives are
    measured by the branch and bound of ``CollisionChecker.nearest_env_pair``.
    """
    q = np.asarray(q, dtype=float)
    bounds, cover = checker.bounds, checker.bounds.cover
    centres = checker.bound_state(q).centres
    self_gaps, self_witnesses = checker.self_distances(want_witness=True)
    nearest: dict[str, BodyDistance] = {}
    for row, body in enumerate(cover.active.tolist()):
        name = checker.body_names[body]
        first, end = cover.starts[row], cover.ends[row]
        distance, witness = math.inf, None
        if bounds.act_cloud[row]:
            distance, points = bounds.cloud_query(centres, np.arange(first, end), math.inf,
                                                  want_witness=True)
            if points is not None:
                witness = (POINT_CLOUD, *points)
        pairs = bounds.act_env[row]
        if len(pairs):
            sphere_bounds = bounds.sphere_obstacle_lb(centres[first:end],
                                                      cover.rho[first:end]).min(axis=0)
            distance, pair = checker.nearest_env_pair(sphere_bounds[bounds.pair_col[pairs]],
                                                      pairs, distance)
            if pair >= 0:
                result = checker.geometry_data.distanceResults[checker._n_self + pair]
                witness = (checker.env_pairs[pair][1], np.array(result.getNearestPoint1()),
                           np.array(result.getNearestPoint2()))
        if witness is not None:
            nearest[name] = BodyDistance(name, float(distance), *witness)
    for s, (a, b) in enumerate(checker._self_idx):
        _, point_a, point_b = self_witnesses[s]
        distance = float(self_gaps[s])
        name_a, name_b = checker.body_names[a], checker.body_names[b]
        for me, other, on_me, on_other in ((name_a, name_b, point_a, point_b),
                                           (name_b, name_a, point_b, point_a)):
            if me not in nearest or distance < nearest[me].distance:
                nearest[me] = BodyDistance(me, distance, other, on_me, on_other)
    return nearest


def _pairs(checker):
    """Every checked pair in the geometry model's order: (body, obstacle, required,
    self pair)."""
    out = [(a, b, r, True) for (a, b), r in zip(checker.self_pairs,
                                                checker.self_required.tolist(), strict=True)]
    out += [(b, s, r, False) for (b, s), r in zip(checker.env_pairs,
                                                  checker.env_required.tolist(), strict=True)]
    out += [(b, POINT_CLOUD, r, False)
            for b, r in zip(checker.cloud_bodies, checker.cloud_required.tolist(), strict=True)]
    return out


def pair_clearances(checker, q: Sequence[float]) -> list[PairClearance]:
    """Every pair ``checker`` checks at ``q``, exactly, in increasing order of margin."""
    q = np.asarray(q, dtype=float)
    gm, gd = checker.geometry_model, checker.geometry_data
    pin.updateGeometryPlacements(checker.model, checker.data, gm, gd, q)
    out = []
    for k, (body, obstacle, required, self_pair) in enumerate(_pairs(checker)):
        distance = float(pin.computeDistance(gm, gd, k).min_distance)
        out.append(PairClearance(body, obstacle, distance, required, self_pair))
    out.sort(key=lambda p: p.margin)
    return out


def least_margin(checker, q: Sequence[float]) -> PairClearance | None:
    """The pair of ``checker`` with the least margin at ``q`` (None: no pair)."""
    pairs = pair_clearances(checker, q)
    return pairs[0] if pairs else None


@dataclass(frozen=True)
class LeastClearances:
    """The least exact distances at one configuration (:func:`least_clearances`).

    ``environment`` covers every checked scene object but the grasp pipe, and the point
    cloud; ``arm_and_pipe`` the self pairs and the arm against the grasp pipe in the bin.
    Either is None when the checker has no such pair.
    """

    environment: PairClearance | None
    arm_and_pipe: PairClearance | None


def least_clearances(checker, q: Sequence[float],
                     hint: tuple[str, str] | None = None) -> LeastClearances:
    """The least exact distances of :class:`LeastClearances` at ``q``.

    Branch and bound: exact sphere-obstacle lower bounds order the env pairs and coal
    measures them until no bound is below the nearest distance found; the point cloud's
    KD-tree bound selects the bodies coal measures against the OcTree.  The self pairs are
    measured exactly, all of them.  ``hint`` (an env pair, say the nearest at a neighbouring
    configuration) is measured first: its distance bounds the answer from above, so only
    the cover spheres that could be nearer get exact bounds (the answer is the same).
    """
    q = np.asarray(q, dtype=float)
    bounds = checker.bounds
    state = checker.bound_state(q)
    gm, gd = checker.geometry_model, checker.geometry_data
    n_self, n_env = checker._n_self, checker._n_env
    exempt = checker.exempt
    grasp = np.array([s == GRASP_PIPE for _, s in checker.env_pairs], dtype=bool)
    kept = np.array([p not in exempt for p in checker.env_pairs], dtype=bool)
    env_best, arm_best = None, None
    limit = math.inf
    if hint is not None and hint in checker.env_pairs and hint not in exempt and \
            hint[1] != GRASP_PIPE:
        k = checker.env_pairs.index(hint)
        limit = float(pin.computeDistance(gm, gd, n_self + k).min_distance)
        # Strictly above it, so that the hinted pair itself is found again below.
        limit = limit + 1e-9 + 1e-9 * abs(limit)
    if n_env:
        pair_bounds = bounds.env_pair_bounds(state, limit)
        for wanted in (~grasp & kept, grasp & kept):
            pairs = np.flatnonzero(wanted)
            if not len(pairs):
                continue
            if grasp[pairs[0]] and math.isfinite(limit):
                pair_bounds = bounds.env_pair_bounds(state, math.inf)   # not under the hint
            distance, pair = checker.nearest_env_pair(pair_bounds[pairs], pairs, math.inf)
            if pair >= 0:
                body, obstacle = checker.env_pairs[pair]
                found = PairClearance(body, obstacle, float(distance),
                                      float(checker.env_required[pair]), False)
                if obstacle == GRASP_PIPE:
                    arm_best = found
                else:
                    env_best = found
    cover, near_cloud = bounds.cover, state.sphere[:, 1] + bounds.sphere_mask[:, 1]
    for k, body in enumerate(checker.cloud_bodies):
        if (body, POINT_CLOUD) in exempt:
            continue
        row = bounds.act_pos[checker.body_names.index(body)]
        limit = env_best.distance if env_best is not None else math.inf
        # Only spheres whose grid bound to the cloud is below the nearest distance found can
        # bring the body nearer (the grid bounds are lower bounds).
        first = int(cover.starts[row])
        spheres = first + np.flatnonzero(near_cloud[first:cover.ends[row]] < limit)
        lower, _ = bounds.cloud_query(state.centres, spheres, limit)
        if lower < limit:
            distance = float(pin.computeDistance(gm, gd, n_self + n_env + k).min_distance)
            if env_best is None or distance < env_best.distance:
                env_best = PairClearance(body, POINT_CLOUD, distance,
                                         float(checker.cloud_required[k]), False)
    if n_self:
        gaps, _ = checker.self_distances()
        for s in np.argsort(gaps, kind="stable").tolist():
            a, b = checker.self_pairs[s]
            if (a, b) in exempt or (b, a) in exempt:
                continue
            if arm_best is None or gaps[s] < arm_best.distance:
                arm_best = PairClearance(a, b, float(gaps[s]),
                                         float(checker.self_required[s]), True)
            break
    return LeastClearances(env_best, arm_best)


__all__ = ["BodyDistance", "LeastClearances", "PairClearance", "body_distances",
           "least_clearances", "least_margin", "pair_clearances"]
