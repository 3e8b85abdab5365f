"""Obstacle information for AS-DTRRT's guidance: repulsion (eq (8)) and density (eq (11)).

AS-DTRRT (paper §3.1) needs two things from the obstacles around a state ``x``:

* the repulsive force ``F_rep(x) = -grad U_rep(x)`` of eq (8), which bends the growth
  direction of eq (9) away from obstacles closer than ``d0``;
* ``N_obs(x)``, the number of obstacle points in a neighbourhood of ``x``, which sets the
  environment bias ``delta = exp(-N_obs / D_obs)`` of eq (11) and thus the step of eq (10).

Both reach the planner through an *environment*: any object with the two methods of
:class:`Environment`.  The planner owns the parameters (``phi_rep``, ``d0``, the
neighbourhood radius) and passes them in, so one environment serves any planner setting.
Implementations here:

* :class:`PointCloudEnvironment` — the state *is* a workspace point (2-D/3-D problems);
  obstacles are given as points, found with a uniform grid of buckets;
* :class:`ClearanceEnvironment` — any OMPL problem: the validity checker's ``clearance()``
  and its numerically estimated gradient (AS-DTRRT's choice when no environment is given
  and the clearance is meaningful, :mod:`~asdtrrt_ompl.planners.clearance`);
* :class:`NoEnvironment` — no obstacle information: ``F_rep = 0`` and ``N_obs = 0``
  (so ``delta = 1``).

An arm environment (workspace forces at control points on the links and the pipe, mapped to
joint space through Pinocchio Jacobians as ``J^T F``) implements the same two methods.

Units: everything is in the units of the state space (mm for ``problems/plane2d.yaml``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np

from asdtrrt_ompl.planners.clearance import ClearanceField, ClearanceProbe


@runtime_checkable
class Environment(Protocol):
    """What AS-DTRRT asks of the obstacles.  Both methods take a state as a 1-D array."""

    def repulsion(self, x: np.ndarray, phi_rep: float, d0: float) -> np.ndarray:
        """Repulsive force ``-grad U_rep`` of eq (8) at ``x`` (zero beyond ``d0``).

        Returns an array of the state's dimension.  ``phi_rep`` is dimensionless here: see
        :func:`repulsive_magnitude` for how it scales eq (8).
        """
        ...

    def obstacle_count(self, x: np.ndarray, radius: float) -> float:
        """``N_obs`` of eq (11): obstacle points within ``radius`` of ``x`` (may be fractional)."""
        ...


def query(env, x: np.ndarray, phi_rep: float, d0: float, radius: float) -> tuple[np.ndarray, float]:
    """``(repulsion(x, phi_rep, d0), obstacle_count(x, radius))`` in one call.

    An environment may define a ``query`` method with this signature that answers both from
    one look-up (the point cloud gathers its nearby points once; the clearance environment
    calls ``clearance()`` once); otherwise the two methods of :class:`Environment` are called.
    """
    own = getattr(env, "query", None)
    if own is not None:
        return own(x, phi_rep, d0, radius)
    return env.repulsion(x, phi_rep, d0), env.obstacle_count(x, radius)


def repulsive_magnitude(d: np.ndarray, phi_rep: float, d0: float) -> np.ndarray:
    """Magnitude of ``-grad U_rep`` of eq (8) at obstacle distance ``d``.

    eq (8) gives ``U_rep = 1/2 phi (1/d - 1/d0)^2`` for ``d <= d0``, whose gradient has
    magnitude ``phi (1/d - 1/d0) / d^2``.  Its value depends on the length unit, so the
    coefficient is written as ``phi = phi_rep * d0^3`` with ``phi_rep`` dimensionless:

        |F_rep| = phi_rep * (d0/d - 1) * (d0/d)^2,

    which is 0 at ``d = d0``, ``4 phi_rep`` at ``d = d0/2`` and grows without bound as
    ``d -> 0`` — the shape of eq (8), in any unit.  ``d`` is floored at ``1e-9 d0`` so a
    state on an obstacle gets a large finite force instead of a division by zero.
    """
    d = np.maximum(np.asarray(d, dtype=float), 1e-9 * d0)
    ratio = d0 / d
    return np.where(d <= d0, phi_rep * (ratio - 1.0) * ratio * ratio, 0.0)


class NoEnvironment:
    """No obstacle information: ``F_rep = 0`` and ``N_obs = 0`` (``delta = 1`` in eq (11))."""

    def repulsion(self, x: np.ndarray, phi_rep: float, d0: float) -> np.ndarray:
        return np.zeros(len(x))

    def obstacle_count(self, x: np.ndarray, radius: float) -> float:
        return 0.0

    def __repr__(self) -> str:
        return "NoEnvironment()"


class PointCloudEnvironment:
    """Obstacles as a point cloud in the state's own space (state = workspace point).

    The repulsion at ``x`` is the mean of eq (8)'s force over the cloud points within
    ``d0``: each point pushes along ``(x - p)/|x - p|`` with :func:`repulsive_magnitude`.
    Taking the mean rather than the sum keeps the force independent of how densely the
    obstacle surfaces were sampled, and lets opposite walls of a corridor cancel so the
    guidance does not block narrow passages.  ``N_obs`` counts the points within the
    neighbourhood radius (eq (11)).

    Points are bucketed in a uniform grid whose cell is ``cell`` wide; a query inspects the
    ``3^D`` cells around ``x`` (more if a radius exceeds the cell), so queries cost
    O(points nearby), vectorised.  The gathered points of a block of cells are memoised (at
    most :attr:`MEMO_LIMIT` blocks), and :meth:`query` answers repulsion and ``N_obs``
    together from one gather.

    Parameters
    ----------
    points : array_like, shape (N, D)
        Obstacle points, in the state space's units.  ``D`` must match the state dimension.
    cell : float
        Bucket width; choose about the larger of ``d0`` and the neighbourhood radius.
    offset : float, optional
        Subtracted from every point distance: the radius of the obstacle points themselves
        (0 for bare points; the obstacles' own thickness if points sample a centre line).
    """

    #: Most memoised neighbourhood blocks kept (then the memo starts afresh).
    MEMO_LIMIT = 4096

    def __init__(self, points, cell: float, offset: float = 0.0):
        pts = np.asarray(points, dtype=float)
        if pts.ndim != 2 or pts.shape[0] == 0:
            raise ValueError(f"points must be a non-empty (N, D) array, got shape {pts.shape}")
        if not np.all(np.isfinite(pts)):
            raise ValueError("points must be finite")
        if not cell > 0:
            raise ValueError(f"cell must be positive, got {cell}")
        self.points = pts
        self.cell = float(cell)
        self.offset = float(offset)
        self.dimension = pts.shape[1]
        keys = np.floor(pts / self.cell).astype(np.int64)
        order = np.lexsort(keys.T[::-1])
        keys, self._sorted = keys[order], pts[order]
        change = np.any(np.diff(keys, axis=0) != 0, axis=1)
        starts = np.concatenate([[0], np.nonzero(change)[0] + 1])
        ends = np.concatenate([starts[1:], [len(keys)]])
        self._buckets = {tuple(keys[s]): (s, e) for s, e in zip(starts, ends, strict=True)}
        self._offsets_cache: dict[int, np.ndarray] = {}
        self._near_memo: dict[tuple, np.ndarray] = {}

    def _near(self, x: np.ndarray, reach: float) -> np.ndarray:
        """Cloud points in the cells that can hold a point within ``reach`` of ``x``.

        The gathered block of cells is memoised per (centre cell, span): the planner asks
        again and again around the same few cells, and the gather (a Python loop over
        ``(2 span + 1)^D`` buckets) costs more than the distance computation that follows.
        """
        span = max(1, math.ceil(reach / self.cell))
        centre = tuple(math.floor(v / self.cell) for v in x[: self.dimension])
        memo_key = (span, centre)
        near = self._near_memo.get(memo_key)
        if near is not None:
            return near
        offsets = self._offsets_cache.get(span)
        if offsets is None:
            axes = [np.arange(-span, span + 1)] * self.dimension
            offsets = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, self.dimension)
            self._offsets_cache[span] = offsets
        chunks = []
        for key in map(tuple, offsets + np.array(centre, dtype=np.int64)):
            se = self._buckets.get(key)
            if se is not None:
                chunks.append(self._sorted[se[0] : se[1]])
        if not chunks:
            near = np.empty((0, self.dimension))
        else:
            near = np.concatenate(chunks) if len(chunks) > 1 else chunks[0]
        if len(self._near_memo) >= self.MEMO_LIMIT:
            self._near_memo.clear()
        self._near_memo[memo_key] = near
        return near

    def _check(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if len(x) != self.dimension:
            raise ValueError(f"state has {len(x)} coordinates, point cloud has {self.dimension}")
        return x

    def _distances(self, x: np.ndarray, reach: float):
        """Nearby points' offsets ``x - p``, centre distances and surface distances."""
        near = self._near(x, reach + self.offset)
        diff = x - near
        centre_dist = np.sqrt(np.einsum("ij,ij->i", diff, diff))
        return diff, centre_dist, centre_dist - self.offset

    def _force(self, diff, centre_dist, d, phi_rep: float, d0: float) -> np.ndarray:
        inside = np.flatnonzero(d <= d0)
        if inside.size == 0:
            return np.zeros(self.dimension)
        # repulsive_magnitude() inlined for the points within d0 (this runs once per
        # extension).  A point exactly at x has no direction: it contributes no push (the
        # state is invalid anyway and the motion to it will be rejected by the checker).
        ratio = d0 / np.maximum(d[inside], 1e-9 * d0)
        weight = phi_rep * (ratio - 1.0) * ratio * ratio / np.maximum(centre_dist[inside], 1e-12)
        return weight @ diff[inside] / inside.size

    def repulsion(self, x: np.ndarray, phi_rep: float, d0: float) -> np.ndarray:
        x = self._check(x)
        return self._force(*self._distances(x, d0), phi_rep, d0)

    def obstacle_count(self, x: np.ndarray, radius: float) -> float:
        x = self._check(x)
        return float(np.count_nonzero(self._distances(x, radius)[2] <= radius))

    def query(
        self, x: np.ndarray, phi_rep: float, d0: float, radius: float
    ) -> tuple[np.ndarray, float]:
        """Repulsion and ``N_obs`` from one gather of the nearby points (see :func:`query`)."""
        x = self._check(x)
        diff, centre_dist, d = self._distances(x, max(d0, radius))
        return self._force(diff, centre_dist, d, phi_rep, d0), float(np.count_nonzero(d <= radius))

    def __repr__(self) -> str:
        return (
            f"PointCloudEnvironment({len(self.points)} points, dim={self.dimension}, "
            f"cell={self.cell:g}, offset={self.offset:g})"
        )


class ClearanceEnvironment:
    """Obstacle information from an OMPL validity checker's ``clearance()``, any state space.

    The distance of eq (8) is ``c(x) = si.getStateValidityChecker().clearance(state)``; the
    repulsion is ``|F_rep(c)| * grad c / |grad c|`` with the gradient estimated by forward
    differences of step ``h`` along each coordinate (``D`` more clearance calls, made only
    when ``c(x) <= d0``, so open space costs one call).  The clearance at ``x`` itself is
    remembered (a :class:`~asdtrrt_ompl.planners.clearance.ClearanceField`, which the
    planner's clearance certificate may share): tree nodes are asked again and again.

    A clearance has no points to count, so ``N_obs`` of eq (11) is modelled as the share of
    the neighbourhood ball that obstacles may reach: ``N_obs = points_per_ball *
    max(0, 1 - c / radius)`` — 0 in the open, ``points_per_ball`` when touching an obstacle.
    With ``points_per_ball = D_obs`` that makes ``delta`` run from 1 to ``exp(-1)``.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Its validity checker should implement ``clearance`` (a signed distance is best).
        OMPL's default returns 0 everywhere, which gives no force and a constant ``delta``.
    h : float
        Finite-difference step, in state units.
    points_per_ball : float
        ``N_obs`` reported when the clearance is zero.
    field : ClearanceField, optional
        Where the clearance is asked (default: a field of its own over ``si``).
    """

    def __init__(self, si, h: float, points_per_ball: float = 10.0,
                 field: ClearanceField | None = None, share: float = 1.0,
                 cost_ratio: float = 0.0, work: Callable[[], float] | None = None):
        if not h > 0:
            raise ValueError(f"h must be positive, got {h}")
        if not 0 < share <= 1:
            raise ValueError(f"share must be in (0, 1], got {share}")
        self.si = si
        self.h = float(h)
        self.points_per_ball = float(points_per_ball)
        self.field = field if field is not None else ClearanceField(si)
        self._dim = si.getStateSpace().getDimension()
        self.share = float(share)
        # Rationing counts calls, not seconds, so that the same seed gives the same path
        # whatever the machine's load: a clearance() call weighs its cost ratio (rounded to
        # a power of 2), an isValid call 1.  A clearance() as cheap as a few isValid calls
        # (ratio below RATION_FROM) is never rationed.
        self.cost_weight = rounded_ratio(cost_ratio)
        self._rationed = work is not None and share < 1 and self.cost_weight >= RATION_FROM
        self._work = work
        self._factor = share / (1.0 - share) if share < 1 else math.inf
        self.units = 0.0  # guidance calls x cost_weight
        self.seconds = 0.0  # in guidance queries (the certificate's calls are not guidance)
        self.skipped = 0

    def within_share(self) -> bool:
        """Whether one more guidance call keeps guidance within :attr:`share` of the
        solve's work so far (its calls weighted by :attr:`cost_weight` against the
        planner's ``isValid`` calls; a query's gradient may overshoot by D calls)."""
        if not self._rationed:
            return True
        return self.units + self.cost_weight <= self._factor * float(self._work())

    def _spent(self, calls_before: int, t0: float) -> None:
        self.units += self.cost_weight * (self.field.calls - calls_before)
        self.seconds += time.perf_counter() - t0

    @property
    def calls(self) -> int:
        """``clearance()`` calls of its field."""
        return self.field.calls

    def clearance(self, x: np.ndarray) -> float:
        """``clearance()`` of the validity checker at ``x`` (remembered)."""
        return self.field.at(np.asarray(x, dtype=float))

    def _repulsion_at(self, x: np.ndarray, c: float, phi_rep: float, d0: float) -> np.ndarray:
        if c > d0:
            return np.zeros(self._dim)
        grad = np.empty(self._dim)
        base = x.tolist()
        for i in range(self._dim):
            moved = list(base)
            moved[i] += self.h
            grad[i] = (self.field.raw(moved) - c) / self.h
        norm = math.sqrt(float(grad @ grad))
        if norm < 1e-12:
            return np.zeros(self._dim)
        ratio = d0 / max(c, 1e-9 * d0)  # repulsive_magnitude() for one distance c <= d0
        return grad * (phi_rep * (ratio - 1.0) * ratio * ratio / norm)

    def repulsion(self, x: np.ndarray, phi_rep: float, d0: float) -> np.ndarray:
        return self.query(x, phi_rep, d0, math.inf)[0]

    def obstacle_count(self, x: np.ndarray, radius: float) -> float:
        if not self.within_share():
            self.skipped += 1
            return 0.0
        t0, calls = time.perf_counter(), self.field.calls
        c = self.clearance(x)
        self._spent(calls, t0)
        return self.points_per_ball * max(0.0, 1.0 - c / radius)

    def query(
        self, x: np.ndarray, phi_rep: float, d0: float, radius: float
    ) -> tuple[np.ndarray, float]:
        """Repulsion and ``N_obs`` from one ``clearance()`` at ``x`` (see :func:`query`).

        Over its :attr:`share` of the solve's work the query is skipped (counted in
        :attr:`skipped`): no force and ``N_obs = 0`` there, as without an environment, so
        a costly ``clearance()`` guides fewer nodes instead of slowing the search.
        """
        if not self.within_share():
            self.skipped += 1
            return np.zeros(self._dim), 0.0
        t0, calls = time.perf_counter(), self.field.calls
        x = np.asarray(x, dtype=float)
        c = self.clearance(x)
        answer = self._repulsion_at(x, c, phi_rep, d0), self.points_per_ball * max(
            0.0, 1.0 - c / radius
        )
        self._spent(calls, t0)
        return answer

    def __repr__(self) -> str:
        return f"ClearanceEnvironment(h={self.h:g}, points_per_ball={self.points_per_ball:g})"


#: Where a planner's environment came from: the caller's, the validity checker's clearance
#: (chosen automatically; "clearance-rationed" when its share of the solve ran out and some
#: nodes went unguided), or none.
ENVIRONMENT_SOURCES = ("given", "clearance", "clearance-rationed", "none")

#: Finite-difference step of the automatic clearance environment, x the maximum extent.
CLEARANCE_GRADIENT_STEP = 1e-4


def rounded_ratio(ratio: float) -> float:
    """A cost ratio rounded to a power of 2 (at least 1): measured timings jitter, the
    rounded value rarely does, so rationing decisions repeat from run to run."""
    if not ratio > 1.0 or not math.isfinite(ratio):
        return 1.0
    return float(2.0 ** round(math.log2(ratio)))


#: Cost weights (rounded clearance()/isValid cost ratios) from which guidance is rationed.
RATION_FROM = 8.0


def choose_environment(si, given, probe: ClearanceProbe, field: ClearanceField | None = None,
                       share: float = 1.0, work: Callable[[], float] | None = None
                       ) -> tuple[object, str]:
    """The environment a planner uses and where it came from (:data:`ENVIRONMENT_SOURCES`).

    An environment ``given`` explicitly wins.  Else the validity checker's ``clearance()``
    where ``probe`` (:func:`~asdtrrt_ompl.planners.clearance.probe_clearance`) found it
    meaningful: a :class:`ClearanceEnvironment` over ``field`` that spends at most
    ``share`` of the solve's work (``work()``: the planner's ``isValid`` calls so far),
    weighing each call by the probe's cost ratio.  Else :class:`NoEnvironment`.
    """
    if given is not None:
        return given, "given"
    if probe.meaningful:
        h = CLEARANCE_GRADIENT_STEP * si.getStateSpace().getMaximumExtent()
        return ClearanceEnvironment(si, h=h, field=field, share=share,
                                    cost_ratio=probe.cost_ratio, work=work), "clearance"
    return NoEnvironment(), "none"
