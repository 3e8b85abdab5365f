"""AS-DTRRT: the APF-guided, adaptive-step dual-tree RRT of the paper's §3.1, as an OMPL planner.

One solve grows two trees, one from the start states and one from the goal states, and the
trees take turns, as in OMPL's RRTConnect.  One iteration:

1. **Sample** ``x_rand`` uniformly in the bounds (with probability ``goal_bias`` one of the
   other tree's roots); ``x_near`` is the tree's node nearest it.
2. **Direction**, eq (9): ``F = F_rand + F_att + F_rep``: the unit step toward ``x_rand``,
   eq (7)'s attraction toward the other tree (constant magnitude ``phi_att``) and eq (8)'s
   repulsion within ``d0`` of obstacles, capped at ``rep_limit`` times the other two.  A
   node whose guided step was blocked extends along ``F_rand`` alone from then on.
3. **Step length**, eqs (10)-(12): ``S = S0 (1 + delta rho)`` with ``delta`` from the
   obstacles near ``x_near`` (eq (11)) and ``rho`` from its distance to the attraction
   target (eq (12), as printed by default: ``rho_form``).  ``alpha = 0`` scales eq (12) to
   the query (``ln(10) / D``, ``D`` the start-goal distance).
4. **Extend**: ``x_new = x_near + S F/|F|`` if the motion passes the motion check; a
   blocked step is shrunk and retried down to ``shrink_floor * S0`` (§3.1.2).
5. **Connect**: the other tree steps greedily toward ``x_new`` (eq (7)'s direction, the
   adaptive step) until it reaches it, joining the trees, or is blocked.
6. **Cut**: the joined path is cut (:mod:`~asdtrrt_ompl.planners.cuts`; ``cut_corners``)
   and every returned motion passes the full check.  A raw edge that fails it prunes the
   tree there and the search goes on.

Obstacle information (eq (8) and eq (11)) is an ``environment``, or the validity checker's
``clearance()`` where a probe finds it meaningful, rationed to ``clearance_share`` of the
solve's work (:mod:`~asdtrrt_ompl.planners.environment`).  Motions go through one
motion-check service per solve (:mod:`~asdtrrt_ompl.planners.motion_checks`): lazy by
default, cheap checks while searching and cutting, the full check for the returned path.
One solve's scratch state is one :class:`~asdtrrt_ompl.planners.asdtrrt_solve.Solve`,
passed through the search as RRTConnect passes its ``TreeGrowingInfo``; what it leaves is
one :class:`~asdtrrt_ompl.planners.asdtrrt_solve.SolveRecord` (:attr:`ASDTRRT.last_solve`).

Ablations (the paper's Fig 7 and Table 2), one switch each: ``apf``, ``adaptive_step``,
``shrink_retry``; all three off is the paper's D-RRT.  The status is ``EXACT_SOLUTION``
with the path added to the problem definition, or ``TIMEOUT`` (``ptc`` or
``max_iterations``), never an approximate path; an exception becomes ``CRASH``.  Why the
algorithm is as it is (each deviation from the paper's letter, and what was measured):
``docs/asdtrrt-design-notes.md``.
"""

from __future__ import annotations

import math

import numpy as np
import ompl.base as ob
import ompl.util as ou

from asdtrrt_ompl.ompl_bridge.convert import make_path, set_state, state_values
from asdtrrt_ompl.planners.asdtrrt_counters import STEP_HIST_EDGES, solve_counters
from asdtrrt_ompl.planners.asdtrrt_params import DEFAULT_S0_FRACTION, PARAMS
from asdtrrt_ompl.planners.asdtrrt_solve import (
    GuidedTree,
    Solve,
    SolveRecord,
    begin_solve,
    cut_or_prune,
    joined_path,
)
from asdtrrt_ompl.planners.base import PythonPlanner
from asdtrrt_ompl.planners.environment import query as env_query

__all__ = ["ASDTRRT", "PARAMS", "STEP_HIST_EDGES"]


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
        After a solve: what it counted
        (:mod:`~asdtrrt_ompl.planners.asdtrrt_counters` lists them).
    last_solve : SolveRecord
        What the last solve left: its environment's source, ``alpha``, step lengths, trees
        (also after a TIMEOUT) and paths before and after the cuts.
    """

    PARAMS = PARAMS
    DEFAULT_NAME = "ASDTRRT"

    def __init__(self, si: ob.SpaceInformation, *, seed: int | None = None,
                 name: str | None = None, **params):
        super().__init__(si, seed=seed, name=name, **params)
        self.last_solve = SolveRecord()

    # -- parameters -----------------------------------------------------------------------
    def _step_scales(self) -> tuple[float, float, float]:
        """S0, d0 and the N_obs radius with their 0 = default choices resolved."""
        s0 = self.step_size or DEFAULT_S0_FRACTION * self._space.getMaximumExtent()
        return s0, self.d0 or 0.5 * s0, self.radius or 2.0 * s0

    def _resolved_parameters(self) -> dict[str, float]:
        """S0, d0, the N_obs radius and (after a solve resolved it) alpha."""
        s0, d0, radius = self._step_scales()
        out = {"step_size": s0, "d0": d0, "radius": radius}
        if self.last_solve.alpha is not None:
            out["alpha"] = self.last_solve.alpha
        return out

    def _clear(self) -> None:
        """Drop the last solve's trees, paths and steps (its alpha and source stay)."""
        self.last_solve = SolveRecord(self.last_solve.environment_source, self.last_solve.alpha)

    # -- the solve ------------------------------------------------------------------------
    def _solve(self, ptc) -> ob.PlannerStatus:
        solve = begin_solve(self._si, self, *self._step_scales())
        pis = self.getPlannerInputStates()
        pis.restart()  # a second solve without clear() starts from the same states
        start_tree, goal_tree = GuidedTree(solve.dim), GuidedTree(solve.dim)
        status, path = ob.PlannerStatus.INVALID_START, None
        try:
            while (s := pis.nextStart()) is not None:
                x = state_values(s, solve.dim)
                if self._state_ok(solve, x):
                    start_tree.add(x, -1)
            if start_tree.n == 0:
                ou.OMPL_ERROR(f"{self.getName()}: no valid start state")
                return ob.PlannerStatus(status)
            status, path = self._search(solve, pis, start_tree, goal_tree, ptc)
        finally:
            self._record(solve, start_tree, goal_tree, path)
        if path is None:
            return ob.PlannerStatus(status)
        self.getProblemDefinition().addSolutionPath(make_path(self._si, path), False, 0.0,
                                                    self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)

    def _search(self, solve: Solve, pis, start_tree: GuidedTree, goal_tree: GuidedTree, ptc):
        """Extend, connect and cut until a path is returned: (status, path or None)."""
        trees = (start_tree, goal_tree)
        while not ptc():
            # Goal states: block for the first, then keep pulling new ones while the goal
            # tree outgrows them (as OMPL's RRTConnect does).
            if goal_tree.n == 0 or (pis.haveMoreGoalStates() and solve.goals < goal_tree.n // 2):
                self._pull_goal(solve, pis, start_tree, goal_tree, ptc)
                if goal_tree.n == 0:
                    if not pis.haveMoreGoalStates() and solve.goals > 0:
                        ou.OMPL_ERROR(f"{self.getName()}: no valid goal state")
                        return ob.PlannerStatus.INVALID_GOAL, None
                    continue
            if self.max_iterations and solve.iterations >= self.max_iterations:
                solve.iteration_limit = True
                break
            tree, other = trees[solve.iterations % 2], trees[(solve.iterations + 1) % 2]
            solve.iterations += 1
            i_new = self._extend(solve, tree, other)  # steps 1-4
            if i_new is None:
                continue
            j = self._connect(solve, other, tree.states[i_new], ptc)  # step 5
            if j is None:
                continue
            if solve.search_checks is None:
                solve.search_checks = solve.checks.cheap_calls
            pts, owners = joined_path(tree, tree.branch(i_new), other, other.branch(j),
                                      start_tree)
            solve.raw_path = pts  # step 6
            path = cut_or_prune(solve, pts, owners, ptc, rounds=self.cut_rounds,
                                cut=self.cut_corners)
            if path is not None:
                return ob.PlannerStatus.EXACT_SOLUTION, path
        return ob.PlannerStatus.TIMEOUT, None

    def _extend(self, solve: Solve, tree: GuidedTree, other: GuidedTree) -> int | None:
        """One guided extension of ``tree`` (steps 1-4 of the module docstring)."""
        rng = self.rng
        if self.goal_bias > 0 and rng.uniform01() < self.goal_bias:
            x_rand = other.states[other.roots[int(rng.uniformInt(0, len(other.roots) - 1))]]
        else:
            x_rand = self.uniform_state_values(solve.low, solve.high)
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
        f_rep, n_obs = self._environment(solve, tree, i_near, guided)
        if guided:
            if dist_target > 1e-12:
                f = f + self.phi_att * to_target / dist_target  # F_att, eq (7)
            rep = math.sqrt(float(f_rep @ f_rep))
            if rep > 0.0:
                limit = self.rep_limit * math.sqrt(float(f @ f))
                f = f + (f_rep * (limit / rep) if rep > limit else f_rep)  # eq (8)
        norm = math.sqrt(float(f @ f))
        direction = f / norm if norm > 1e-12 else to_rand / dist_rand  # eq (9)
        step = min(self._step_length(solve, n_obs, dist_target), dist_rand)
        moved = self._try_step(solve, x_near, direction, step, retry=self.shrink_retry)
        if moved is None:
            if guided:
                tree.guided[i_near] = False
                solve.unguided += 1
            return None
        solve.steps.append(moved[1])
        return tree.add(moved[0], i_near)

    def _connect(self, solve: Solve, tree: GuidedTree, x_target: np.ndarray, ptc) -> int | None:
        """Greedy connect of ``tree`` toward ``x_target`` (step 5); index of the node
        reaching it."""
        i = tree.nearest(x_target)
        while True:
            x = tree.states[i]
            to_target = x_target - x
            dist = math.sqrt(float(to_target @ to_target))
            if dist < 1e-12:
                return i
            _, n_obs = self._environment(solve, tree, i, False)
            step = self._step_length(solve, n_obs, dist)
            if step >= dist:
                if not solve.checks(x, x_target):
                    solve.blocked += 1
                    return None
                solve.steps.append(dist)
                return tree.add(x_target, i)
            moved = self._try_step(solve, x, to_target / dist, step, retry=False)
            if moved is None:
                return None
            solve.steps.append(moved[1])
            i = tree.add(moved[0], i)
            if ptc():
                return None

    def _pull_goal(self, solve: Solve, pis, start_tree: GuidedTree, goal_tree: GuidedTree,
                   ptc) -> None:
        """Add the next goal state to the goal tree if it is valid (blocking for the first);
        the first valid one resolves ``alpha = 0`` (eq (12))."""
        g = pis.nextGoal(ptc) if goal_tree.n == 0 else pis.nextGoal()
        if g is None:
            return
        x = state_values(g, solve.dim)
        solve.goals += 1
        if self._state_ok(solve, x):
            goal_tree.add(x, -1)
            if solve.alpha is None:
                d = float(np.linalg.norm(x - start_tree.states[0]))
                solve.alpha = math.log(10.0) / d if d > 0.0 else 1.0 / solve.s0

    # -- the steps' geometry -------------------------------------------------------------
    def _state_ok(self, solve: Solve, x: np.ndarray) -> bool:
        set_state(solve.scratch, x)
        solve.valid += 1
        ok = bool(self._si.isValid(solve.scratch))
        if ok:
            solve.checks.add_valid_state(x)
        return ok

    def _environment(self, solve: Solve, tree: GuidedTree, i: int, repulsion: bool
                     ) -> tuple[np.ndarray | None, float]:
        """``(F_rep, N_obs)`` at node ``i`` of ``tree``, eq (8) and eq (11), as far as the
        settings need them (``F_rep`` only with ``repulsion``, ``N_obs`` only with the
        adaptive step): one environment query per node, kept with the node, which the
        search picks again and again."""
        count = self.adaptive_step
        if not (repulsion or count):
            return None, 0.0
        if i in tree.n_obs and (i in tree.f_rep or not repulsion):
            return tree.f_rep.get(i), tree.n_obs[i]
        x, env = tree.states[i], solve.env
        solve.env_queries += 1
        f_rep, n_obs = None, 0.0
        if repulsion and count:
            f_rep, n_obs = env_query(env, x, self.phi_rep, solve.d0, solve.radius)
        elif repulsion:
            f_rep = env.repulsion(x, self.phi_rep, solve.d0)
        else:
            n_obs = env.obstacle_count(x, solve.radius)
        tree.n_obs[i] = n_obs = float(n_obs)
        if f_rep is not None:
            tree.f_rep[i] = f_rep = np.asarray(f_rep, dtype=float)
        return f_rep, n_obs

    def _step_length(self, solve: Solve, n_obs: float, dist_target: float) -> float:
        """``S(x)`` of eq (10) with ``delta`` from eq (11) and ``rho`` from eq (12)."""
        if not self.adaptive_step:
            return solve.s0
        delta = math.exp(-n_obs / self.d_obs)  # eq (11)
        rho = math.exp(-solve.alpha * dist_target)
        if self.rho_form == "printed":
            rho = 1.0 - rho  # eq (12) as printed
        return solve.s0 * (1.0 + delta * rho)  # eq (10)

    def _try_step(self, solve: Solve, x_from: np.ndarray, direction: np.ndarray, step: float,
                  retry: bool):
        """Move ``step`` along unit ``direction``; shrink and retry when blocked (§3.1.2).

        Returns the new point and its step length, or ``None`` when every try is blocked.
        """
        floor = self.shrink_floor * solve.s0
        while True:
            x_new = np.minimum(np.maximum(x_from + step * direction, solve.low), solve.high)
            if solve.checks(x_from, x_new):
                d = x_new - x_from
                return x_new, math.sqrt(float(d @ d))
            step *= self.shrink
            if not retry or step < floor - 1e-12:
                solve.blocked += 1
                return None
            solve.retries += 1

    def _record(self, solve: Solve, start: GuidedTree, goal: GuidedTree,
                path: np.ndarray | None) -> None:
        """Keep the solve's :class:`SolveRecord` and, once it searched, its counters."""
        searched = start.n > 0
        self.last_solve = SolveRecord(
            environment_source="clearance-rationed" if solve.rationed else solve.env_source,
            alpha=solve.alpha, step_sizes=solve.steps,
            start_tree=start.snapshot() if searched else None,
            goal_tree=goal.snapshot() if searched else None,
            raw_path=solve.raw_path, path=path)
        if searched:
            self.counters.update(solve_counters(solve, start, goal, solve.raw_path, path))
