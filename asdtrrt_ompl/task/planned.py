"""Planned segments of the task: the OMPL setup, planner parameters, solve, corner cutting, densify.

Planned carried segments (a2→f, f→d): an ``og.SimpleSetup`` over the reduced space
s = (θ1, θ2, d3, φ) of :mod:`asdtrrt_ompl.collision.carry` (pipe level on every state and
motion, eqs (15)-(18) made exact), solved by the chosen planner, corner-cut by
:func:`asdtrrt_ompl.planners.cuts.shorten` (the same post-processing for every planner,
fully checked by the segment's swept validator), mapped to joints and densified by bisection
in s until every joint chord keeps the pipe within
:data:`~asdtrrt_ompl.task.straight.DENSIFY_TILT` of level and within
:data:`DENSIFY_DEVIATION` of the certified curve; every chord is certified again.  (A free
planned segment, the benchmark's approach, uses the 6-D joint space.)

Planner step (paper §4.2: initial step 100 mm)
----------------------------------------------
The protocol's step is 100 mm of TCP travel.  A configuration-space step S0 moves the TCP by
about S0 · L for the revolute arm joints, L the lever arm from joint 2's axis to the TCP at
mid-stroke (:func:`~asdtrrt_ompl.collision.world.lever_arm`: √(a2² + d3_mid²) + d6 +
tcp_offset ≈ 3.7 m here), so every planner that takes a step gets S0 = 0.1 m / L
(≈ 0.027 rad; for the prismatic d3 this is 27 mm, conservative): ASDTRRT's ``step_size`` and
the ``range`` of RRTConnect, RRT*, BiTRRT, AORRTC.  AS-DTRRT's α of eq (12) keeps its
default, scaled to the query (see :class:`~asdtrrt_ompl.planners.asdtrrt.ASDTRRT`); the
paper's literal 0.8 per mm converts the same way as the step, α = 0.8 mm⁻¹ × 1000 × L per
state unit (:func:`paper_alpha`), which makes ρ ≈ 1 except within a millimetre of the
target, as in the paper's units.  AS-DTRRT gets an
:class:`~asdtrrt_ompl.planners.arm_environment.ArmEnvironment` (Jᵀ F repulsion at control
points on links and pipe, N_obs of eq (11)).

The suite's planners get the per-segment seed the caller derives; stock planners draw from
OMPL's global RNG, which the caller seeds once per process.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.collision.carry import (
    PHI_BOUNDS,
    CarrySpace,
    WristBranch,
    phi_of,
    pipe_tilt_batch,
)
from asdtrrt_ompl.collision.world import World
from asdtrrt_ompl.errors import SegmentError
from asdtrrt_ompl.ompl_bridge.convert import make_path, new_state, path_values
from asdtrrt_ompl.planners.first_solution import (
    OPTIMIZING_PLANNERS,
    first_solution_planner,
    set_path_length_objective,
)
from asdtrrt_ompl.task.segments import SegmentResult
from asdtrrt_ompl.task.straight import DENSIFY_TILT, bisect_curve, certify_chords

#: Deviation [m, in the reach metric] of a joint chord's midpoint from the mapped curve.
DENSIFY_DEVIATION = 0.01
#: BiTRRT's frontier threshold per unit of range: OMPL's defaults are 0.01 and 0.035 × the
#: space's maximum extent.  A range below the frontier threshold makes every extension a
#: "non-frontier" one, which frontier_node_ratio then throttles: with range = S0 and the
#: default threshold the tree barely grows (measured: no solution in 20 s on either
#: roadway experiment), so the threshold is scaled with the range, keeping OMPL's ratio.
BITRRT_FRONTIER_PER_RANGE = 0.01 / 0.035
#: The paper's α of eq (12) [1/mm].
PAPER_ALPHA_PER_MM = 0.8

#: Largest difference [state units] between a returned path's ends and the segment's start
#: and goal states.
ENDPOINT_TOL = 1e-6


def paper_alpha(world: World) -> float:
    """The paper's α = 0.8 per mm of TCP travel, in the planning space's units (module doc)."""
    return PAPER_ALPHA_PER_MM * 1000.0 * world.lever_arm


@dataclass(eq=False)
class SegmentSetup:
    """A SimpleSetup of one planned segment with what is needed to read its paths."""

    setup: object
    carry: CarrySpace | None
    start: np.ndarray          # state values
    goal: np.ndarray
    attached: bool

    def to_q(self, S: np.ndarray) -> np.ndarray:
        """Joint waypoints of state rows ``S``."""
        return np.atleast_2d(S) if self.carry is None else self.carry.map_path(S)


def make_segment_setup(world: World, name: str, q_start, q_goal,
                       attached: bool) -> SegmentSetup:
    """``og.SimpleSetup`` of a segment: reduced carrying space if attached, else 6-D joints.

    Raises SegmentError if an end configuration is not on the start's wrist branch.
    """
    import ompl.geometric as og

    from asdtrrt_ompl.ompl_bridge.arm import setup_space
    from asdtrrt_ompl.ompl_bridge.carry import setup_carry_space

    q_start = np.asarray(q_start, dtype=float)
    q_goal = np.asarray(q_goal, dtype=float)
    checker = world.checker(attached)
    carry = None
    if attached:
        carry = CarrySpace(world.robot, world.carry_axis, WristBranch.of(q_start, world.robot),
                           carry_phi_bounds(world))
        _, si = setup_carry_space(checker, carry)
        try:
            start, goal = carry.q_to_state(q_start), carry.q_to_state(q_goal)
        except ValueError as exc:
            raise SegmentError(name, str(exc)) from None
        for label, s, q in (("start", start, q_start), ("goal", goal, q_goal)):
            back = carry.state_to_q(s)
            if back is None or np.max(np.abs(back - q)) > 1e-6:
                raise SegmentError(name, f"the {label} configuration is not on the wrist "
                                         "branch of the segment's start (or not pipe-level)")
    else:
        _, si = setup_space(checker, world.robot)
        start, goal = q_start, q_goal
    ss = og.SimpleSetup(si)
    ss.setStartAndGoalStates(new_state(si, start), new_state(si, goal))
    return SegmentSetup(ss, carry, start, goal, attached)


#: φ bounds of a bracket on the -y wall: :data:`PHI_BOUNDS` mirrored in y (a roll φ becomes
#: -φ, i.e. 2π - φ): gripper down (π) to facing the -y wall (π/2), a quarter turn beyond.
MIRRORED_PHI_BOUNDS = (2 * math.pi - PHI_BOUNDS[1], 2 * math.pi - PHI_BOUNDS[0])


def carry_phi_bounds(world: World) -> tuple[float, float]:
    """φ bounds of the carrying space: :data:`PHI_BOUNDS` when the placement pose d faces
    the +y wall (roll in [π, 2π)), :data:`MIRRORED_PHI_BOUNDS` when it faces the -y wall
    (a mirrored scene, as a roadway family draws); the default without a resolved d."""
    d = world.key.get("d")
    if d is None or d.q is None:
        return PHI_BOUNDS
    roll = phi_of(world.robot, d.q, world.carry_axis) % (2 * math.pi)
    return PHI_BOUNDS if roll >= math.pi else MIRRORED_PHI_BOUNDS


def planner_params_for(world: World, planner: str, seg: SegmentSetup | None,
                       attached: bool, seed: int | None = None) -> dict:
    """Parameters the problem implies for ``planner`` (module docstring, "Planner step").

    Only parameters the planner accepts are returned.
    """
    from asdtrrt_ompl.planners.registry import planner_params as accepted

    known = accepted(planner)
    if known is None:          # a plugin taking **kwargs: nothing can be known safely
        return {}
    step = world.step
    wanted: dict = {"range": step, "step_size": step,
                    "frontier_threshold": step * BITRRT_FRONTIER_PER_RANGE}
    if planner == "ASDTRRT":
        wanted["environment"] = make_environment(world, attached, seg)
    if seed is not None:
        wanted["seed"] = int(seed)
    return {k: v for k, v in wanted.items() if k in known}


def body_margins(checker) -> dict[str, float]:
    """Per robot body, the most its checker requires of it against the scene (its safety
    clearance): what AS-DTRRT's environment keeps it from."""
    out: dict[str, float] = {}
    for (body, _), required in zip(checker.env_pairs, checker.env_required.tolist(),
                                   strict=True):
        out[body] = max(out.get(body, 0.0), required)
    return out


def make_environment(world: World, attached: bool, seg: SegmentSetup | None):
    """ArmEnvironment for the segment's space (reduced when attached), its bodies kept from
    obstacles by the distances the segment's checker requires (:func:`body_margins`)."""
    from asdtrrt_ompl.planners.arm_environment import ArmEnvironment

    margins = body_margins(world.checker(attached))
    # The obstacle points and their KD-tree are the world's, built once (a scan of
    # millions of points would otherwise cost seconds per segment and per benchmark run).
    obstacles = world.guidance(attached)
    if attached:
        carry = seg.carry
        return ArmEnvironment(world.robot, world.scene, True, length_scale=world.lever_arm,
                              state_to_q=carry.state_to_q, state_jacobian=carry.jacobian,
                              margins=margins, obstacles=obstacles)
    return ArmEnvironment(world.robot, world.scene, False, length_scale=world.lever_arm,
                          margins=margins, obstacles=obstacles)


def corner_cut_states(seg: SegmentSetup, S: np.ndarray, time_budget: float | None = None
                      ) -> tuple[np.ndarray, bool]:
    """The planner's path corner-cut by :func:`asdtrrt_ompl.planners.cuts.shorten`.

    The same post-processing for every planner's path, fully checked by the segment's
    motion validator (the swept certificate) and deterministic: OMPL's PathSimplifier
    draws from the process-wide RNG, so two runs with the same seeds in one process
    would simplify differently.  Returns (states, whether the cutting changed the path).
    """
    from asdtrrt_ompl.planners.cuts import shorten

    si = seg.setup.getSpaceInformation()
    out = path_values(shorten(si, make_path(si, S), time_budget=time_budget), S.shape[1])
    return out, len(out) < len(S) or not np.array_equal(out, S)


def densify_carried(world: World, name: str, carry: CarrySpace, S: np.ndarray,
                    *, certify: bool = True) -> np.ndarray:
    """Joint waypoints of a reduced-space path, dense enough to keep the pipe level on the
    joint chords (module docstring).

    With ``certify`` every chord must also pass the swept check: the planner certified the
    mapped curve through its own chords, and a chord of this resampling can cut closer to
    an obstacle, so a chord that fails is bisected further (toward the certified curve).
    Without it (path metrics only) no collision check is made.
    """
    robot, checker = world.robot, world.carried
    axis = np.asarray(world.carry_axis)
    out = [carry.state_to_q(S[0])]

    def ok(qa, qb, _t, qm) -> bool:
        mid = 0.5 * (qa + qb)
        if checker.reach_bound(qm - mid) > DENSIFY_DEVIATION:
            return False
        if pipe_tilt_batch(robot, mid[None], axis)[0] > DENSIFY_TILT:
            return False
        return not certify or checker.check_motion(qa, qb)

    for a, b in zip(S[:-1], S[1:], strict=True):
        def solve(t, _qr, a=a, b=b):
            q = carry.state_to_q(a + t * (b - a))
            if q is None:
                raise SegmentError(name, "no wrist solution inside a planned motion")
            return q
        qa, qb = carry.state_to_q(a), carry.state_to_q(b)
        if qa is None or qb is None:
            raise SegmentError(name, "no wrist solution at a path state")
        pts = bisect_curve(0.0, 1.0, qa, qb, solve, ok)
        out.extend(pts[1:])
    pts = np.array(out)
    if certify:
        certify_chords(name, checker, pts)
    return pts


def plan_segment(world: World, name: str, q_start, q_goal, attached: bool, config,
                 seed: int, time_limit: float, *, cut_corners: bool = True) -> SegmentResult:
    """Plan one segment with ``config`` (a PlannerConfig) and return its joint waypoints.

    With ``cut_corners`` the planner's path is corner-cut (:func:`corner_cut_states`); the
    summary's ``states_simplified`` and ``simplified`` say what that did.

    Raises SegmentError when the planner finds no exact solution within ``time_limit``.
    """
    t_wall = time.perf_counter()
    seg = make_segment_setup(world, name, q_start, q_goal, attached)
    ss = seg.setup
    si = ss.getSpaceInformation()
    params = {}
    if getattr(config, "factory", None) is None:  # a registry planner: what it accepts
        from asdtrrt_ompl.planners.registry import planner_params as accepted

        params = planner_params_for(world, config.planner, seg, attached, seed)
        known = accepted(config.planner)
        if known is not None and "max_iterations" in known:
            params["max_iterations"] = world.problem.benchmark.max_iterations
    planner = config.make(si, **params)
    # The paper's protocol: every planner runs to its first solution (optimizing planners
    # such as RRT* and AORRTC too), within the time limit, as in the benchmark.
    if config.planner in OPTIMIZING_PLANNERS:
        set_path_length_objective(ss, math.inf)
    runner, _ = first_solution_planner(planner, config.planner)
    ss.setPlanner(runner)
    import ompl.base as ob

    ptc = ob.timedPlannerTerminationCondition(float(time_limit))
    t0 = time.perf_counter()
    status = ss.solve(ptc)
    planning_time = time.perf_counter() - t0
    if not ss.haveExactSolutionPath():
        raise SegmentError(name, f"{config.display_name} found no solution within "
                                 f"{time_limit:g} s (status: {status})")
    dim = len(seg.start)
    S_raw = path_values(ss.getSolutionPath(), dim)
    # A planner's "exact" path must run from the start to the goal: AORRTC (ompl 2.0.1)
    # reports a zero-length path for directly connectable queries, which would leave the
    # start -> goal motion unchecked if the ends were simply overwritten below.
    if (len(S_raw) < 2 or np.max(np.abs(S_raw[0] - seg.start)) > ENDPOINT_TOL
            or np.max(np.abs(S_raw[-1] - seg.goal)) > ENDPOINT_TOL):
        raise SegmentError(name, f"{config.display_name} returned a path that does not run "
                                 f"from the segment's start to its goal (status: {status})")
    S, was_cut = corner_cut_states(seg, S_raw) if cut_corners else (S_raw, False)
    if attached:
        W = densify_carried(world, name, seg.carry, S)
    else:
        W = S.copy()
        certify_chords(name, world.free, W)
    # The ends equal the key configurations up to rounding of the state <-> joint map.
    W[0], W[-1] = np.asarray(q_start), seg.to_q(seg.goal)[0]
    info = {"planner": config.display_name, "status": str(status),
            "states_raw": int(len(S_raw)), "states_simplified": int(len(S)),
            "simplified": bool(was_cut), "waypoints": int(len(W)),
            "path_length_state_raw": _state_length(S_raw),
            "path_length_state": _state_length(S),
            "space": "reduced (theta1, theta2, d3, phi)" if attached else "joint space (6-D)"}
    counters = getattr(planner, "counters", None)
    if counters:
        info["planner_counters"] = {k: float(v) for k, v in counters.items()}
    return SegmentResult(name, "planned", attached, W, planning_time,
                         time.perf_counter() - t_wall, info)


def _state_length(S: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(S, axis=0), axis=1))) if len(S) > 1 else 0.0


__all__ = ["BITRRT_FRONTIER_PER_RANGE", "DENSIFY_DEVIATION", "PAPER_ALPHA_PER_MM", "paper_alpha",
           "SegmentSetup", "densify_carried", "make_environment",
           "make_segment_setup", "plan_segment", "planner_params_for", "corner_cut_states"]
