"""BiTRRT: the bidirectional transition-based RRT as a Python ``ompl.base.Planner``.

The ompl 2.0.1 wheel does not bind OMPL's own ``BiTRRT`` (see ``docs/ompl-2.0.1-notes.md``), so this
module provides one with OMPL's parameter names, meanings and defaults.  The registry
(:mod:`asdtrrt_ompl.planners.registry`) hands out ``ompl.geometric.BiTRRT`` instead as soon
as a wheel binds it.

The algorithm
-------------
T-RRT (Jaillet, Cortés, Siméon, IEEE T-RO 2010) grows an RRT over a configuration-space
cost map and filters every new node through a *transition test* borrowed from stochastic
optimisation: moves that do not climb are always taken, a climb is taken only while the
search "temperature" tolerates it, and the temperature adapts itself — it falls after an
accepted climb and rises after a refusal, so the tree follows valleys and crosses the cost
map at its saddle points.  Devaurs, Siméon and Cortés ("Enhancing the transition-based RRT to
deal with complex cost spaces", ICRA 2013) simplified that temperature adaptation and grew
two such trees, one from the start and one from the goal, joined by a connect step.  This
planner follows that bidirectional version:

1. Sample a state uniformly (from the planner's own RNG) and extend the current tree toward
   it by at most ``range``.
2. Keep the new node only if, in this order, (a) the motion is valid, (b) the transition
   test accepts the objective's motion cost of the step, and (c) the *minimum expansion
   control* accepts it: a step longer than ``frontier_threshold`` explores (a frontier
   node, always welcome); a shorter one only refines known space (a non-frontier node) and
   is refused while non-frontier nodes already make up more than ``frontier_node_ratio`` of
   the frontier ones.
3. If a node was added and the other tree has a node within the *connection range*
   (ten longest valid segments), grow the other tree toward the new node step by step, each
   step passing the same three tests; reaching it joins the trees and ends the search.
4. Swap the roles of the trees and repeat until the termination condition fires.

The transition test on a motion cost ``c`` at temperature ``T`` (the order is OMPL's):

* refuse if ``c`` is not better than ``cost_threshold``;
* accept if ``c`` is below 1e-4 (no climb);
* accept if ``exp(-c / T) > 1/2`` and then cool down, ``T <- T / exp(c / (0.1 R))`` where
  ``R`` is the spread between the best and worst state costs in the trees (skipped while
  ``R`` is near zero);
* otherwise refuse and warm up, ``T <- T * exp(temp_change_factor)``.

Acceptance is the deterministic "transition probability above one half" rule that OMPL's
BiTRRT applies (read from its source for the order of the tests), not the random draw of
the 2010 T-RRT, so a solve of this planner and one of the stock one judge a motion alike; their
random streams and nearest-neighbour structures differ, so their trees do not.  As in
OMPL, the tested cost is the objective's *motion* cost from the tree node to the new state
in both trees: with mechanical work that is the climb, with a cost integral it is the
integral over the step.

Without an optimisation objective the planner minimises mechanical work, as OMPL does; the
state cost is then constant, the motion cost is (almost) zero and every transition passes:
BiTRRT becomes a bidirectional RRT with expansion control and a connection range.
"""

from __future__ import annotations

import enum
import math

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou

from asdtrrt_ompl.ompl_bridge.convert import set_state, state_values
from asdtrrt_ompl.planners.base import PythonPlanner
from asdtrrt_ompl.planners.params import declare, numeric
from asdtrrt_ompl.planners.tree import Tree

# OMPL's SelfConfig sets a range of 0.2 x the space's maximum extent and BiTRRT scales it by
# magic::COST_MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION (0.175): 0.035 x extent in all.
RANGE_EXTENT_FRACTION = 0.035
FRONTIER_EXTENT_FRACTION = 0.01
# The trees are joined only when they are this many longest valid segments apart.
CONNECTION_RANGE_SEGMENTS = 10.0
# A motion cost below this counts as "no climb" and always passes the transition test.
NEAR_ZERO_COST = 1e-4
# The cool-down after an accepted climb is measured in tenths of the trees' cost spread.
COST_SPREAD_FRACTION = 0.1
# OMPL's MechanicalWorkOptimizationObjective weighs path length by this by default, so that
# among flat paths the shorter one still costs less.
MECHANICAL_WORK_PATH_LENGTH_WEIGHT = 1e-5

#: OMPL's BiTRRT parameters, names, meanings and defaults (0 for range and
#: frontier_threshold means "derive from the space at setup", as in OMPL).
PARAMS = declare(
    numeric("range", 0.0, "Longest step added to a tree; 0 = 0.035 x the space's maximum "
            "extent."),
    numeric("temp_change_factor", 0.1, "After a refused transition the temperature is "
            "multiplied by exp(factor)."),
    numeric("init_temperature", 100.0, "Temperature at the start of a search (high: explore "
            "freely at first).", low_open=True),
    numeric("frontier_threshold", 0.0, "A step longer than this makes a frontier node; 0 = "
            "0.01 x the space's maximum extent."),
    numeric("frontier_node_ratio", 0.1, "Largest tolerated ratio of non-frontier to frontier "
            "nodes (0.1: one in ten)."),
    numeric("cost_threshold", math.inf, "Motions whose cost is not better than this are never "
            "added.", low=None, allow_inf=True),
)
#: The defaults by name (OMPL's values).
PARAM_DEFAULTS = PARAMS.defaults()


class MechanicalWorkObjective(ob.OptimizationObjective):
    """Mechanical work along a path: the sum of its cost climbs, plus a little of its length.

    The motion cost from ``s1`` to ``s2`` is ``max(0, c(s2) - c(s1)) + w * d(s1, s2)``, the
    criterion of Jaillet et al. (2010) under which T-RRT is analysed, and what OMPL's
    ``MechanicalWorkOptimizationObjective`` computes.  The Python wheel does not bind that
    class, so this is the stand-in.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        The space.
    state_cost : callable, optional
        ``state_cost(state) -> float``.  Default: the constant 1, OMPL's default state cost,
        under which every motion is flat.
    path_length_weight : float
        ``w`` above (OMPL's default 1e-5).

    Notes
    -----
    Subclassing ``ompl.base.OptimizationObjective`` from Python works: C++ code such as
    ``PathGeometric.cost`` calls the Python ``motionCost``.  Subclassing
    ``StateCostIntegralObjective`` does not (its overrides are ignored by C++), which is why
    this class derives from the base class and defines both costs itself.
    """

    def __init__(self, si: ob.SpaceInformation, state_cost=None,
                 path_length_weight: float = MECHANICAL_WORK_PATH_LENGTH_WEIGHT):
        super().__init__(si)
        self._si_ref = si
        self._state_cost = state_cost
        self.path_length_weight = float(path_length_weight)

    def stateCost(self, s):  # noqa: N802 - OMPL's name
        return ob.Cost(1.0 if self._state_cost is None else float(self._state_cost(s)))

    def motionCost(self, s1, s2):  # noqa: N802 - OMPL's name
        climb = max(0.0, self.stateCost(s2).value() - self.stateCost(s1).value())
        return ob.Cost(climb + self.path_length_weight * self._si_ref.distance(s1, s2))


def mechanical_work_objective(si: ob.SpaceInformation) -> ob.OptimizationObjective:
    """OMPL's mechanical-work objective if bound, else :class:`MechanicalWorkObjective`."""
    stock = getattr(ob, "MechanicalWorkOptimizationObjective", None)
    return stock(si) if stock is not None else MechanicalWorkObjective(si)


class _Grow(enum.Enum):
    """Outcome of one extension step."""

    FAILED = 0
    ADVANCED = 1  # a node was added, short of the target
    REACHED = 2  # a node was added at the target


class _StateTree(Tree):
    """A :class:`~asdtrrt_ompl.planners.tree.Tree` that also owns each node's OMPL state (the
    objective's costs are computed on states)."""

    def __init__(self, dim: int, is_start: bool):
        super().__init__(dim)
        self.is_start = is_start
        self.ompl_states: list = []

    def add_state(self, state, values: np.ndarray, parent: int) -> int:
        self.ompl_states.append(state)
        return self.add(values, parent)


class BiTRRT(PythonPlanner):
    """Bidirectional transition-based RRT (Devaurs, Siméon, Cortés, ICRA 2013).

    See the module docstring for the algorithm.  Parameters are OMPL's, by name, meaning and
    default; like OMPL, :meth:`setup` replaces a zero ``range`` or ``frontier_threshold`` by
    the value derived from the space, so reading them after setup gives the values used.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        Over a bounded ``RealVectorStateSpace`` (any dimension).  Validity goes through
        ``si.isValid`` and ``si.checkMotion``, so a custom motion validator is honoured.
    seed : int, optional
        Seed of the planner's own RNG; default drawn from OMPL's global RNG.
    name : str
        The planner's name as OMPL and the benchmark database show it ("BiTRRT").
    {parameters}

    Attributes
    ----------
    counters : dict
        After a solve: ``iterations``, ``start tree size``, ``goal tree size``, ``nodes``,
        ``collision checks`` (``isValid`` and ``checkMotion`` calls), ``transition tests``,
        ``transition test failures``, ``temperature`` (final), ``frontier nodes``,
        ``nonfrontier nodes``, ``connect attempts``.  They accumulate until :meth:`clear`.
    """

    PARAMS = PARAMS
    DEFAULT_NAME = "BiTRRT"

    def __init__(self, si: ob.SpaceInformation, *, seed: int | None = None,
                 name: str | None = None, **params):
        super().__init__(si, seed=seed, name=name, **params)
        self._dim = self._space.getDimension()
        self.connection_range = 0.0  # set in setup, from the space's resolution
        self._reset_search()

    # -- PythonPlanner hooks --------------------------------------------------------------
    def _setup(self) -> None:
        extent = self._si.getMaximumExtent()
        eps = np.finfo(float).eps
        if self.range < eps:
            self.range = RANGE_EXTENT_FRACTION * extent
            ou.OMPL_DEBUG(f"{self.getName()}: range set to {self.range:g}")
        if self.frontier_threshold < eps:
            self.frontier_threshold = FRONTIER_EXTENT_FRACTION * extent
            ou.OMPL_DEBUG(f"{self.getName()}: frontier threshold set to "
                          f"{self.frontier_threshold:g}")
        self.connection_range = (CONNECTION_RANGE_SEGMENTS
                                 * self._space.getLongestValidSegmentLength())
        self._reset_search()

    def _clear(self) -> None:
        self._reset_search()

    def _reset_search(self) -> None:
        self._start = _StateTree(self._dim, is_start=True)
        self._goal = _StateTree(self._dim, is_start=False)
        self._start_costs: list[float] = []
        self.temperature = self.init_temperature
        # Both counts start at 1, as in OMPL, so the ratio is defined from the first node.
        self._frontier = 1
        self._nonfrontier = 1
        self._best_cost = self._worst_cost = None
        self._iterations = 0
        self._checks = 0
        self._tests = 0
        self._test_failures = 0
        self._connects = 0
        self._opt = None

    def _publish_counters(self) -> None:
        self.counters.update({
            "iterations": float(self._iterations),
            "start tree size": float(len(self._start)),
            "goal tree size": float(len(self._goal)),
            "nodes": float(len(self._start) + len(self._goal)),
            "collision checks": float(self._checks),
            "transition tests": float(self._tests),
            "transition test failures": float(self._test_failures),
            "temperature": float(self.temperature),
            "frontier nodes": float(self._frontier - 1),
            "nonfrontier nodes": float(self._nonfrontier - 1),
            "connect attempts": float(self._connects),
        })

    # -- the search -----------------------------------------------------------------------
    def _solve(self, ptc) -> ob.PlannerStatus:
        try:
            return self._search(ptc)
        finally:
            self._publish_counters()

    def _search(self, ptc) -> ob.PlannerStatus:
        pdef = self.getProblemDefinition()
        goal = pdef.getGoal()
        if not isinstance(goal, ob.GoalSampleableRegion):
            ou.OMPL_ERROR(f"{self.getName()}: the goal is not a GoalSampleableRegion")
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
        self._opt = (pdef.getOptimizationObjective() if pdef.hasOptimizationObjective()
                     else mechanical_work_objective(self._si))
        self._threshold = ob.Cost(self.cost_threshold)
        self._scratch = self._si.allocState()

        pis = self.getPlannerInputStates()
        while (state := pis.nextStart()) is not None:
            self._add_root(self._start, state)
        if len(self._start) == 0:
            ou.OMPL_ERROR(f"{self.getName()}: no valid start state")
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        if len(self._goal) == 0 and (state := pis.nextGoal(ptc)) is not None:
            self._add_root(self._goal, state)
        if len(self._goal) == 0:
            ou.OMPL_ERROR(f"{self.getName()}: no valid goal state")
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)

        low = np.asarray(self._space.getBounds().low, dtype=float)
        high = np.asarray(self._space.getBounds().high, dtype=float)
        tree, other = self._start, self._goal
        while not ptc():
            self._iterations += 1
            # Keep feeding goal samples while they are few compared with the goal tree.
            if pis.getSampledGoalsCount() < len(self._goal) / 2:
                if (state := pis.nextGoal()) is not None:
                    self._add_root(self._goal, state)
            target = self.uniform_state_values(low, high)
            outcome, new = self._extend(tree, tree.nearest(target), target)
            if outcome is not _Grow.FAILED:
                joint = self._connect(other, tree, new, ptc)
                if joint is not None:
                    self._add_solution(pdef, *joint)
                    return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)
            tree, other = other, tree
        ou.OMPL_INFORM(f"{self.getName()}: no solution; {len(self._start)} start + "
                       f"{len(self._goal)} goal states")
        return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)

    def _add_root(self, tree: _StateTree, state) -> None:
        own = self._si.allocState()
        self._si.copyState(own, state)
        first = len(self._start) == 0 and len(self._goal) == 0
        self._add_node(tree, own, state_values(own, self._dim), -1, reset_costs=first)

    def _add_node(self, tree: _StateTree, state, values: np.ndarray, parent: int,
                  reset_costs: bool = False) -> int:
        cost = self._opt.stateCost(state)
        if reset_costs or self._best_cost is None:
            self._best_cost = self._worst_cost = cost
        else:
            if self._opt.isCostBetterThan(cost, self._best_cost):
                self._best_cost = cost
            if self._opt.isCostBetterThan(self._worst_cost, cost):
                self._worst_cost = cost
        return tree.add_state(state, values, parent)

    def _extend(self, tree: _StateTree, near: int, target: np.ndarray) -> tuple[_Grow, int]:
        """Grow ``tree`` from node ``near`` toward ``target`` by at most ``range``."""
        origin = tree.states[near]
        step = target - origin
        dist = float(np.sqrt(step @ step))
        reached = dist <= self.range
        values = target.copy() if reached else origin + step * (self.range / dist)
        if not reached:
            dist = self.range
        # Candidates go into one scratch state; only an accepted one gets its own copy.
        candidate = self._scratch
        set_state(candidate, values)
        near_state = tree.ompl_states[near]
        if not self._motion_valid(tree, near_state, candidate):
            return _Grow.FAILED, -1
        if not self._transition_test(self._opt.motionCost(near_state, candidate)):
            return _Grow.FAILED, -1
        if not self._expansion_control(dist):
            return _Grow.FAILED, -1
        kept = self._si.allocState()
        self._si.copyState(kept, candidate)
        new = self._add_node(tree, kept, values, near)
        return (_Grow.REACHED if reached else _Grow.ADVANCED), new

    def _motion_valid(self, tree: _StateTree, near_state, candidate) -> bool:
        # checkMotion assumes its first state is valid; the goal tree's motions run toward
        # the goal (candidate -> tree node), so the candidate must be checked on its own.
        if tree.is_start:
            self._checks += 1
            return self._si.checkMotion(near_state, candidate)
        self._checks += 1
        if not self._si.isValid(candidate):
            return False
        self._checks += 1
        return self._si.checkMotion(candidate, near_state)

    def _transition_test(self, motion_cost: ob.Cost) -> bool:
        self._tests += 1
        if not self._opt.isCostBetterThan(motion_cost, self._threshold):
            self._test_failures += 1
            return False
        climb = motion_cost.value()
        if climb < NEAR_ZERO_COST:
            return True
        if math.exp(-climb / self.temperature) > 0.5:
            spread = self._worst_cost.value() - self._best_cost.value()
            if abs(spread) > NEAR_ZERO_COST:
                self.temperature /= math.exp(climb / (COST_SPREAD_FRACTION * spread))
            return True
        self.temperature *= math.exp(self.temp_change_factor)
        self._test_failures += 1
        return False

    def _expansion_control(self, dist: float) -> bool:
        if dist > self.frontier_threshold:
            self._frontier += 1
            return True
        if self._nonfrontier / self._frontier > self.frontier_node_ratio:
            return False
        self._nonfrontier += 1
        return True

    def _connect(self, tree: _StateTree, other: _StateTree, node: int, ptc):
        """Grow ``tree`` toward ``other``'s node ``node``; return the joint, or None."""
        target = other.states[node]
        near = tree.nearest(target)
        gap = target - tree.states[near]
        if float(np.sqrt(gap @ gap)) > self.connection_range:
            return None
        self._connects += 1
        # Step by step, so that every piece of the join passes the transition test.
        outcome, new = self._extend(tree, near, target)
        while outcome is _Grow.ADVANCED and not ptc():
            outcome, new = self._extend(tree, new, target)
        if outcome is not _Grow.REACHED:
            return None
        start_tree, start_node, goal_node = ((tree, new, node) if tree.is_start
                                             else (other, node, new))
        goal_tree = other if tree.is_start else tree
        start_root = start_tree.ompl_states[start_tree.root_of(start_node)]
        goal_root = goal_tree.ompl_states[goal_tree.root_of(goal_node)]
        if not self.getProblemDefinition().getGoal().isStartGoalPairValid(start_root,
                                                                          goal_root):
            return None
        return start_node, goal_node

    def _add_solution(self, pdef, start_node: int, goal_node: int) -> None:
        start_half = self._start.branch(start_node)[::-1]
        goal_half = self._goal.branch(goal_node)
        path = og.PathGeometric(self._si)
        for i in start_half:
            path.append(self._start.ompl_states[i])
        # The join added a node exactly at the other tree's node: skip the duplicate.
        if np.array_equal(self._start.states[start_half[-1]], self._goal.states[goal_half[0]]):
            goal_half = goal_half[1:]
        for i in goal_half:
            path.append(self._goal.ompl_states[i])
        pdef.addSolutionPath(path, False, 0.0, self.getName())
