"""One AS-DTRRT solve: its scratch state, its trees, and the record it leaves.

As OMPL's RRTConnect passes a ``TreeGrowingInfo`` to ``growTree``, :class:`ASDTRRT
<asdtrrt_ompl.planners.asdtrrt.ASDTRRT>` makes one :class:`Solve` at the start of each solve
(:func:`begin_solve`: the resolved scales, the environment of eq (8) and eq (11), the
motion-check service, the counts) and passes it through the search.  When the solve ends it
keeps one :class:`SolveRecord` (its trees, paths and steps).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import ompl.base as ob
import ompl.util as ou

from asdtrrt_ompl.planners.clearance import NOT_PROBED, ClearanceField, probe_clearance
from asdtrrt_ompl.planners.cuts import checked_cut
from asdtrrt_ompl.planners.environment import ClearanceEnvironment, choose_environment
from asdtrrt_ompl.planners.motion_checks import MotionChecks, motion_checks
from asdtrrt_ompl.planners.tree import Tree, TreeSnapshot


class GuidedTree(Tree):
    """A tree whose nodes remember whether their APF-guided extension was blocked, and
    what the environment said about them.

    ``guided[i]`` is False once an APF-guided extension from node ``i`` was blocked: later
    extensions from that node use ``F_rand`` alone (:mod:`~asdtrrt_ompl.planners.asdtrrt`,
    step 3).  ``n_obs[i]`` is eq (11)'s ``N_obs`` at node ``i`` and ``f_rep[i]`` eq (8)'s
    ``F_rep`` there, each once asked (the search picks a node again and again).
    """

    def __init__(self, dim: int, capacity: int = 256):
        super().__init__(dim, capacity)
        self.guided = np.ones(capacity, dtype=bool)
        self.n_obs: dict[int, float] = {}
        self.f_rep: dict[int, np.ndarray] = {}

    def _grow(self) -> None:
        super()._grow()
        self.guided = np.concatenate([self.guided, np.ones_like(self.guided)])


@dataclass(eq=False)
class Solve:
    """One solve's scratch state: what it fixes at its start and what it counts.

    Attributes
    ----------
    low, high : numpy.ndarray
        The space's bounds.
    s0, d0, radius : float
        S0 of eq (10), d0 of eq (8) and the radius of eq (11)'s N_obs, resolved.
    alpha : float or None
        ``alpha`` of eq (12): the parameter, or (None until then) ``ln(10) / D`` from the
        first valid goal state.
    checks : MotionChecks
        The motion-check service, shared by the search, the cuts and the final check.
    clearances : ClearanceField
        The solve's ``clearance()`` calls (guidance and certificate), remembered.
    scratch : ompl.base.State
        A state for validity checks.
    env : Environment
        Source of F_rep and N_obs.
    env_source : str
        Where it came from (:data:`~asdtrrt_ompl.planners.environment.ENVIRONMENT_SOURCES`).
    valid, retries, blocked, env_queries, unguided, repairs, iterations, goals : int
        Validity checks, shrink retries, blocked steps, environment queries, nodes marked
        unguided, lazy repairs, extensions, goal states drawn.
    search_checks : int or None
        Cheap motion checks made when the trees first joined (the rest are the cuts').
    iteration_limit : bool
        Whether the search stopped at ``max_iterations``.
    steps : list of float
        Length of every accepted step.
    raw_path : numpy.ndarray or None
        The last joined path, before its cuts.
    started : float
        ``time.perf_counter()`` at the solve's start.
    """

    low: np.ndarray
    high: np.ndarray
    s0: float
    d0: float
    radius: float
    alpha: float | None
    checks: MotionChecks
    clearances: ClearanceField
    scratch: ob.State
    env: object = None
    env_source: str = "none"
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
    raw_path: np.ndarray | None = None
    started: float = field(default_factory=time.perf_counter)

    @property
    def dim(self) -> int:
        """Dimension of the state space."""
        return len(self.low)

    @property
    def rationed(self) -> bool:
        """Whether guidance by ``clearance()`` ran out of its share and skipped nodes."""
        return isinstance(self.env, ClearanceEnvironment) and self.env.skipped > 0


@dataclass(frozen=True, eq=False)
class SolveRecord:
    """What a solve leaves for pictures and reports.

    Attributes
    ----------
    environment_source : str
        The solve's environment (:data:`~asdtrrt_ompl.planners.environment.
        ENVIRONMENT_SOURCES`): ``"given"``, ``"clearance"`` (chosen automatically),
        ``"clearance-rationed"`` (its share ran out) or ``"none"``.
    alpha : float or None
        ``alpha`` of eq (12) as the solve resolved it (None before a valid goal state).
    step_sizes : list of float
        Length of every accepted step, state units.
    start_tree, goal_tree : TreeSnapshot or None
        The two trees (also after a TIMEOUT).
    raw_path, path : numpy.ndarray or None
        The solution before and after the cuts, shape (K, D).
    """

    environment_source: str | None = None
    alpha: float | None = None
    step_sizes: list[float] = field(default_factory=list)
    start_tree: TreeSnapshot | None = None
    goal_tree: TreeSnapshot | None = None
    raw_path: np.ndarray | None = None
    path: np.ndarray | None = None


def begin_solve(si: ob.SpaceInformation, planner, s0: float, d0: float, radius: float
                ) -> Solve:
    """A new :class:`Solve` for ``planner``'s parameters (probe, environment, checks).

    The probe's states come from the space's bounds, so one problem gets one verdict
    whatever the seed; without ``auto_environment`` no ``clearance()`` is asked for
    guidance, and a stated Lipschitz bound is then taken on the user's word.
    """
    bounds = si.getStateSpace().getBounds()
    lipschitz = planner.clearance_lipschitz if planner.clearance_checks else 0.0
    wants_probe = planner.auto_environment and (planner.environment is None or lipschitz > 0)
    probe = probe_clearance(si, lipschitz) if wants_probe else NOT_PROBED
    clearances = ClearanceField(si)  # one memory of clearances per solve, shared
    checks = motion_checks(si, planner.lazy, probe=probe, clearance_lipschitz=lipschitz,
                           field=clearances)
    solve = Solve(low=np.array(bounds.low, dtype=float), high=np.array(bounds.high, dtype=float),
                  s0=s0, d0=d0, radius=radius,
                  alpha=planner.alpha if planner.alpha > 0 else None,
                  checks=checks, clearances=clearances, scratch=si.allocState())
    solve.env, solve.env_source = choose_environment(
        si, planner.environment, probe, clearances, share=planner.clearance_share,
        work=lambda: solve.valid + checks.work)
    if lipschitz > 0 and probe.lipschitz_refuted:
        ou.OMPL_WARN(f"{planner.getName()}: clearance_lipschitz={lipschitz:g} is refuted by "
                     f"the validity checker ({probe.reason}); motions are not certified "
                     "by clearance()")
    return solve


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


def cut_or_prune(solve: Solve, pts: np.ndarray, owners: list, ptc, *, rounds: int,
                 cut: bool) -> np.ndarray | None:
    """The path to return, cut, every motion through the full check; or None.

    See :func:`~asdtrrt_ompl.planners.cuts.checked_cut`.  A raw edge that fails its full
    check (lazy mode) means the tree was wrong there: that edge's subtree is pruned and
    None is returned, so the search goes on.
    """
    result = checked_cut(pts, solve.checks, solve.s0, ptc, rounds=rounds, cut=cut)
    solve.repairs += result.repairs
    if result.failed_edge is not None:
        tree, child = owners[result.failed_edge]
        tree.prune(child)
    return result.path


__all__ = ["GuidedTree", "Solve", "SolveRecord", "begin_solve", "cut_or_prune",
           "joined_path"]
