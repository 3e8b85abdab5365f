"""The counters an AS-DTRRT solve reports (the planner's ``counters``; benchmark columns).

Every solve: ``iterations``, ``start tree size``, ``goal tree size``, ``nodes``,
``validity checks``, ``motion checks`` (both levels), ``cheap motion checks``, ``full motion
checks``, ``collision checks`` (validity and motion checks), ``shrink retries``, ``blocked
extensions``, ``steps``, ``step mean``, ``step min``, ``step max``, ``step hist 0`` …
``step hist 8`` (bins :data:`STEP_HIST_EDGES` × S0), ``goal states``, ``environment
queries``, ``unguided nodes`` (nodes whose APF-guided step was blocked, which now extend
along ``F_rand``), ``S0``, ``alpha``, ``iteration limit``, ``motion check kind`` (index in
:data:`~asdtrrt_ompl.planners.motion_checks.KINDS`), ``check work`` (``isValid`` calls,
those inside ``si.checkMotion`` estimated), and of ``clearance()``: ``clearance guidance``
(1: the environment was the checker's clearance, chosen automatically), ``clearance
certificate`` (1: it was the cheap check, with a stated ``clearance_lipschitz``; its
``clearance certificate refusals``, motions that hug an obstacle), ``clearance calls``,
``clearance seconds``, ``clearance guidance share`` (guidance's share of the solve's work,
in the units of the ``clearance_share`` parameter), ``clearance guidance units``,
``clearance guidance seconds``, ``clearance guidance skipped`` (queries over the share),
``clearance cost ratio`` (per call, against ``isValid``).

A solve that returned a path adds: ``path states raw``, ``path states``, ``path length
raw``, ``path length``, ``search motion checks`` and ``cut motion checks`` (the cheap
motion checks before and after the trees joined), ``check ratio`` (the solve's checks over
those verifying the returned path once costs), ``lazy repairs``, ``pruned nodes``.
"""

from __future__ import annotations

import numpy as np

from asdtrrt_ompl.planners.asdtrrt_solve import GuidedTree, Solve
from asdtrrt_ompl.planners.cuts import polyline_length
from asdtrrt_ompl.planners.environment import ClearanceEnvironment
from asdtrrt_ompl.planners.motion_checks import KINDS

#: Bin edges of the step-size histogram, in units of ``S0`` (counters "step hist 0" ...).
#: S0 itself lies inside a bin ([0.95, 1.05)), so a fixed step is not split by rounding.
STEP_HIST_EDGES = (0.0, 0.25, 0.5, 0.75, 0.95, 1.05, 1.25, 1.5, 1.75, 2.0 + 1e-9)


def solve_counters(solve: Solve, start: GuidedTree, goal: GuidedTree,
                   raw_path: np.ndarray | None, path: np.ndarray | None) -> dict[str, float]:
    """The counters of ``solve`` (module docstring); those of its path when it has one."""
    out = search_counters(solve, start, goal)
    if path is not None:
        out.update(path_counters(solve, start, goal, raw_path, path))
    return out


def search_counters(solve: Solve, start: GuidedTree, goal: GuidedTree) -> dict[str, float]:
    """The counters of every solve's search.

    ``validity checks`` are the planner's own ``isValid`` calls (start and goal states) and
    the motion-check service's (under OMPL's discrete validator, which it samples itself);
    ``motion checks`` are the service's checks of both levels.
    """
    checks = solve.checks
    steps = np.asarray(solve.steps, dtype=float)
    # np.histogram's bins (the last one closed), without its cost: every step is in range
    hist = np.bincount(np.searchsorted(STEP_HIST_EDGES, steps / solve.s0, side="right") - 1,
                       minlength=len(STEP_HIST_EDGES) - 1)[: len(STEP_HIST_EDGES) - 1]
    motions = checks.cheap_calls + checks.full_calls
    validity = solve.valid + checks.validity_checks
    work = solve.valid + checks.work
    env = solve.env if isinstance(solve.env, ClearanceEnvironment) else None
    out = {
        "iterations": float(solve.iterations),
        "start tree size": float(start.n),
        "goal tree size": float(goal.n),
        "nodes": float(start.n + goal.n),
        "validity checks": float(validity),
        "motion checks": float(motions),
        "cheap motion checks": float(checks.cheap_calls),
        "full motion checks": float(checks.full_calls),
        "collision checks": float(validity + motions),
        "shrink retries": float(solve.retries),
        "blocked extensions": float(solve.blocked),
        "steps": float(len(steps)),
        "step mean": float(steps.mean()) if len(steps) else 0.0,
        "step min": float(steps.min()) if len(steps) else 0.0,
        "step max": float(steps.max()) if len(steps) else 0.0,
        "goal states": float(solve.goals),
        "environment queries": float(solve.env_queries),
        "unguided nodes": float(solve.unguided),
        "S0": float(solve.s0),
        "alpha": float(solve.alpha or 0.0),
        "iteration limit": float(solve.iteration_limit),
        "motion check kind": float(KINDS.index(checks.kind)),
        "clearance guidance": float(env is not None),
        "clearance certificate": float(checks.clearance_certificate is not None),
        "clearance calls": float(solve.clearances.calls + checks.probe.calls),
        "clearance seconds": float(solve.clearances.seconds),
        "clearance guidance share": _share(env.units, work) if env is not None else 0.0,
        "clearance guidance units": float(env.units) if env is not None else 0.0,
        "clearance guidance seconds": float(env.seconds) if env is not None else 0.0,
        "check work": float(work),
        "clearance guidance skipped": float(env.skipped) if env is not None else 0.0,
        "clearance cost ratio": float(checks.probe.cost_ratio),
    }
    if checks.clearance_certificate is not None:
        out["clearance certificate refusals"] = float(checks.clearance_certificate.exhausted)
    out.update({f"step hist {i}": float(c) for i, c in enumerate(hist)})
    return out


def _share(units: float, work: float) -> float:
    """Guidance's share of the solve's work, as ``clearance_share`` bounds it: its weighted
    calls over those and the checks' ``isValid`` calls together."""
    return float(units / (units + work)) if units > 0.0 else 0.0


def check_ratio(solve: Solve, path: np.ndarray) -> float:
    """The solve's checks over what verifying ``path`` once at the full level costs
    (:meth:`~asdtrrt_ompl.planners.motion_checks.MotionChecks.verification_cost`): ``isValid``
    calls under OMPL's discrete validator, motion checks under any other."""
    checks = solve.checks
    made = (solve.valid + checks.validity_checks if checks.kind == "discrete"
            else checks.cheap_calls + checks.full_calls)
    return float(made) / max(checks.verification_cost(path), 1)


def path_counters(solve: Solve, start: GuidedTree, goal: GuidedTree, raw_path: np.ndarray,
                  path: np.ndarray) -> dict[str, float]:
    """The counters of a solve that returned ``path`` (cut from ``raw_path``)."""
    checks = solve.checks
    return {
        "path states raw": float(len(raw_path)),
        "path states": float(len(path)),
        "path length raw": polyline_length(raw_path),
        "path length": polyline_length(path),
        "search motion checks": float(solve.search_checks),
        "cut motion checks": float(checks.cheap_calls - solve.search_checks),
        "check ratio": check_ratio(solve, path),
        "lazy repairs": float(solve.repairs),
        "pruned nodes": float(start.pruned + goal.pruned),
    }


__all__ = ["STEP_HIST_EDGES", "check_ratio", "path_counters", "search_counters",
           "solve_counters"]
