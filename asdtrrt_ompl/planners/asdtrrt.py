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
     ``|F_rand + F_att|``.  eq (8) grows without bound as ``d -> 0``; uncapped, it points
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
   ``delta = exp(-N_obs / D_obs)`` (eq (11); ``N_obs`` from the environment within
   ``radius``) and ``rho = 1 - exp(-alpha |x - x_goal|)`` (eq (12)), ``x_goal`` being the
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
   ``x_new`` straight toward it (eq (7)'s direction only: repulsion would bend the steps away
   from a target that lies near an obstacle and stop them converging) with the adaptive
   step ``S(x)`` of eq (10), until it reaches ``x_new`` (solution) or a step is blocked.
   A blocked connect step is *not* shrunk and retried: a blocked connect is the normal
   outcome while the trees are apart, and retries there only added short nodes against
   walls (measured on ``problems/plane2d.yaml``: +40 % motion checks, longer paths).

Corner cutting (``cut_corners``, on by default).  It stops at the first solution, then cuts
the corners of the raw path with :func:`asdtrrt_ompl.planners.corner_cutting.cut_corners` (a
far visible node per kept node by bisection, then rounds of cuts at the corners; the
:mod:`~asdtrrt_ompl.planners.corner_cutting` module says how).  The same post-processing is
offered to any planner's path as :func:`asdtrrt_ompl.shorten`.

Guidance without configuration.  With no ``environment`` given (and ``auto_environment``
on), the validity checker's ``clearance()`` is probed at states derived from the space's
bounds (:mod:`~asdtrrt_ompl.planners.clearance`: the verdict does not depend on the seed);
where it is meaningful (finite, positive somewhere, not constant: OMPL's default returns 0)
it is the environment of eq (8) and eq (11) (a
:class:`~asdtrrt_ompl.planners.environment.ClearanceEnvironment` that spends at most
``clearance_share`` of the solve), else there is none (``environment_source`` says which).
An explicit ``environment`` always wins; ``auto_environment=False`` asks ``clearance()``
nothing for guidance.

Motion checks (:mod:`~asdtrrt_ompl.planners.motion_checks`): one service per solve, asked
by the search, the corner cutting and the final check.  Lazy (the default), the search and
the cutting ask its cheap check (the arm's pre-check; OMPL's discrete validator's own
samples) and the returned path's motions get its full check (the swept certificate; samples
four times as dense), each state and motion once per level.  ``clearance()`` certifies
motions only with a Lipschitz bound the user states (``clearance_lipschitz``): a workspace
distance is not 1-Lipschitz in joint radians, so without one it guides and never
certifies.  One solve's state is a
:class:`~asdtrrt_ompl.planners.asdtrrt_solve.SolveState`, passed through the search as
OMPL's RRTConnect passes its ``TreeGrowingInfo``.

Ablations (the paper's Fig 7 and Table 2), one switch each: ``apf=False`` uses
``F = F_rand`` (no attraction, no repulsion, no blocked-node marks); ``adaptive_step=False``
uses the fixed step ``S0`` everywhere (extension and connect; eqs (10)-(12) off);
``shrink_retry=False`` drops a blocked step at once (§3.1.2 off).  All three off is the
paper's D-RRT, a plain dual-tree RRT with greedy connect (the benchmark's ``DTRRT``).  All
variants share the corner cutting; ``cut_corners=False`` returns the raw path.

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

from asdtrrt_ompl.ompl_bridge.convert import make_path, set_state, state_values
from asdtrrt_ompl.planners.asdtrrt_params import DEFAULT_S0_FRACTION, PARAMS
from asdtrrt_ompl.planners.asdtrrt_solve import (
    STEP_HIST_EDGES,
    GuidedTree,
    SolveCounts,
    SolveState,
    cut_and_certify,
    joined_path,
    search_counters,
    solution_counters,
)
from asdtrrt_ompl.planners.base import PythonPlanner
from asdtrrt_ompl.planners.clearance import NOT_PROBED, ClearanceField, probe_clearance
from asdtrrt_ompl.planners.environment import (
    ENVIRONMENT_SOURCES,
    ClearanceEnvironment,
    choose_environment,
)
from asdtrrt_ompl.planners.environment import query as env_query
from asdtrrt_ompl.planners.motion_checks import motion_checks
from asdtrrt_ompl.planners.tree import TreeSnapshot

__all__ = ["ASDTRRT", "ENVIRONMENT_SOURCES", "PARAMS", "STEP_HIST_EDGES"]

class ASDTRRT(PythonPlanner):
    """AS-DTRRT (paper §3.1, eqs (7)-(12)) as an ``ompl.base.Planner`` on a RealVectorStateSpace.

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
        checks`` and ``shortcut motion checks`` (the cheap motion checks before and after
        the trees joined), ``cheap motion checks``, ``full motion checks``, ``check
        ratio`` (the checks over those verifying the returned path once costs), ``motion
        check kind`` (index in :data:`~asdtrrt_ompl.planners.motion_checks.KINDS`),
        ``unguided nodes`` (nodes whose APF-guided step was blocked, which now extend along
        ``F_rand``), ``clearance guidance`` (1: the environment was the checker's
        clearance, chosen automatically), ``clearance calls``, ``clearance seconds``,
        ``clearance guidance share`` (of the solve's time), ``clearance guidance skipped``
        (queries over the share), ``clearance cost ratio`` (per call, against
        ``isValid``), ``clearance certificate`` (1: motions were judged on it, with a
        stated ``clearance_lipschitz``; its ``refusals``, motions that hug an obstacle).
    environment_source : str or None
        The last solve's environment (:data:`ENVIRONMENT_SOURCES`): ``"given"``,
        ``"clearance"`` (chosen automatically), ``"clearance-rationed"`` (its share ran
        out) or ``"none"``.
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
        self._last_counts: SolveCounts | None = None  # the last solve's, with its alpha
        self.environment_source: str | None = None
        self._reset_results()

    # -- parameters -----------------------------------------------------------------------
    def _step_scales(self) -> tuple[float, float, float]:
        """S0, d0 and the N_obs radius with their 0 = default choices resolved."""
        s0 = self.step_size or DEFAULT_S0_FRACTION * self._space.getMaximumExtent()
        return s0, self.d0 or 0.5 * s0, self.radius or 2.0 * s0

    def _resolved_parameters(self) -> dict[str, float]:
        """S0, d0, the N_obs radius and (after a solve resolved it) alpha."""
        s0, d0, radius = self._step_scales()
        out = {"step_size": s0, "d0": d0, "radius": radius}
        if self._last_counts is not None and self._last_counts.alpha is not None:
            out["alpha"] = self._last_counts.alpha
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
    def _state_ok(self, run: SolveState, x: np.ndarray) -> bool:
        set_state(run.scratch, x)
        run.counts.valid += 1
        ok = bool(self._si.isValid(run.scratch))
        if ok:
            run.checks.add_valid_state(x)
        return ok

    def _environment(self, run: SolveState, tree: GuidedTree, i: int, repulsion: bool
                     ) -> tuple[np.ndarray | None, float]:
        """``(F_rep, N_obs)`` at node ``i`` of ``tree`` (what the settings need), from one
        environment query per node: the answer is kept with the node, which the search
        picks again and again."""
        count = self.adaptive_step
        if not (repulsion or count):
            return None, 0.0
        known = tree.env.get(i)
        if known is not None and (known[0] is not None or not repulsion):
            return known
        x = tree.states[i]
        run.counts.env_queries += 1
        if repulsion and count:
            f_rep, n_obs = env_query(run.env, x, self.phi_rep, run.d0, run.radius)
            answer = np.asarray(f_rep, dtype=float), float(n_obs)
        elif repulsion:
            answer = np.asarray(run.env.repulsion(x, self.phi_rep, run.d0), dtype=float), 0.0
        else:
            answer = None, float(run.env.obstacle_count(x, run.radius))
        tree.env[i] = answer
        return answer

    @staticmethod
    def _auto_alpha(run: SolveState, start: np.ndarray, goal: np.ndarray) -> float:
        """``alpha = ln(10) / D`` for the start-goal distance ``D`` (module docstring, 4)."""
        d = float(np.linalg.norm(goal - start))
        return math.log(10.0) / d if d > 0.0 else 1.0 / run.s0

    def _step_length(self, run: SolveState, n_obs: float, dist_target: float) -> float:
        """``S(x)`` of eq (10) with ``delta`` from eq (11) and ``rho`` from eq (12)."""
        if not self.adaptive_step:
            return run.s0
        delta = math.exp(-n_obs / self.d_obs)  # eq (11)
        rho = math.exp(-run.counts.alpha * dist_target)
        if self.rho_form == "printed":
            rho = 1.0 - rho  # eq (12) as printed
        return run.s0 * (1.0 + delta * rho)  # eq (10)

    def _try_step(self, run: SolveState, x_from: np.ndarray, direction: np.ndarray, step: float,
                  retry: bool):
        """Move ``step`` along unit ``direction``; shrink and retry when blocked (§3.1.2).

        Returns the new point and its step length, or ``None`` when every try is blocked.
        """
        floor = self.shrink_floor * run.s0
        while True:
            x_new = np.minimum(np.maximum(x_from + step * direction, run.low), run.high)
            if run.checks(x_from, x_new):
                d = x_new - x_from
                return x_new, math.sqrt(float(d @ d))
            step *= self.shrink
            if not retry or step < floor - 1e-12:
                run.counts.blocked += 1
                return None
            run.counts.retries += 1

    # -- the search -----------------------------------------------------------------------
    def _extend(self, run: SolveState, tree: GuidedTree, other: GuidedTree) -> int | None:
        """One guided extension of ``tree`` (steps 1-5 of the module docstring)."""
        rng = self.rng
        if self.goal_bias > 0 and rng.uniform01() < self.goal_bias:
            x_rand = other.states[other.roots[int(rng.uniformInt(0, len(other.roots) - 1))]]
        else:
            x_rand = self.uniform_state_values(run.low, run.high)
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
        f_rep, n_obs = self._environment(run, tree, i_near, guided)
        if guided:
            if dist_target > 1e-12:
                f = f + self.phi_att * to_target / dist_target  # F_att, eq (7)
            rep = math.sqrt(float(f_rep @ f_rep))
            if rep > 0.0:
                limit = self.rep_limit * math.sqrt(float(f @ f))
                f = f + (f_rep * (limit / rep) if rep > limit else f_rep)  # eq (8)
        norm = math.sqrt(float(f @ f))
        direction = f / norm if norm > 1e-12 else to_rand / dist_rand  # eq (9)
        step = min(self._step_length(run, n_obs, dist_target), dist_rand)
        moved = self._try_step(run, x_near, direction, step, retry=self.shrink_retry)
        if moved is None:
            if guided:
                tree.guided[i_near] = False
                run.counts.unguided += 1
            return None
        run.counts.steps.append(moved[1])
        return tree.add(moved[0], i_near)

    def _connect(self, run: SolveState, tree: GuidedTree, x_target: np.ndarray, ptc) -> int | None:
        """Greedy connect of ``tree`` toward ``x_target``; index of the node reaching it."""
        i = tree.nearest(x_target)
        while True:
            x = tree.states[i]
            to_target = x_target - x
            dist = math.sqrt(float(to_target @ to_target))
            if dist < 1e-12:
                return i
            _, n_obs = self._environment(run, tree, i, False)
            step = self._step_length(run, n_obs, dist)
            if step >= dist:
                if not run.checks(x, x_target):
                    run.counts.blocked += 1
                    return None
                run.counts.steps.append(dist)
                return tree.add(x_target, i)
            moved = self._try_step(run, x, to_target / dist, step, retry=False)
            if moved is None:
                return None
            run.counts.steps.append(moved[1])
            i = tree.add(moved[0], i)
            if ptc():
                return None

    def _begin(self) -> SolveState:
        """The state of a new solve (parameters resolved, environment chosen, motion
        checks wired)."""
        s0, d0, radius = self._step_scales()
        bounds = self._space.getBounds()
        lipschitz = self.clearance_lipschitz if self.clearance_checks else 0.0
        # The probe's states come from the space's bounds, so one problem gets one verdict
        # whatever the seed; without auto_environment no clearance() is asked for guidance,
        # and a stated Lipschitz bound is then taken on the user's word.
        wants_probe = self.auto_environment and (self.environment is None or lipschitz > 0)
        probe = probe_clearance(self._si, lipschitz) if wants_probe else NOT_PROBED
        field = ClearanceField(self._si)  # one memory of clearances per solve, shared
        checks = motion_checks(self._si, self.lazy, probe=probe, clearance_lipschitz=lipschitz,
                               field=field)
        counts = SolveCounts(alpha=self.alpha if self.alpha > 0 else None)
        env, source = choose_environment(self._si, self.environment, probe, field,
                                         share=self.clearance_share,
                                         work=lambda: counts.valid + checks.work)
        run = SolveState(
            dim=self._space.getDimension(),
            low=np.array(bounds.low, dtype=float), high=np.array(bounds.high, dtype=float),
            s0=s0, d0=d0, radius=radius, env=env, env_source=source,
            scratch=self._si.allocState(),
            checks=checks, counts=counts,
            clearances=field,
        )
        if lipschitz > 0 and probe.lipschitz_refuted:
            ou.OMPL_WARN(f"{self.getName()}: clearance_lipschitz={lipschitz:g} is refuted by "
                         f"the validity checker ({probe.reason}); motions are not certified "
                         "by clearance()")
        self._last_counts = run.counts
        self.step_sizes = run.counts.steps
        self.environment_source = source
        return run

    def _solve(self, ptc) -> ob.PlannerStatus:
        self._reset_results()
        run = self._begin()
        pdef = self.getProblemDefinition()
        goal = pdef.getGoal()
        if goal is None or not goal.hasType(ob.GoalType.GOAL_SAMPLEABLE_REGION):
            ou.OMPL_ERROR(f"{self.getName()}: the goal must be a GoalSampleableRegion")
            return ob.PlannerStatus(ob.PlannerStatus.UNRECOGNIZED_GOAL_TYPE)
        pis = self.getPlannerInputStates()
        pis.restart()  # a second solve without clear() starts from the same states
        start_tree, goal_tree = GuidedTree(run.dim), GuidedTree(run.dim)
        while (s := pis.nextStart()) is not None:
            x = state_values(s, run.dim)
            if self._state_ok(run, x):
                start_tree.add(x, -1)
        if start_tree.n == 0:
            ou.OMPL_ERROR(f"{self.getName()}: no valid start state")
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        status, path = ob.PlannerStatus.TIMEOUT, None
        try:
            status, path = self._search(run, pis, start_tree, goal_tree, ptc)
        finally:
            self._record(run, start_tree, goal_tree, path)
        if path is None:
            return ob.PlannerStatus(status)
        self.path = path
        pdef.addSolutionPath(make_path(self._si, path), False, 0.0, self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)

    def _search(self, run: SolveState, pis, start_tree: GuidedTree, goal_tree: GuidedTree, ptc):
        """Grow, connect, cut corners and certify until a path is returned; (status, path)."""
        counts = run.counts
        trees = (start_tree, goal_tree)
        while not ptc():
            # Goal states: block for the first, then keep pulling new ones while the goal
            # tree outgrows them (as OMPL's RRTConnect does).
            if goal_tree.n == 0 or (pis.haveMoreGoalStates() and counts.goals < goal_tree.n // 2):
                self._pull_goal(run, pis, start_tree, goal_tree, ptc)
                if goal_tree.n == 0:
                    if not pis.haveMoreGoalStates() and counts.goals > 0:
                        ou.OMPL_ERROR(f"{self.getName()}: no valid goal state")
                        return ob.PlannerStatus.INVALID_GOAL, None
                    continue
            if self.max_iterations and counts.iterations >= self.max_iterations:
                counts.iteration_limit = True
                break
            tree, other = trees[counts.iterations % 2], trees[(counts.iterations + 1) % 2]
            counts.iterations += 1
            i_new = self._extend(run, tree, other)
            if i_new is None:
                continue
            j = self._connect(run, other, tree.states[i_new], ptc)
            if j is None:
                continue
            if counts.search_checks is None:
                counts.search_checks = run.checks.cheap_calls
            pts, owners = joined_path(tree, tree.branch(i_new), other, other.branch(j),
                                      start_tree)
            self.raw_path = pts
            path = cut_and_certify(run, pts, owners, ptc, rounds=self.shortcut_rounds,
                                   cut=self.cut_corners)
            if path is not None:
                return ob.PlannerStatus.EXACT_SOLUTION, path
        return ob.PlannerStatus.TIMEOUT, None

    def _pull_goal(self, run: SolveState, pis, start_tree: GuidedTree, goal_tree: GuidedTree,
                   ptc) -> None:
        """Add the next goal state to the goal tree if it is valid (blocking for the first);
        the first valid one resolves ``alpha = 0`` (module docstring, step 4)."""
        g = pis.nextGoal(ptc) if goal_tree.n == 0 else pis.nextGoal()
        if g is None:
            return
        x = state_values(g, run.dim)
        run.counts.goals += 1
        if self._state_ok(run, x):
            goal_tree.add(x, -1)
            if run.counts.alpha is None:
                run.counts.alpha = self._auto_alpha(run, start_tree.states[0], x)

    def _record(self, run: SolveState, start: GuidedTree, goal: GuidedTree,
                path: np.ndarray | None) -> None:
        """Fill :attr:`counters` and the tree snapshots (on every exit of the search)."""
        self.start_tree, self.goal_tree = start.snapshot(), goal.snapshot()
        if isinstance(run.env, ClearanceEnvironment) and run.env.skipped:
            self.environment_source = "clearance-rationed"
        if run.counts.iteration_limit:
            self.counters["iteration limit"] = 1.0
        self.counters.update(search_counters(run, start, goal, path is not None))
        self.counters.setdefault("iteration limit", 0.0)
        if path is not None:
            self.counters.update(solution_counters(run, start, goal, self.raw_path, path))
