"""What one configuration certifies: its group clearances, refined as far as needed, as a radius.

A swept-motion check (:mod:`asdtrrt_ompl.collision.certificate`) asks of each configuration
q(t) it looks at how wide an interval around t is free: group g (each body against the
scene, then each self pair) with clearance c_g moving at most ``B_g`` per unit of t is free
for |t' − t| < c_g / B_g.  :class:`ClearanceRadii` answers with the smallest such radius.
Any sound lower bound on c_g certifies, so each configuration starts from the cheap bounds
(:mod:`asdtrrt_ompl.collision.bounds`) and refines only the groups that bind the radius (or
would fail it): level 0 the distance grids, level 1 exact sphere-obstacle distances and the
point cloud's KD-tree, level 2 coal's exact distances (self pairs are always exact).  So a
failure is always confirmed with the exact value.

Margins.  Every group value bounds the group's *margin* from below: the least over its pairs
of ``distance - required`` (the checker's required distances, 0 by default; a distance
bound less a constant bounds the margin, which moves no faster than the distance).  A
body's grid bound (one value over all scene objects) is reduced by the most its pairs
require.

The group clearances of a configuration are remembered (:class:`GroupClearances`, by the
configuration's bytes): motions from one state share them.  The configurations a check is
sure to look at get their cheap bounds together (:meth:`ClearanceRadii.prepare`, through
:meth:`CollisionChecker.bound_states
<asdtrrt_ompl.collision.checker.CollisionChecker.bound_states>`); they are then refined one
by one in the order the check needs, with the same values.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from asdtrrt_ompl.collision.bounds import BoundState

#: A motion check refines a body's cheap clearance bound (sphere chains vs exact obstacle
#: shapes, the distance grid for the point cloud) with coal / the KD-tree when the radius it
#: certifies is below this fraction of what refining every group could certify.
REFINE_RATIO = 0.7

#: Configurations whose group clearances are remembered (motions from one state share it).
RADIUS_CACHE_SIZE = 256


class GroupClearances(NamedTuple):
    """What :class:`ClearanceRadii` remembers of one configuration.

    Attributes
    ----------
    values : list of float
        Per group (each body against the scene, then each self pair) a sound lower bound
        on its clearance [m].
    levels : list of int
        How far each value is refined: 0 the distance grids, 1 exact sphere-obstacle
        distances and the point cloud's KD-tree, 2 exact (coal).
    limits : list of float
        The limit each group was refined to: a value at or above it is only known to be
        there.
    state : asdtrrt_ompl.collision.bounds.BoundState
        The configuration's cheap bounds.
    unrefined : list of float
        The values before refining (level 0, and the exact self distances): they depend on
        the configuration alone, so a motion that needs more starts again from them.
    """

    values: list[float]
    levels: list[int]
    limits: list[float]
    state: BoundState
    unrefined: list[float]


class ClearanceRadii:
    """Certified radii of configurations for one checker's swept-motion checks.

    Groups: each body against the scene (its clearance from the checker's
    :class:`~asdtrrt_ompl.collision.bounds.LowerBounds`, refined to coal's exact value as
    needed), then each self-collision pair (always exact).  Also the groups' reach vectors,
    which bound how far a group moves for a joint displacement.  The motion checks built on
    them are :class:`~asdtrrt_ompl.collision.certificate.MotionCertificate`'s.

    Parameters
    ----------
    checker : CollisionChecker
        Supplies the robot, the pairs, the bounds, the tolerance, the placements and the
        counters.
    """

    def __init__(self, checker):
        self.checker = checker
        self.bounds = checker.bounds
        robot, names = checker.robot, checker.body_names
        self.n_bodies = len(names)
        self.n_self = len(checker.self_pairs)
        # Per group a reach vector R_g with |dx| <= R_g . |dq|.
        reach = {n: np.asarray(robot.reach_bounds(checker.pipe_attached, body=n), dtype=float)
                 for n in names}
        self.group_reach = np.array(
            [reach[n] for n in names]
            + [np.maximum(reach[a], reach[b]) for a, b in checker.self_pairs]).reshape(-1, 6)
        # ... and over all groups, for :meth:`reach_bound`.
        self.reach_max = self.group_reach.max(axis=0)
        # What refining a group from each level can gain at most (a tuning figure): the
        # grid's slack and the cover's, then the cover's, then nothing.
        grids, slack = self.bounds.grids, self.bounds.cover.slack
        grid_slack = 0.5 * math.sqrt(3.0) * grids.cell + max(grids.off, grids.hd)
        ng = self.n_bodies + self.n_self
        self.level_slack = [[0.0] * ng, [0.0] * ng, [0.0] * ng]
        for b in self.bounds.cover.active.tolist():
            self.level_slack[0][b] = slack[b] + grid_slack
            self.level_slack[1][b] = slack[b]
        # Group clearances by configuration.
        self._cache: OrderedDict[bytes, GroupClearances] = OrderedDict()
        self.cache_size = RADIUS_CACHE_SIZE
        # Cheap bounds evaluated ahead for the configurations of the running check.
        self._ahead: dict[bytes, object] = {}
        self.n_groups = ng
        self._active = self.bounds.cover.active.tolist()
        # Level of every group before refining: cheap bounds (0) for the active bodies,
        # exact (2) for the rest (no pairs, or the self pairs).
        self._level0 = [0 if g in self._active else 2 for g in range(ng)]
        self._reach_rows = np.ascontiguousarray(self.reach_max)
        # Required distances, per active row: what its grid values (primitives, cloud) are
        # reduced by, its env pairs' own, the cloud's; per self pair.
        self._self_required = checker.self_required.tolist()
        self._env_required = checker.env_required.tolist()
        cloud_req = dict(zip(checker.cloud_bodies, checker.cloud_required.tolist(),
                             strict=True))
        rows = []
        for a, body in enumerate(self._active):
            pairs = self.bounds.act_env[a]
            pair_req = checker.env_required[pairs]
            rows.append((float(pair_req.max()) if len(pairs) else 0.0,
                         cloud_req.get(checker.body_names[body], 0.0), pair_req))
        self._row_grid_required = np.array([[p, c] for p, c, _ in rows]).reshape(-1, 2)
        self._row_pair_required = [r for _, _, r in rows]
        self._row_cloud_required = [c for _, c, _ in rows]

    def clear_cache(self) -> None:
        """Forget the remembered group clearances (for timing from a cold start)."""
        self._cache.clear()

    def _groups_to_refine(self, values, levels, reach, need, caps, tolerance,
                          ratio=REFINE_RATIO) -> list[tuple[int, float]]:
        """Groups whose bound should be refined (one level) before certifying with it, with
        the limit to refine each to.

        Those at or below the tolerance (a configuration must not fail on a loose bound)
        and those that bind the certified radius well below what refining every group
        could give (``ratio``), unless already at their cap.
        """
        slack = self.level_slack
        radii, best_possible, exact_radius = [], math.inf, need
        for g in range(self.n_groups):
            travel = reach[g]
            if travel > 0.0:
                value, level = values[g], levels[g]
                radius = value / travel
                radii.append(radius)
                refined = (value + slack[level][g]) / travel
                if refined < best_possible:
                    best_possible = refined
                if level == 2 and radius < exact_radius:
                    exact_radius = radius
            else:
                radii.append(math.inf)
        target = ratio * (best_possible if best_possible < need else need)
        # An exact group's radius caps the certified one: refining any group beyond that
        # radius (or beyond the cap) changes nothing.
        two_tolerances = 2.0 * tolerance
        out = []
        for g in self._active:                    # only body groups are ever below level 2
            if levels[g] < 2:
                cap = caps[g]
                limit = reach[g] * exact_radius + two_tolerances + 1e-9
                if not limit < cap:
                    limit = cap
                value = values[g]
                if value <= tolerance or (radii[g] < target and value < limit):
                    out.append((g, limit))
        return out

    def radius(self, q: np.ndarray, B: np.ndarray, need: float) -> float:
        """Half-width in t of the interval around q(t) certified free; -1 if q fails.

        ``B`` holds each group's reach over the motion (how far it can move as t goes from
        0 to 1); ``need`` is the widest radius that helps the caller.  The group clearances
        are sound lower bounds, refined only as far as the radius or a failure needs: level
        0 the distance grids, level 1 exact sphere-obstacle distances of the few spheres
        that matter and the point cloud's KD-tree bound, level 2 coal's exact distances
        (self pairs are always exact); clearances beyond ``B · need`` are not refined.
        """
        return self._radius(q, B.tolist(), need)

    def _radius(self, q: np.ndarray, reach: list[float], need: float,
                tolerance: float | None = None, ratio: float = REFINE_RATIO) -> float:
        """:meth:`radius` with ``B`` as the list ``reach`` (``tolerance``: the checker's
        unless given; ``ratio``: see :meth:`_groups_to_refine`)."""
        checker, bounds = self.checker, self.bounds
        if tolerance is None:
            tolerance = checker.tolerance
        key = q.tobytes()
        # Above the tolerance even for a group that does not move (B = 0): a capped value
        # must never read as a failure.
        margin = 2.0 * tolerance + 1e-9
        caps = [travel * need + margin for travel in reach]
        known = self._cache.get(key)
        values = None
        if known is not None:
            # Enough for this motion if every refined value is below the limit it was
            # refined to (so it is the value, not the limit) or that limit reaches this
            # motion's cap, and no group asks for more.
            known_values, known_levels, known_limits = known.values, known.levels, known.limits
            if all(level == 0 or known_values[g] < known_limits[g] or known_limits[g] >= caps[g]
                   for g, level in enumerate(known_levels)) and \
                    not self._groups_to_refine(known_values, known_levels, reach, need, caps,
                                               tolerance, ratio):
                values = known_values
                self._cache.move_to_end(key)
        if values is None:
            # Limits only: a collision shows as a clearance <= 0 (signed distances).  The
            # segment's end states get a full state check in check_motion.
            if not checker.in_limits(q):
                return -1.0
            if known is None:
                state = checker.bound_state(q, self._ahead.pop(key, None))
                unrefined = [math.inf] * self.n_bodies
                grid_margins = (state.body - self._row_grid_required).min(axis=1).tolist()
                for body, value in zip(self._active, grid_margins, strict=True):
                    unrefined[body] = value
                unrefined += [d - r for d, r in zip(checker.self_distances()[0],
                                                    self._self_required, strict=True)]
            else:
                # Not enough for this motion: start again from level 0, whose values (the
                # cheap bounds and the exact self distances) depend on q alone and are kept.
                state, unrefined = known.state, known.unrefined
                checker.bound_state(q, state)
            values = list(unrefined)
            levels = list(self._level0)
            level1: dict[int, tuple[np.ndarray, float]] = {}   # env pair bounds, cloud value
            limits = list(caps)                   # the limit each group was refined to
            while True:
                to_refine = self._groups_to_refine(values, levels, reach, need, caps,
                                                   tolerance, ratio)
                if not to_refine:
                    break
                for g, limit in to_refine:
                    row = bounds.act_pos[g]
                    if levels[g] == 0:
                        values[g], pair_bounds, cloud = self._refine_margin(state, row, limit,
                                                                            values[g])
                        level1[g] = (pair_bounds, cloud)
                        levels[g] = 1
                    else:
                        if limits[g] < limit:
                            limit = limits[g]
                        pair_bounds, cloud = level1[g]
                        exact, _ = checker.nearest_env_pair(pair_bounds, bounds.act_env[row],
                                                            cloud, limit, self._env_required)
                        values[g] = max(values[g], exact)
                        levels[g] = 2
                    limits[g] = limit
            self._cache[key] = GroupClearances(values, levels, limits, state, unrefined)
            if len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        radius = math.inf
        for value, travel in zip(values, reach, strict=True):
            if value <= tolerance:
                return -1.0
            if travel > 0.0:
                x = value / travel
                if x < radius:
                    radius = x
        return radius

    def _refine_margin(self, state, row: int, limit: float, grid_margin: float):
        """Level 1 of active row ``row`` in margins: (value, env pair margin bounds, cloud
        margin bound); distances are refined below ``limit`` + the row's largest required
        distance, so a capped distance less its requirement stays at or above ``limit``."""
        grid_required = self._row_grid_required[row]
        pair_required = self._row_pair_required[row]
        cloud_required = self._row_cloud_required[row]
        _, pair_bounds, cloud = self.bounds.refine(state, row,
                                                   limit + float(grid_required.max()))
        pair_margins = pair_bounds - pair_required
        cloud_margin = cloud - cloud_required
        value = min(float(pair_margins.min()) if len(pair_margins) else math.inf,
                    cloud_margin)
        return max(value, grid_margin), pair_margins, cloud_margin

    def _look_ahead(self, Q) -> None:
        """Evaluate the cheap bounds of the configurations ``Q`` that :meth:`radius` will
        need (not those it remembers or cannot use), together."""
        ahead, cache, in_limits = self._ahead, self._cache, self.checker.in_limits
        todo, keys = [], []
        for q in Q:
            key = q.tobytes()
            if key not in cache and key not in ahead and key not in keys and in_limits(q):
                todo.append(q)
                keys.append(key)
        if len(todo) > 1:
            ahead.update(zip(keys, self.checker.bound_states(todo), strict=True))

    prepare = _look_ahead  # for callers proving many boxes (asdtrrt_ompl.trajectory.certify)

    def reach_bound(self, dq: Sequence[float]) -> float:
        """Bound [m] on how far any point of any checked body moves along the straight
        joint-space motion by ``dq`` (the largest per-body sum of R_i |dq_i|)."""
        return float(self.reach_max @ np.abs(np.asarray(dq, dtype=float)))

    def reach_bounds_of(self, dQ: np.ndarray) -> np.ndarray:
        """:meth:`reach_bound` of every row of ``dQ`` (K, 6): one product per row, as
        :meth:`reach_bound` computes it (a matrix-vector product rounds differently)."""
        A = np.abs(np.asarray(dQ, dtype=float).reshape(-1, 6))
        return np.matmul(A[:, None, :], self._reach_rows)[:, 0]


__all__ = ["RADIUS_CACHE_SIZE", "REFINE_RATIO", "ClearanceRadii", "GroupClearances"]
