"""One AS-DTRRT solve: its fixed state, what it counts, and the counters it reports.

As OMPL's RRTConnect passes a ``TreeGrowingInfo`` to ``growTree``, :class:`ASDTRRT
<asdtrrt_ompl.planners.asdtrrt.ASDTRRT>` makes a :class:`SolveState` at the start of each
solve and passes it through the search: what the solve fixes (bounds, S0, d0, the N_obs
radius, the environment, the motion checks) is frozen; what it counts is a small mutable
:class:`SolveCounts`.  :func:`search_counters` and :func:`solution_counters` turn them into
the planner's counters once, when the solve ends.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import ompl.base as ob

from asdtrrt_ompl.planners.clearance import ClearanceField
from asdtrrt_ompl.planners.corner_cutting import certified_cut, polyline_length
from asdtrrt_ompl.planners.environment import ClearanceEnvironment, Environment
from asdtrrt_ompl.planners.motion_checks import KINDS, MotionChecks
from asdtrrt_ompl.planners.tree import Tree

#: Bin edges of the step-size histogram, in units of ``S0`` (counters "step hist 0" ...).
#: S0 itself lies inside a bin ([0.95, 1.05)), so a fixed step is not split by rounding.
STEP_HIST_EDGES = (0.0, 0.25, 0.5, 0.75, 0.95, 1.05, 1.25, 1.5, 1.75, 2.0 + 1e-9)


class GuidedTree(Tree):
    """A tree whose nodes remember whether their APF-guided extension was blocked, and
    what the environment said about them.

    ``guided[i]`` is False once an APF-guided extension from node ``i`` was blocked: later
    extensions from that node use ``F_rand`` alone (:mod:`~asdtrrt_ompl.planners.asdtrrt`,
    step 3).  ``env[i]`` is ``(F_rep or None, N_obs)`` at node ``i`` once asked.
    """

    def __init__(self, dim: int, capacity: int = 256):
        super().__init__(dim, capacity)
        self.guided = np.ones(capacity, dtype=bool)
        self.env: dict[int, tuple[np.ndarray | None, float]] = {}

    def _grow(self) -> None:
        super()._grow()
        self.guided = np.concatenate([self.guided, np.ones_like(self.guided)])


@dataclass(eq=False)
class SolveCounts:
    """What one solve counts, and the ``alpha`` it resolves from its first goal state.

    Attributes
    ----------
    alpha : float or None
        ``alpha`` of eq (12): the parameter, or (None until then) ``ln(10) / D`` from the
        first valid goal state.
    valid, retries, blocked, env_queries, unguided, repairs, iterations, goals : int
        Validity checks, shrink retries, blocked steps, environment queries, nodes marked
        unguided, lazy repairs, extensions, goal states drawn.
    search_checks : int or None
        Cheap motion checks made when the trees first joined (the rest are the corner
        cutting's).
    iteration_limit : bool
        Whether the search stopped at ``max_iterations``.
    steps : list of float
        Length of every accepted step (the planner's ``step_sizes``).
    """

    alpha: float | None
    valid: int = 0
    retries: int = 0
    blocked: int = 0
    env_queries: int = 0
    unguided: int = 0
    repairs: int = 0
    iterations: int = 0
    goals: int = 0
    search_checks: int | None = None
    iteration_limit: bool = False
    steps: list[float] = field(default_factory=list)


@dataclass(frozen=True, eq=False)
class SolveState:
    """One solve's fixed state and its :class:`SolveCounts`.

    Attributes
    ----------
    dim : int
        Dimension of the state space.
    low, high : numpy.ndarray
        The space's bounds.
    s0, d0, radius : float
        S0 of eq (10), d0 of eq (8) and the radius of eq (11)'s N_obs, resolved.
    env : Environment
        Source of F_rep and N_obs.
    env_source : str
        Where it came from: ``"given"``, ``"clearance"`` (the validity checker's, chosen
        automatically) or ``"none"``.
    checks : MotionChecks
        The solve's motion-check service, shared by the search, the corner cutting and the
        final check.
    scratch : ompl.base.State
        A state for validity checks.
    counts : SolveCounts
        What the solve counts.
    clearances : ClearanceField
        The solve's ``clearance()`` calls (guidance and certificate), remembered.
    started : float
        ``time.perf_counter()`` at the solve's start.
    """

    dim: int
    low: np.ndarray
    high: np.ndarray
    s0: float
    d0: float
    radius: float
    env: Environment
    env_source: str
    checks: MotionChecks
    scratch: ob.State
    counts: SolveCounts
    clearances: ClearanceField
    started: float = field(default_factory=time.perf_counter)



def joined_path(tree_a: GuidedTree, branch_a: list[int], tree_b: GuidedTree,
                branch_b: list[int], start_tree: GuidedTree) -> tuple[np.ndarray, list]:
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
    return pts, owners


def cut_and_certify(run: SolveState, pts: np.ndarray, owners: list, ptc, *, rounds: int,
                    cut: bool) -> np.ndarray | None:
    """The path to return, corner-cut, every motion through the full check.

    See :func:`~asdtrrt_ompl.planners.corner_cutting.certified_cut`.  A raw edge that
    fails its full check (lazy mode) means the tree was wrong there: that edge's subtree
    is pruned and None is returned, so the search goes on.
    """
    result = certified_cut(pts, run.checks, run.s0, ptc, rounds=rounds, cut=cut)
    run.counts.repairs += result.repairs
    if result.failed_edge is not None:
        tree, child = owners[result.failed_edge]
        tree.prune(child)
    return result.path

def search_counters(run: SolveState, start: GuidedTree, goal: GuidedTree, solved: bool
                    ) -> dict[str, float]:
    """The counters of every solve's search (the planner's ``counters`` lists them).

    ``validity checks`` are the planner's own ``isValid`` calls (start and goal states) and
    the motion-check service's (under OMPL's discrete validator, which it samples itself);
    ``motion checks`` are the service's checks of both levels.
    """
    counts, checks = run.counts, run.checks
    steps = np.asarray(counts.steps, dtype=float)
    # np.histogram's bins (the last one closed), without its cost: every step is in range
    hist = np.bincount(np.searchsorted(STEP_HIST_EDGES, steps / run.s0, side="right") - 1,
                       minlength=len(STEP_HIST_EDGES) - 1)[: len(STEP_HIST_EDGES) - 1]
    motions = checks.cheap_calls + checks.full_calls
    validity = counts.valid + checks.validity_checks
    elapsed = max(time.perf_counter() - run.started, 1e-12)
    env = run.env if isinstance(run.env, ClearanceEnvironment) else None
    out = {
        "iterations": float(counts.iterations),
        "start tree size": float(start.n),
        "goal tree size": float(goal.n),
        "nodes": float(start.n + goal.n),
        "validity checks": float(validity),
        "motion checks": float(motions),
        "cheap motion checks": float(checks.cheap_calls),
        "full motion checks": float(checks.full_calls),
        "collision checks": float(validity + motions),
        "shrink retries": float(counts.retries),
        "blocked extensions": float(counts.blocked),
        "steps": float(len(steps)),
        "step mean": float(steps.mean()) if len(steps) else 0.0,
        "step min": float(steps.min()) if len(steps) else 0.0,
        "step max": float(steps.max()) if len(steps) else 0.0,
        "goal states": float(counts.goals),
        "environment queries": float(counts.env_queries),
        "unguided nodes": float(counts.unguided),
        "S0": float(run.s0),
        "alpha": float(counts.alpha or 0.0),
        "motion check kind": float(KINDS.index(checks.levels.kind)),
        "clearance guidance": float(env is not None),
        "clearance certificate": float(checks.advancement is not None),
        "clearance calls": float(run.clearances.calls + checks.probe.calls),
        "clearance seconds": float(run.clearances.seconds),
        "clearance guidance share": float(env.seconds / elapsed) if env is not None else 0.0,
        "clearance guidance units": float(env.units) if env is not None else 0.0,
        "check work": float(counts.valid + checks.work),
        "clearance guidance skipped": float(env.skipped) if env is not None else 0.0,
        "clearance cost ratio": float(checks.probe.cost_ratio),
    }
    if checks.advancement is not None:
        out["clearance certificate refusals"] = float(checks.advancement.exhausted)
    out.update({f"step hist {i}": float(c) for i, c in enumerate(hist)})
    return out


def check_ratio(run: SolveState, path: np.ndarray) -> float:
    """The solve's checks over what verifying ``path`` once at the full level costs
    (:meth:`~asdtrrt_ompl.planners.motion_checks.MotionChecks.verification_cost`): ``isValid``
    calls under OMPL's discrete validator, motion checks under any other."""
    checks = run.checks
    made = (run.counts.valid + checks.validity_checks if checks.levels.cheap is None
            else checks.cheap_calls + checks.full_calls)
    return float(made) / max(checks.verification_cost(path), 1)


def solution_counters(run: SolveState, start: GuidedTree, goal: GuidedTree,
                      raw_path: np.ndarray, path: np.ndarray) -> dict[str, float]:
    """The counters of a solve that returned ``path`` (corner-cut from ``raw_path``)."""
    counts, checks = run.counts, run.checks
    return {
        "path states raw": float(len(raw_path)),
        "path states": float(len(path)),
        "path length raw": polyline_length(raw_path),
        "path length": polyline_length(path),
        "search motion checks": float(counts.search_checks),
        "shortcut motion checks": float(checks.cheap_calls - counts.search_checks),
        "certified motions": float(checks.full_calls),
        "check ratio": check_ratio(run, path),
        "lazy repairs": float(counts.repairs),
        "pruned nodes": float(start.pruned + goal.pruned),
    }
