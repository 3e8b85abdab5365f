"""AS-DTRRT: the APF-guided, adaptive-step dual-tree RRT of the paper's §3.1, as an OMPL planner.

Algorithm (one iteration grows one tree; the trees take turns, as in RRTConnect):

1. Sample ``x_rand`` uniformly in the space's bounds from the planner's own RNG (with
   probability ``goal_bias`` it is one of the other tree's roots instead).
2. ``x_near`` is the tree's node nearest to ``x_rand`` (Euclidean; numpy, vectorised).
3. Growth direction, eq (9): ``F = F_rand + F_att + F_rep`` with

   * ``F_rand = (x_rand - x_near) / |x_rand - x_near|``;
   * ``F_att`` — eq (7)'s force ``-grad U_att = phi_att (x_goal - x)`` taken with its
     direction and a constant magnitude ``phi_att`` (relative to the unit ``F_rand``).  The
     literal gradient grows with the distance to the target and would swamp ``F_rand``
     everywhere except beside the target, which turns the planner into a greedy descent that
     sticks in every concave obstacle.  **The target** (``attract_to``): by default the
     other tree's node nearest ``x_near`` — §3.1.1 says the resultant force is used "to
     guide the generation of new nodes, thereby directing the rapid connection of the dual
     trees", so each tree is pulled toward where the other tree already is, not toward a
     root that may lie behind the other tree's obstacles (``"root"``: the other tree's
     nearest root, i.e. the goal for the start tree and the start for the goal tree);
   * ``F_rep`` — eq (8)'s repulsion within ``d0`` of obstacles, from the
     :mod:`~asdtrrt_ompl.planners.environment`, **capped** at ``rep_limit`` times
     ``|F_rand + F_att|``.  Eq (8) grows without bound as ``d -> 0``; uncapped, it points
     every node near a wall straight away from it, so the trees are pushed out of the
     10-20 mm gaps they must pass and the APF variant made twice the nodes of the
     ablations.  Capped, it can at most cancel the other two terms' component into the
     wall: it turns a step along a wall instead of into it (§3.1.1: repulsion is there to
     "avoid obstacles", not to forbid narrow passages).
   * **Blocked nodes fall back to F_rand.**  When an APF-guided step from a node is blocked
     even after the shrink-retry, the node is marked and later extensions from it use
     ``F_rand`` alone.  Otherwise the attraction sends the same frontier node into the
     same wall every time the node is chosen (a node beside a wall has a large Voronoi
     region), which is exactly the "numerous invalid paths" §3.1.1 sets out to remove.
     The random term keeps the probabilistic completeness of the underlying RRT.

4. Step length, eq (10): ``S(x) = S0 (1 + delta rho)`` at ``x_near`` with
   ``delta = exp(-N_obs / D_obs)`` (eq 11; ``N_obs`` from the environment within
   ``radius``) and ``rho = 1 - exp(-alpha |x - x_goal|)`` (eq 12), ``x_goal`` being the
   attraction target of step 3.  **The paper's prose and eq (12) disagree**: the text says
   ``rho -> 1`` as the node approaches the goal, but eq (12) gives ``rho -> 0`` there (and
   ``rho -> 1`` far away).  Both are available (``rho_form``): ``"printed"`` (default)
   follows eq (12), so the step is ``S0`` beside the target and up to ``2 S0`` far from it
   in open space; ``"prose"`` uses ``rho = exp(-alpha |x - x_goal|)``, so the step grows
   near the target.  ``S`` always lies in ``[S0, 2 S0]`` before any shrink.

   ``alpha`` has units of 1/(state unit).  The paper's 0.8 is per mm, which on its own
   maps makes ``rho`` saturate within a few millimetres (``rho > 0.99`` beyond 6 mm), and
   on the arm (0.8/mm converted to radians of the boom) within 0.002 rad: the adaptive
   step then does nothing measurable.  So ``alpha = 0`` (the default) scales it to the
   query: ``alpha = ln(10) / D``, ``D`` the distance between the first start and goal
   states, so ``rho`` (printed) runs from 0.1 at ``0.046 D`` to 0.9 at ``D``.  Giving
   ``alpha`` explicitly (e.g. the paper's literal 0.8 on a map in mm) uses that value.
   The step is never longer than ``|x_rand - x_near|``, so a sample is reached, not
   jumped.  Repulsion and ``N_obs`` come from one environment query per node.
5. ``x_new = x_near + S F/|F|`` (clipped to the bounds) is kept only if
   ``si.checkMotion(x_near, x_new)`` accepts it (the validator installed in ``si``: discrete
   for point problems, swept-volume for the arm; it checks the end state itself, so the
   planner never calls ``isValid`` on it as well).  A blocked step is shrunk by ``shrink``
   and retried along the same direction until it would fall below ``shrink_floor * S0``
   (§3.1.2: "once the search node appears in the obstacle, the search path ... will be
   directly abandoned" is the failure the adaptive step avoids).  The default floor is
   ``S0/2``: one or two retries, never a bunch of millimetre nodes along a wall.
6. Greedy connect (RRTConnect's CONNECT): the other tree steps from its node nearest
   ``x_new`` straight toward it (eq 7's direction only: repulsion would bend the steps away
   from a target that lies near an obstacle and stop them converging) with the adaptive
   step ``S(x)`` of eq (10), until it reaches ``x_new`` (solution) or a step is blocked.
   A blocked connect step is *not* shrunk and retried: a blocked connect is the normal
   outcome while the trees are apart, and retries there only added short nodes against
   walls (measured on ``problems/plane2d.yaml``: +40 % motion checks, longer paths).

Corner cutting (``simplify``, on by default).  It stops at the first solution, then cuts
the corners of the raw path with :func:`asdtrrt_ompl.planners.shortcut.cut_corners` (a far
visible node per kept node by bisection, then rounds of cuts at the corners; the
:mod:`~asdtrrt_ompl.planners.shortcut` module says how).  The same post-processing is offered
to any planner's path as :func:`asdtrrt_ompl.shorten`.

No motion is checked twice in a solve: every check goes through one
:class:`~asdtrrt_ompl.planners.shortcut.MotionMemo` keyed on the end points (either
direction), which the corner cutting shares with the search.  In the search it catches the
goal-biased sample that meets the same blocked node again.

Ablations (the paper's Fig 7 and Table 2), one switch each: ``apf=False`` uses
``F = F_rand`` (no attraction, no repulsion, no blocked-node marks); ``adaptive_step=False``
uses the fixed step ``S0`` everywhere (extension and connect; eqs 10-12 off);
``shrink_retry=False`` drops a blocked step at once (§3.1.2 off).  All three off is the
paper's D-RRT, a plain dual-tree RRT with greedy connect (the benchmark's ``DTRRT``).  All
variants share the corner cutting; ``simplify=False`` returns the raw path.

Status: ``EXACT_SOLUTION`` with the path added to the problem definition, or ``TIMEOUT`` when
``ptc`` fires or ``max_iterations`` is reached — never an approximate or fake path.  Any
exception (for instance from the environment) becomes ``CRASH`` (see
:class:`~asdtrrt_ompl.planners.base.PythonPlanner`).
"""

from __future__ import annotations

import math

import numpy as np
import ompl.base as ob
import ompl.util as ou

from asdtrrt_ompl.ompl_bridge.convert import make_path, motion_checker, set_state, state_values
from asdtrrt_ompl.planners.base import PythonPlanner
from asdtrrt_ompl.planners.environment import NoEnvironment
from asdtrrt_ompl.planners.environment import query as env_query
from asdtrrt_ompl.planners.params import anything, choice, declare, integer, numeric, switch
from asdtrrt_ompl.planners.shortcut import (
    LazyMotionMemo,
    MotionMemo,
    certified_cut,
    fine_check,
    polyline_length,
    sampling_margin,
)
from asdtrrt_ompl.planners.tree import Tree, TreeSnapshot

#: Bin edges of the step-size histogram, in units of ``S0`` (counters "step hist 0" ...).
#: S0 itself lies inside a bin ([0.95, 1.05)), so a fixed step is not split by rounding.
STEP_HIST_EDGES = (0.0, 0.25, 0.5, 0.75, 0.95, 1.05, 1.25, 1.5, 1.75, 2.0 + 1e-9)

#: S0 when ``step_size`` is 0: this fraction of the space's maximum extent.  The paper's
#: 10 mm on a ~100 mm map is about 0.07 of the map's diagonal; 0.05 keeps the largest
#: adaptive step (2 S0) at 0.1 of the extent, half of RRTConnect's default range.
DEFAULT_STEP_FRACTION = 0.05

#: Choices of ``rho_form``: eq (12) as printed, or as the paper's prose describes it.
RHO_FORMS = ("printed", "prose")

#: Choices of ``attract_to``: the target of eq (7)'s attraction for a tree's extension.
ATTRACT_TO = ("nearest", "root")

#: AS-DTRRT's parameters (the paper's symbols in the docs), declared once.
PARAMS = declare(
    switch("apf", True, "Artificial potential field guidance, eq (9) (False: F = F_rand)."),
    switch("adaptive_step", True, "Adaptive step of eqs (10)-(12) (False: the fixed step S0)."),
    switch("shrink_retry", True, "Shrink a blocked extension step and retry it (§3.1.2; "
           "False: a blocked step is dropped)."),
    numeric("step_size", 0.0, "S0 of eq (10), state units; 0 = DEFAULT_STEP_FRACTION x the "
            "space's maximum extent."),
    numeric("alpha", 0.0, "Distance sensitivity of eq (12), 1/(state unit); 0 = ln(10) / the "
            "start-goal distance (rho spans 0.1-0.9 over the query); the paper's literal 0.8 "
            "is per mm."),
    choice("rho_form", "printed", RHO_FORMS, "Eq (12) as printed, rho = 1 - exp(-alpha d) "
           "(the step grows away from the target), or as the paper's prose describes it, "
           "rho = exp(-alpha d) (the step grows near the target)."),
    numeric("phi_att", 0.5, "Magnitude of F_att relative to the unit F_rand (eq 7's "
            "coefficient; not given in the paper: 0.5 makes the target direction a bias, "
            "not a rule)."),
    numeric("phi_rep", 0.25, "Dimensionless repulsive coefficient of eq (8) (see "
            "environment.repulsive_magnitude): |F_rep| is 4 phi_rep at d0/2; capped by "
            "rep_limit."),
    numeric("d0", 0.0, "Distance threshold of eq (8), state units; 0 = S0/2 (repulsion acts "
            "only in the last half step before an obstacle; d0 = S0 pushed the trees out of "
            "the 10-20 mm gaps of problems/plane2d.yaml, measured)."),
    numeric("d_obs", 10.0, "D_obs of eq (11), obstacle points (not given in the paper).",
            low_open=True),
    numeric("radius", 0.0, "Neighbourhood radius in which N_obs (eq 11) is counted, state "
            "units; 0 = 2 S0 (the largest step)."),
    numeric("shrink", 0.5, "Factor applied to a blocked step before retrying (§3.1.2).",
            low_open=True, high=1.0, high_open=True),
    numeric("shrink_floor", 0.5, "Smallest retried step as a fraction of S0 (a blocked step "
            "of S0 to 2 S0 is retried once or twice; 0.2 added many short nodes against "
            "walls, measured).", low_open=True, high=1.0),
    numeric("goal_bias", 0.05, "Probability that x_rand is one of the other tree's roots.",
            high=1.0),
    switch("simplify", True, "Cut corners after the first solution (planners.shortcut)."),
    anything("environment", "Source of F_rep and N_obs (an environment.Environment); "
             "None: NoEnvironment (F_rep = 0, N_obs = 0)."),
    integer("max_iterations", 0, "Stop with TIMEOUT after this many extensions (0: "
            "unlimited); the paper's protocol uses 5000."),
    choice("attract_to", "nearest", ATTRACT_TO, "Target of the attraction (eq 7) and of rho "
           "(eq 12): the other tree's node nearest x_near (§3.1.1's rapid connection of the "
           "dual trees) or the other tree's nearest root (the goal for the start tree)."),
    numeric("rep_limit", 1.0, "Cap on |F_rep| as a multiple of |F_rand + F_att| (inf: eq (8) "
            "uncapped, which doubled nodes and motion checks on problems/plane2d.yaml).",
            allow_inf=True),
    integer("shortcut_rounds", 3, "Rounds of corner cuts after the far-visible-node pass "
            "(each costs about one more check of the path's length)."),
    switch("lazy", True, "Lazy certification: where the motion validator offers a cheap "
           "pre-check (ours do), the search and the corner cutting use it, and only the "
           "returned path's motions get the full check (si.checkMotion); failures are "
           "remembered and repaired, so the returned path is always fully checked."),
)


class _GuidedTree(Tree):
    """A tree whose nodes remember whether their APF-guided extension was blocked.

    ``guided[i]`` is False once an APF-guided extension from node ``i`` was blocked: later
    extensions from that node use ``F_rand`` alone (see the module docstring, step 3).
    """

    def __init__(self, dim: int, capacity: int = 256):
        super().__init__(dim, capacity)
        self.guided = np.ones(capacity, dtype=bool)

    def _grow(self) -> None:
        super()._grow()
        self.guided = np.concatenate([self.guided, np.ones_like(self.guided)])


class ASDTRRT(PythonPlanner):
    """AS-DTRRT (paper §3.1, eqs 7-12) as an ``ompl.base.Planner`` on a RealVectorStateSpace.

    See the module docstring for the algorithm.  Every parameter is a constructor keyword
    and an attribute of the same name; change attributes between solves, not during one.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a bounded ``RealVectorStateSpace`` (bounds read from the space).
    seed : int, optional
        Seed of the planner's own ``ompl.util.RNG``; default drawn from OMPL's global RNG.
    name : str
        The planner's name in OMPL ("ASDTRRT").
    {parameters}

    Attributes
    ----------
    counters : dict
        After a run: ``iterations``, ``start tree size``, ``goal tree size``, ``nodes``,
        ``validity checks``, ``motion checks``, ``collision checks`` (their sum),
        ``shrink retries``, ``blocked extensions``, ``steps``, ``step mean``, ``step min``,
        ``step max``, ``step hist 0`` … ``step hist 8`` (bins :data:`STEP_HIST_EDGES` × S0),
        ``goal states``, ``environment queries``, ``path states raw``, ``path states``,
        ``path length raw``, ``path length``, ``iteration limit``, ``search motion
        checks`` and ``shortcut motion checks`` (the motion checks before and after the
        trees joined), ``unguided nodes`` (nodes whose APF-guided step was blocked, which
        now extend along ``F_rand``).
    step_sizes : list of float
        Length of every accepted step of the last run, state units.
    start_tree, goal_tree : TreeSnapshot or None
        The two trees of the last run (also after a TIMEOUT), for pictures.
    raw_path, path : numpy.ndarray or None
        The solution before and after corner cutting, shape (K, D).
    """

    PARAMS = PARAMS
    DEFAULT_NAME = "ASDTRRT"

    def __init__(self, si: ob.SpaceInformation, *, seed: int | None = None,
                 name: str | None = None, **params):
        super().__init__(si, seed=seed, name=name, **params)
        self._reset_results()

    # -- parameters -----------------------------------------------------------------------
    def _resolved_parameters(self) -> dict[str, float]:
        """S0, d0 and the N_obs radius with their 0 = default choices resolved."""
        s0 = self.step_size or DEFAULT_STEP_FRACTION * self._space.getMaximumExtent()
        out = {"step_size": s0, "d0": self.d0 or 0.5 * s0, "radius": self.radius or 2.0 * s0}
        alpha = getattr(self, "_alpha", None)  # resolved by a solve (from its query)
        if alpha is not None:
            out["alpha"] = alpha
        return out

    # -- hooks of PythonPlanner -----------------------------------------------------------
    def _reset_results(self) -> None:
        self.step_sizes: list[float] = []
        self.start_tree: TreeSnapshot | None = None
        self.goal_tree: TreeSnapshot | None = None
        self.raw_path: np.ndarray | None = None
        self.path: np.ndarray | None = None

    def _clear(self) -> None:
        self._reset_results()

    # -- geometry helpers -----------------------------------------------------------------
    def _state_ok(self, x: np.ndarray) -> bool:
        set_state(self._sa, x)
        self._n_valid += 1
        return bool(self._si.isValid(self._sa))

    def _environment(self, x: np.ndarray, repulsion: bool) -> tuple[np.ndarray | None, float]:
        """``(F_rep, N_obs)`` at ``x`` from one environment query (what the settings need)."""
        count = self.adaptive_step
        if not (repulsion or count):
            return None, 0.0
        self._n_env += 1
        if repulsion and count:
            f_rep, n_obs = env_query(self._env, x, self.phi_rep, self._d0, self._radius)
            return np.asarray(f_rep, dtype=float), float(n_obs)
        if repulsion:
            return np.asarray(self._env.repulsion(x, self.phi_rep, self._d0), dtype=float), 0.0
        return None, float(self._env.obstacle_count(x, self._radius))

    def _auto_alpha(self, start: np.ndarray, goal: np.ndarray) -> float:
        """``alpha = ln(10) / D`` for the start-goal distance ``D`` (module docstring, 4)."""
        d = float(np.linalg.norm(goal - start))
        return math.log(10.0) / d if d > 0.0 else 1.0 / self._s0

    def _step_length(self, n_obs: float, dist_target: float) -> float:
        """``S(x)`` of eq (10) with ``delta`` from eq (11) and ``rho`` from eq (12)."""
        if not self.adaptive_step:
            return self._s0
        delta = math.exp(-n_obs / self.d_obs)  # eq (11)
        rho = math.exp(-self._alpha * dist_target)
        if self.rho_form == "printed":
            rho = 1.0 - rho  # eq (12) as printed
        return self._s0 * (1.0 + delta * rho)  # eq (10)

    def _try_step(self, x_from: np.ndarray, direction: np.ndarray, step: float, retry: bool):
        """Move ``step`` along unit ``direction``; shrink and retry when blocked (§3.1.2).

        Returns the new point and its step length, or ``None`` when every try is blocked.
        """
        floor = self.shrink_floor * self._s0
        while True:
            x_new = np.clip(x_from + step * direction, self._low, self._high)
            if self._visible(x_from, x_new):
                d = x_new - x_from
                return x_new, math.sqrt(float(d @ d))
            step *= self.shrink
            if not retry or step < floor - 1e-12:
                self._n_blocked += 1
                return None
            self._n_retry += 1

    # -- the search -----------------------------------------------------------------------
    def _extend(self, tree: _GuidedTree, other: _GuidedTree) -> int | None:
        """One guided extension of ``tree`` (steps 1-5 of the module docstring)."""
        rng = self.rng
        if self.goal_bias > 0 and rng.uniform01() < self.goal_bias:
            x_rand = other.states[other.roots[int(rng.uniformInt(0, len(other.roots) - 1))]]
        else:
            x_rand = self.uniform_state_values(self._low, self._high)
        i_near = tree.nearest(x_rand)
        x_near = tree.states[i_near]
        to_rand = x_rand - x_near
        dist_rand = math.sqrt(float(to_rand @ to_rand))
        if dist_rand < 1e-12:
            return None
        f = to_rand / dist_rand  # F_rand
        guided = self.apf and bool(tree.guided[i_near])
        if self.attract_to == "nearest":
            target = other.states[other.nearest(x_near)]
        else:
            target = other.nearest_root(x_near)
        to_target = target - x_near
        dist_target = math.sqrt(float(to_target @ to_target))
        f_rep, n_obs = self._environment(x_near, guided)
        if guided:
            if dist_target > 1e-12:
                f = f + self.phi_att * to_target / dist_target  # F_att, eq (7)
            rep = math.sqrt(float(f_rep @ f_rep))
            if rep > 0.0:
                limit = self.rep_limit * math.sqrt(float(f @ f))
                f = f + (f_rep * (limit / rep) if rep > limit else f_rep)  # eq (8)
        norm = math.sqrt(float(f @ f))
        direction = f / norm if norm > 1e-12 else to_rand / dist_rand  # eq (9)
        step = min(self._step_length(n_obs, dist_target), dist_rand)
        moved = self._try_step(x_near, direction, step, retry=self.shrink_retry)
        if moved is None:
            if guided:
                tree.guided[i_near] = False
                self._n_unguided += 1
            return None
        self.step_sizes.append(moved[1])
        return tree.add(moved[0], i_near)

    def _connect(self, tree: _GuidedTree, x_target: np.ndarray, ptc) -> int | None:
        """Greedy connect of ``tree`` toward ``x_target``; index of the node reaching it."""
        i = tree.nearest(x_target)
        while True:
            x = tree.states[i]
            to_target = x_target - x
            dist = math.sqrt(float(to_target @ to_target))
            if dist < 1e-12:
                return i
            _, n_obs = self._environment(x, False)
            step = self._step_length(n_obs, dist)
            if step >= dist:
                if not self._visible(x, x_target):
                    self._n_blocked += 1
                    return None
                self.step_sizes.append(dist)
                return tree.add(x_target, i)
            moved = self._try_step(x, to_target / dist, step, retry=False)
            if moved is None:
                return None
            self.step_sizes.append(moved[1])
            i = tree.add(moved[0], i)
            if ptc():
                return None

    def _solve(self, ptc) -> ob.PlannerStatus:
        self._reset_results()
        space = self._space
        self._dim = space.getDimension()
        bounds = space.getBounds()
        self._low = np.array(bounds.low, dtype=float)
        self._high = np.array(bounds.high, dtype=float)
        resolved = self._resolved_parameters()
        self._alpha = self.alpha if self.alpha > 0 else None
        self._s0, self._d0, self._radius = (
            resolved["step_size"],
            resolved["d0"],
            resolved["radius"],
        )
        self._env = self.environment if self.environment is not None else NoEnvironment()
        self._sa = self._si.allocState()
        self._n_valid = self._n_retry = self._n_blocked = self._n_env = 0
        self._n_unguided = self._n_repairs = 0
        self._search_calls: int | None = None
        # si.checkMotion: the installed validator checks the end state and the motion.
        self._certified = MotionMemo(motion_checker(self._si))
        validator = self._si.getMotionValidator()
        precheck = getattr(validator, "precheck", None) if self.lazy else None
        self._lazy = callable(precheck)
        self._visible = (LazyMotionMemo(precheck, self._certified) if self._lazy
                         else self._certified)
        self._margin = sampling_margin(self._si)
        self._fine = fine_check(self._si)

        pdef = self.getProblemDefinition()
        goal = pdef.getGoal()
        if goal is None or not goal.hasType(ob.GoalType.GOAL_SAMPLEABLE_REGION):
            ou.OMPL_ERROR(f"{self.getName()}: the goal must be a GoalSampleableRegion")
            return ob.PlannerStatus(ob.PlannerStatus.UNRECOGNIZED_GOAL_TYPE)

        pis = self.getPlannerInputStates()
        pis.restart()  # a second solve without clear() starts from the same states
        start_tree, goal_tree = _GuidedTree(self._dim), _GuidedTree(self._dim)
        while (s := pis.nextStart()) is not None:
            x = state_values(s, self._dim)
            if self._state_ok(x):
                start_tree.add(x, -1)
        if start_tree.n == 0:
            ou.OMPL_ERROR(f"{self.getName()}: no valid start state")
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)

        status = ob.PlannerStatus.TIMEOUT
        iterations, n_goals = 0, 0
        path: np.ndarray | None = None
        trees = (start_tree, goal_tree)
        try:
            while not ptc():
                # Goal states: block for the first, then keep pulling new ones while the
                # goal tree outgrows them (as OMPL's RRTConnect does).
                if goal_tree.n == 0 or (pis.haveMoreGoalStates() and n_goals < goal_tree.n // 2):
                    g = pis.nextGoal(ptc) if goal_tree.n == 0 else pis.nextGoal()
                    if g is not None:
                        x = state_values(g, self._dim)
                        n_goals += 1
                        if self._state_ok(x):
                            goal_tree.add(x, -1)
                            if self._alpha is None:
                                self._alpha = self._auto_alpha(start_tree.states[0], x)
                    if goal_tree.n == 0:
                        if not pis.haveMoreGoalStates() and n_goals > 0:
                            ou.OMPL_ERROR(f"{self.getName()}: no valid goal state")
                            status = ob.PlannerStatus.INVALID_GOAL
                            break
                        continue
                if self.max_iterations and iterations >= self.max_iterations:
                    self.counters["iteration limit"] = 1.0
                    break
                tree, other = trees[iterations % 2], trees[(iterations + 1) % 2]
                iterations += 1
                i_new = self._extend(tree, other)
                if i_new is None:
                    continue
                j = self._connect(other, tree.states[i_new], ptc)
                if j is None:
                    continue
                if self._search_calls is None:
                    self._search_calls = self._visible.calls
                pts, owners = self._raw_path(tree, tree.branch(i_new), other, other.branch(j),
                                             start_tree)
                path = self._finish(pts, owners, ptc)
                if path is not None:
                    break
        finally:
            self._record(iterations, n_goals, start_tree, goal_tree)

        if path is None:
            return ob.PlannerStatus(status)
        self.path = path
        pdef.addSolutionPath(make_path(self._si, self.path), False, 0.0, self.getName())
        search = self._search_calls if self._search_calls is not None else self._visible.calls
        full = self._certified.calls if self._lazy else 0
        self.counters.update(
            {
                "path states raw": float(len(self.raw_path)),
                "path states": float(len(self.path)),
                "path length raw": polyline_length(self.raw_path),
                "path length": polyline_length(self.path),
                "validity checks": float(self._n_valid),
                "motion checks": float(self._visible.calls + full),
                "collision checks": float(self._n_valid + self._visible.calls + full),
                "search motion checks": float(search),
                "shortcut motion checks": float(self._visible.calls - search),
                "certified motions": float(self._certified.calls),
                "lazy repairs": float(self._n_repairs),
                "pruned nodes": float(start_tree.pruned + goal_tree.pruned),
            }
        )
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)

    # -- the solution ---------------------------------------------------------------------
    def _raw_path(self, tree_a: _GuidedTree, branch_a: list[int], tree_b: _GuidedTree,
                  branch_b: list[int], start_tree: _GuidedTree):
        """The joined branches, start to goal, and who owns each of its edges.

        ``branch_a`` runs x_new → root of ``tree_a``, ``branch_b`` the meeting node → root of
        ``tree_b``; the meeting node and x_new are the same point, so it is kept once.
        ``owners[k]`` is (tree, child node) of the tree edge between points k and k+1.
        """
        pts = np.concatenate([tree_a.states[branch_a[::-1]], tree_b.states[branch_b[1:]]])
        owners = [(tree_a, c) for c in branch_a[::-1][1:]]
        owners += [(tree_b, c) for c in branch_b[:-1]]
        if tree_a is not start_tree:
            pts, owners = pts[::-1], owners[::-1]
        self.raw_path = pts
        return pts, owners

    def _finish(self, pts: np.ndarray, owners: list, ptc) -> np.ndarray | None:
        """The path to return, corner-cut, every motion fully checked (``si.checkMotion``).

        See :func:`~asdtrrt_ompl.planners.shortcut.certified_cut`.  A raw edge that fails
        its full check (lazy mode) means the tree was wrong there: that edge's subtree is
        pruned and None is returned, so the search goes on.
        """
        result = certified_cut(pts, self._visible, self._s0, ptc, rounds=self.shortcut_rounds,
                               margin=self._margin, fine=self._fine, simplify=self.simplify)
        self._n_repairs += result.repairs
        if result.failed_edge is not None:
            tree, child = owners[result.failed_edge]
            tree.prune(child)
        return result.path

    def _record(self, iterations: int, n_goals: int, start: _GuidedTree, goal: _GuidedTree) -> None:
        """Fill :attr:`counters` and the tree snapshots (called on every exit of the search)."""
        self.start_tree, self.goal_tree = start.snapshot(), goal.snapshot()
        steps = np.asarray(self.step_sizes, dtype=float)
        hist, _ = np.histogram(steps / self._s0, bins=STEP_HIST_EDGES)
        self.counters.update(
            {
                "iterations": float(iterations),
                "start tree size": float(start.n),
                "goal tree size": float(goal.n),
                "nodes": float(start.n + goal.n),
                "validity checks": float(self._n_valid),
                "motion checks": float(self._visible.calls),
                "collision checks": float(self._n_valid + self._visible.calls),
                "shrink retries": float(self._n_retry),
                "blocked extensions": float(self._n_blocked),
                "steps": float(len(steps)),
                "step mean": float(steps.mean()) if len(steps) else 0.0,
                "step min": float(steps.min()) if len(steps) else 0.0,
                "step max": float(steps.max()) if len(steps) else 0.0,
                "goal states": float(n_goals),
                "environment queries": float(self._n_env),
                "unguided nodes": float(self._n_unguided),
                "S0": float(self._s0),
                "alpha": float(self._alpha or 0.0),
            }
        )
        self.counters.update({f"step hist {i}": float(c) for i, c in enumerate(hist)})
        self.counters.setdefault("iteration limit", 0.0)

