"""The pipe-installation task (paper §3.2.2, §3.3, §4.1-4.2, Fig 19): plan, keep the pipe
level, retime, check, write.

The task
--------
a1 (start, above the bin) → c1 straight down, free arm → **grasp** (the pipe lying in the
bin stops being an obstacle, the robot's pipe body becomes active) → c2 (= c1) → a2 (= a1)
straight up → f (gripper flipped to face the wall; optional) → d (in front of the bracket) →
e straight onto the bracket → **release**.  The ``home`` key pose is not part of the task; it
is the start of the benchmark's second experiment (``roadway-approach``: home → a1, free
arm, 6-D joint space).

Segments
--------
* **Straight** (a1→c1, c2→a2, d→e): the TCP moves on the line between the two key poses at
  the fixed key-pose orientation; IK per sample, the branch followed by nearest-solution
  continuity (``q_ref``), samples added by bisection until every joint-space chord keeps the
  TCP within :data:`STRAIGHT_TCP_TOL` of the line (and, carried, the pipe within
  :data:`DENSIFY_TILT` of level); every chord is certified by the swept checker
  (``CollisionChecker.check_motion``) of the right phase.
* **Planned** carried segments (a2→f, f→d): an ``og.SimpleSetup`` over the reduced space
  s = (θ1, θ2, d3, φ) of :mod:`asdtrrt_ompl.collision.carry` (pipe level on every state and motion,
  eqs 15-18 made exact), solved by the chosen planner, simplified with
  ``og.PathSimplifier`` (the same validity/motion checks; the planner's path is kept if the
  simplified one fails a re-check), mapped to joints and densified by bisection in s until
  every joint chord keeps the pipe within :data:`DENSIFY_TILT` of level and within
  :data:`DENSIFY_DEVIATION` of the certified curve; every chord is certified again.
  (A free planned segment, the benchmark's approach, uses the 6-D joint space.)

Planner step (paper §4.2: initial step 100 mm)
----------------------------------------------
The protocol's step is 100 mm of TCP travel.  A configuration-space step S0 moves the TCP by
about S0 · L for the revolute arm joints, L the lever arm from joint 2's axis to the TCP at
mid-stroke (:func:`lever_arm`: √(a2² + d3_mid²) + d6 + tcp_offset ≈ 3.7 m here), so every
planner that takes a step gets S0 = 0.1 m / L (≈ 0.027 rad; for the prismatic d3 this is
27 mm, conservative): ASDTRRT's ``step_size`` and the ``range`` of RRTConnect, RRT*, BiTRRT,
AORRTC.  AS-DTRRT's α of eq (12) (the paper's 0.8 per mm) is converted the same way,
α = 0.8 mm⁻¹ × 1000 × L per state unit, so ρ ≈ 1 except within a millimetre of the goal —
as in the paper's units.  AS-DTRRT gets an :class:`~asdtrrt_ompl.planners.arm_environment.ArmEnvironment`
(Jᵀ F repulsion at control points on links and pipe, N_obs of eq 11).

Retiming (§3.3, §4.2, eq 22)
----------------------------
Two phases, each rest to rest (zero velocity at grasp and release): the free phase a1→c1
with the unloaded limits (20 °/s, 20 °/s², 250 mm/s, 250 mm/s²) and the carried phase
c2→…→e with the limits derated by eq (22), (1 − m/m_max) with m = 200 kg and m_max the
file's payload capacity.  TOPP-RA (``retime.retime_toppra``) re-checks its spline every
10 ms with the phase's checker plus, carried, the pipe tilt ≤ :data:`RETIME_TILT` and
repairs it; the quintic alternative (eqs 19-20, ``retime.retime_quintic``) stops at every
waypoint of the same joint path.  Both are sampled at the 100 ms control cycle for the CSV.

Independent re-check
--------------------
The final trajectory is sampled every :data:`RECHECK_DT` (5 ms): collisions with the right
checker per phase, pipe tilt on carried samples; limit ratios every
:data:`RATIO_DT`; clearance every :data:`CLEARANCE_DT`.

Determinism: stock planners draw from OMPL's global RNG, seeded once per process from the
seed (``ompl.util.RNG.setSeed`` works only before the first draw); the suite's planners get
a per-segment seed derived from the seed.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from asdtrrt_ompl.collision.carry import CarrySpace, WristBranch, pipe_tilt_batch
from asdtrrt_ompl.collision.checker import CollisionChecker
from asdtrrt_ompl.collision.keyposes import key_pose_configurations
from asdtrrt_ompl.errors import SegmentError
from asdtrrt_ompl.model.robot import Robot
from asdtrrt_ompl.model.scene import Scene
from asdtrrt_ompl.ompl_bridge.convert import make_path, motions_valid, new_state, path_values
from asdtrrt_ompl.planners.first_solution import (
    OPTIMIZING_PLANNERS,
    first_solution_planner,
    set_path_length_objective,
)
from asdtrrt_ompl.planners.seeding import derive_seed, seed_global_rng
from asdtrrt_ompl.problem.roadway import MM, Problem, load_problem
from asdtrrt_ompl.trajectory.retime import (
    RetimingError,
    Trajectory,
    concatenate,
    limit_ratios,
    retime_quintic,
    retime_toppra,
)

#: Paper's values the targets compare with (Table 3 / §4.2).
PAPER_OPERATION_TIME_S = 142.0
PAPER_EE_PATH_MM = 6280.0

#: Pipe tilt budget [rad] of the final trajectory (issue 6: ≤ 0.5°).
MAX_TILT = math.radians(0.5)
#: Tilt a joint chord of the densified carried path may reach at its midpoint.
DENSIFY_TILT = math.radians(0.1)
#: Deviation [m, in the reach metric] of a joint chord's midpoint from the mapped curve.
DENSIFY_DEVIATION = 0.01
#: TCP deviation [m] of a straight segment's joint chord from the Cartesian line.
STRAIGHT_TCP_TOL = 0.002
#: Tilt the TOPP-RA re-check accepts on carried samples (margin below MAX_TILT).
RETIME_TILT = math.radians(0.3)
#: Largest bisection depth of the densification.
MAX_DEPTH = 14

#: Sampling steps [s] of the final checks.
RECHECK_DT = 0.005
RATIO_DT = 0.002
CLEARANCE_DT = 0.01
#: Control cycle [s] (§4.2).
CONTROL_DT = 0.1
#: Time budget [s] of OMPL's path simplifier per planned segment.
SIMPLIFY_TIME = 2.0
#: BiTRRT's frontier threshold per unit of range: OMPL's defaults are 0.01 and 0.035 × the
#: space's maximum extent.  A range below the frontier threshold makes every extension a
#: "non-frontier" one, which frontier_node_ratio then throttles: with range = S0 and the
#: default threshold the tree barely grows (measured: no solution in 20 s on either
#: roadway experiment), so the threshold is scaled with the range, keeping OMPL's ratio.
BITRRT_FRONTIER_PER_RANGE = 0.01 / 0.035
#: The paper's α of eq (12) [1/mm].
PAPER_ALPHA_PER_MM = 0.8

RETIMERS = ("toppra", "quintic")



# -- the world ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class TaskWorld:
    """Robot, scene, checkers and key configurations of one problem."""

    problem: Problem
    robot: Robot
    scene: Scene
    free: CollisionChecker
    carried: CollisionChecker
    key: dict
    lever_arm: float
    carry_axis: tuple[float, float, float]

    def checker(self, attached: bool) -> CollisionChecker:
        return self.carried if attached else self.free

    def q(self, name: str) -> np.ndarray:
        return np.array(self.key[name].q, dtype=float)

    @property
    def step(self) -> float:
        """S0 in state units: the protocol's initial step over the lever arm."""
        return self.problem.benchmark.initial_step / self.lever_arm


def lever_arm(robot) -> float:
    """L [m]: joint 2's axis to the TCP at mid-stroke, √(a2² + d3_mid²) + d6 + tcp_offset."""
    dh = robot.spec.dh
    d3_mid = 0.5 * (robot.lower[2] + robot.upper[2]) + dh[2].d
    return math.hypot(dh[2].a, d3_mid) + dh[5].d + robot.tcp_offset


_WORLD: list = []


def build_world(problem: Problem) -> TaskWorld:
    """The world of ``problem`` (cached for the last problem object; key poses resolved).

    Raises
    ------
    SegmentError
        If a key pose of the task has no valid configuration (segment ``key pose <name>``).
    """
    if _WORLD and _WORLD[0][0] is problem:
        return _WORLD[0][1]
    robot = Robot(problem.robot, problem.pipe)
    scene = Scene.from_spec(problem.scene, problem.pipe)
    free = CollisionChecker(robot, scene, pipe_attached=False)
    carried = CollisionChecker(robot, scene, pipe_attached=True)
    key = {k.name: k for k in key_pose_configurations(problem, robot, free, carried)}
    for k in key.values():
        if k.q is None:
            raise SegmentError(f"key pose {k.name}", k.reason)
    world = TaskWorld(problem, robot, scene, free, carried, key, lever_arm(robot),
                      tuple(problem.task.carry_axis))
    _WORLD[:] = [(problem, world)]
    return world


def task_segments(world: TaskWorld) -> list[tuple[str, str, str, str, bool]]:
    """(name, kind, from, to, pipe attached) of the task, in order."""
    has_f = "f" in world.key
    segs = [("a1-c1", "straight", "a1", "c1", False),
            ("c2-a2", "straight", "c2", "a2", True)]
    if has_f:
        segs += [("a2-f", "planned", "a2", "f", True), ("f-d", "planned", "f", "d", True)]
    else:
        segs += [("a2-d", "planned", "a2", "d", True)]
    segs += [("d-e", "straight", "d", "e", True)]
    return segs


# -- helpers -----------------------------------------------------------------------------
def tcp_length(robot, Q: np.ndarray) -> float:
    """Length [m] of the TCP polyline through FK of the rows of ``Q``."""
    P = robot.fk_batch(np.atleast_2d(Q))[:, :3, 3]
    return float(np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1)))


# -- straight segments -------------------------------------------------------------------
def straight_segment(world: TaskWorld, name: str, q_start, q_goal, attached: bool
                     ) -> np.ndarray:
    """Joint waypoints of the TCP line q_start → q_goal at fixed orientation (module doc).

    Raises SegmentError if IK loses the line, the orientation differs, or a chord collides.
    """
    robot, checker = world.robot, world.checker(attached)
    T0, T1 = robot.fk(q_start), robot.fk(q_goal)
    R = T0[:3, :3]
    if np.linalg.norm(R - T1[:3, :3]) > 1e-6:
        raise SegmentError(name, "the two key poses differ in orientation; a straight segment "
                                 "keeps it fixed")
    p0, p1 = T0[:3, 3], T1[:3, 3]
    axis = np.asarray(world.carry_axis)

    def solve(t: float, q_ref: np.ndarray) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = p0 + t * (p1 - p0)
        sols = robot.ik(T, q_ref=q_ref)
        if not sols:
            raise SegmentError(name, f"no IK solution on the line at {100 * t:.0f}%")
        return sols[0]

    def ok(qa, qb, t_mid, q_mid) -> bool:
        mid = 0.5 * (qa + qb)
        if np.max(np.abs(q_mid - mid)) > 0.2:      # branch change: refine
            return False
        p = robot.fk(mid)[:3, 3]
        if np.linalg.norm(p - (p0 + t_mid * (p1 - p0))) > STRAIGHT_TCP_TOL:
            return False
        return not attached or pipe_tilt_batch(robot, mid[None], axis)[0] <= DENSIFY_TILT

    qa = np.asarray(q_start, dtype=float)
    qb = np.asarray(q_goal, dtype=float)
    pts = _bisect(0.0, 1.0, qa, qb, lambda t, qr: solve(t, qr), ok)
    if np.max(np.abs(pts[-1] - qb)) > 1e-6:
        raise SegmentError(name, "the line ends on another IK branch than the key pose")
    pts[-1] = qb
    _certify(name, checker, pts)
    return pts


def _bisect(t0: float, t1: float, q0: np.ndarray, q1: np.ndarray,
            solve: Callable[[float, np.ndarray], np.ndarray],
            ok: Callable[[np.ndarray, np.ndarray, float, np.ndarray], bool]) -> np.ndarray:
    """Points of a curve at parameters in [t0, t1], bisected until ``ok`` holds per chord."""
    out = [q0]
    stack = [(t0, t1, q0, q1, 0)]
    while stack:
        a, b, qa, qb, depth = stack.pop()
        m = 0.5 * (a + b)
        qm = solve(m, qa)
        if depth >= MAX_DEPTH or ok(qa, qb, m, qm):
            out.append(qb)
            continue
        stack.append((m, b, qm, qb, depth + 1))
        stack.append((a, m, qa, qm, depth + 1))
    return np.array(out)


def _certify(name: str, checker: CollisionChecker, pts: np.ndarray) -> None:
    for i in range(len(pts) - 1):
        if not checker.check_motion(pts[i], pts[i + 1]):
            raise SegmentError(name, f"joint chord {i} of {len(pts) - 1} is not collision-free "
                                     "(swept check)")


# -- planned segments --------------------------------------------------------------------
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


def make_segment_setup(world: TaskWorld, name: str, q_start, q_goal,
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
        carry = CarrySpace(world.robot, world.carry_axis, WristBranch.of(q_start))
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
    seg = SegmentSetup(ss, carry, start, goal, attached)
    ss._asdtrrt_segment = seg
    return seg


def planner_params_for(world: TaskWorld, planner: str, seg: SegmentSetup | None,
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
        wanted["alpha"] = PAPER_ALPHA_PER_MM * 1000.0 * world.lever_arm
        wanted["environment"] = make_environment(world, attached, seg)
    if seed is not None:
        wanted["seed"] = int(seed)
    return {k: v for k, v in wanted.items() if k in known}


def make_environment(world: TaskWorld, attached: bool, seg: SegmentSetup | None):
    """ArmEnvironment for the segment's space (reduced when attached)."""
    from asdtrrt_ompl.planners.arm_environment import ArmEnvironment

    if attached:
        carry = seg.carry
        return ArmEnvironment(world.robot, world.scene, True, length_scale=world.lever_arm,
                              state_to_q=carry.state_to_q, state_jacobian=carry.jacobian)
    return ArmEnvironment(world.robot, world.scene, False, length_scale=world.lever_arm)


@dataclass(frozen=True, eq=False)
class SegmentResult:
    """One segment of the task.

    Attributes
    ----------
    name, kind : str
        ``"a2-f"``…; ``"planned"`` or ``"straight"``.
    pipe_attached : bool
    waypoints : numpy.ndarray
        Certified joint polyline (K, 6).
    planning_time : float
        Solve time of the planner [s] (0 for straight segments).
    wall_time : float
        Everything for this segment (planning, simplification, densification, checks) [s].
    info : dict
        Per-segment facts for the summary.
    """

    name: str
    kind: str
    pipe_attached: bool
    waypoints: np.ndarray
    planning_time: float
    wall_time: float
    info: dict = field(default_factory=dict)


def simplify_states(seg: SegmentSetup, S: np.ndarray, time_budget: float = SIMPLIFY_TIME
                    ) -> tuple[np.ndarray, bool]:
    """OMPL's PathSimplifier on a copy; the input is kept if the result fails a re-check.

    Returns (states, simplified?).
    """
    import ompl.geometric as og

    si = seg.setup.getSpaceInformation()
    path = make_path(si, S)
    try:
        og.PathSimplifier(si).simplify(path, float(time_budget))
        out = path_values(path, S.shape[1])
    except Exception:  # noqa: BLE001 - keep what the planner returned
        return S, False
    if (len(out) < 2 or np.max(np.abs(out[0] - S[0])) > 1e-9
            or np.max(np.abs(out[-1] - S[-1])) > 1e-9 or not motions_valid(si, out)):
        return S, False
    return out, True


def densify_carried(world: TaskWorld, name: str, carry: CarrySpace, S: np.ndarray,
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
        pts = _bisect(0.0, 1.0, qa, qb, solve, ok)
        out.extend(pts[1:])
    pts = np.array(out)
    if certify:
        _certify(name, checker, pts)
    return pts


def plan_segment(world: TaskWorld, name: str, q_start, q_goal, attached: bool, config,
                 seed: int, time_limit: float, *, simplify: bool = True) -> SegmentResult:
    """Plan one segment with ``config`` (a PlannerConfig) and return its joint waypoints.

    Raises SegmentError when the planner finds no exact solution within ``time_limit``.
    """
    t_wall = time.perf_counter()
    seg = make_segment_setup(world, name, q_start, q_goal, attached)
    ss = seg.setup
    si = ss.getSpaceInformation()
    params = planner_params_for(world, config.planner, seg, attached, seed)
    from asdtrrt_ompl.planners.registry import planner_params as accepted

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
    S, simplified = simplify_states(seg, S_raw) if simplify else (S_raw, False)
    if attached:
        W = densify_carried(world, name, seg.carry, S)
    else:
        W = S.copy()
        _certify(name, world.free, W)
    W[0], W[-1] = np.asarray(q_start), seg.to_q(seg.goal)[0]
    info = {"planner": config.display_name, "status": str(status),
            "states_raw": int(len(S_raw)), "states_simplified": int(len(S)),
            "simplified": bool(simplified), "waypoints": int(len(W)),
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


# -- the whole task ----------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class TaskPlan:
    """The task's joined, retimed and checked trajectory."""

    trajectory: Trajectory
    segments: tuple[SegmentResult, ...]
    grasp_time: float
    v_limits: np.ndarray     # (2, 6): free phase, carried phase
    a_limits: np.ndarray
    retime: str
    checks: dict
    alternative: dict


@dataclass(frozen=True)
class TaskResult:
    """What ``bench.whole_task`` and ``plan_command`` read (see :func:`run_task`).

    Attributes
    ----------
    success : bool
    operation_time : float
        Duration of the final trajectory [s] (nan on failure).
    ee_path_length_mm : float
        TCP path length of the final trajectory [mm] (nan on failure).
    planning_time : float
        Sum of the planners' solve times over the planned segments [s].
    message : str
        Empty on success, else names the failed segment.
    failed_segment : str
    wall_time : float
        Everything, retiming and checks included [s].
    plan : TaskPlan or None
    """

    success: bool
    operation_time: float
    ee_path_length_mm: float
    planning_time: float
    message: str = ""
    failed_segment: str = ""
    wall_time: float = 0.0
    plan: TaskPlan | None = field(default=None, repr=False, compare=False)


def _retime(W: np.ndarray, v, a, method: str, valid) -> Trajectory:
    if method == "toppra":
        return retime_toppra(W, v, a, is_valid_config=valid, check_dt=0.01)
    return retime_quintic(W, v, a)


def _join(parts: Sequence[np.ndarray]) -> np.ndarray:
    out = [parts[0]]
    for p in parts[1:]:
        if np.max(np.abs(p[0] - out[-1][-1])) > 1e-6:
            raise ValueError("segments do not join")
        out.append(p[1:])
    return np.concatenate(out)


def retime_task(world: TaskWorld, segments: Sequence[SegmentResult], retime: str
                ) -> tuple[Trajectory, float, np.ndarray, np.ndarray, dict]:
    """Free and carried phases retimed and joined (module docstring, "Retiming")."""
    if retime not in RETIMERS:
        raise ValueError(f"retime must be one of {RETIMERS}, got {retime!r}")
    robot, axis = world.robot, np.asarray(world.carry_axis)
    mass = world.problem.pipe.mass
    v_free, a_free = robot.velocity_limits(0.0), robot.acceleration_limits(0.0)
    v_car, a_car = robot.velocity_limits(mass), robot.acceleration_limits(mass)
    W_free = _join([s.waypoints for s in segments if not s.pipe_attached])
    W_car = _join([s.waypoints for s in segments if s.pipe_attached])

    def valid_carried(q) -> bool:
        return world.carried.is_valid(q) and \
            pipe_tilt_batch(robot, q[None], axis)[0] <= RETIME_TILT

    t0 = time.perf_counter()
    free = _retime(W_free, v_free, a_free, retime, world.free.is_valid)
    carried = _retime(W_car, v_car, a_car, retime, valid_carried)
    traj = concatenate([free, carried])
    info = {"retime_time_s": time.perf_counter() - t0, "repairs": int(traj.repairs),
            "waypoints_free": int(len(W_free)), "waypoints_carried": int(len(W_car))}
    other = "quintic" if retime == "toppra" else "toppra"
    try:
        alt = concatenate([_retime(W_free, v_free, a_free, other, world.free.is_valid),
                           _retime(W_car, v_car, a_car, other, valid_carried)])
        info["alternative"] = {"retime": other, "duration_s": alt.duration}
    except RetimingError as exc:
        info["alternative"] = {"retime": other, "error": str(exc)}
    return traj, float(free.duration), np.stack([v_free, v_car]), np.stack([a_free, a_car]), info


def check_trajectory(world: TaskWorld, traj: Trajectory, grasp_time: float,
                     v_limits: np.ndarray, a_limits: np.ndarray) -> dict:
    """Independent dense re-check of the final trajectory (module docstring)."""
    robot, axis = world.robot, np.asarray(world.carry_axis)
    T = traj.duration
    times = np.append(np.arange(0.0, T, RECHECK_DT), T)
    q, _, _ = traj.sample(times)
    carried = times >= grasp_time - 1e-9
    free_part = times <= grasp_time + 1e-9
    collisions = []
    for t, qi, c, f in zip(times, q, carried, free_part, strict=True):
        if (c and not world.carried.is_valid(qi)) or (f and not world.free.is_valid(qi)):
            collisions.append(float(t))
    tilt = pipe_tilt_batch(robot, q[carried], axis) if carried.any() else np.zeros(1)
    vr, ar = limit_ratios(traj, v_limits, a_limits, dt=RATIO_DT)
    ct = np.append(np.arange(0.0, T, CLEARANCE_DT), T)
    qc, _, _ = traj.sample(ct)
    clear = [world.checker(t >= grasp_time - 1e-9).clearance(qi) for t, qi in zip(ct, qc,
                                                                                strict=True)]
    _, qd0, _ = traj.sample(np.array([0.0, grasp_time, T]))
    dense = np.append(np.arange(0.0, T, RECHECK_DT), T)
    ee_len = tcp_length(robot, traj.sample(dense)[0])
    return {
        "collision_free": not collisions,
        "collision_times_s": collisions[:10],
        "max_pipe_tilt_deg": float(np.degrees(tilt.max())),
        "max_velocity_ratio": vr,
        "max_acceleration_ratio": ar,
        "min_clearance_m": float(min(clear)),
        "rest_speed_at_start_grasp_release": [float(np.max(np.abs(v))) for v in qd0],
        "ee_path_length_mm": ee_len / MM,
        "recheck_dt_s": RECHECK_DT, "ratio_dt_s": RATIO_DT, "clearance_dt_s": CLEARANCE_DT,
    }


def plan_task(world: TaskWorld, config, seed: int, time_limit: float, retime: str = "toppra",
              report: Callable[[str], None] | None = None) -> TaskPlan:
    """Plan every segment, retime, re-check.  Raises SegmentError naming a failed segment."""
    segments = []
    q_prev = None
    for index, (name, kind, a, b, attached) in enumerate(task_segments(world)):
        t0 = time.perf_counter()
        q_start = world.q(a) if q_prev is None else q_prev
        q_goal = world.q(b)
        if kind == "straight":
            W = straight_segment(world, name, q_start, q_goal, attached)
            res = SegmentResult(name, kind, attached, W, 0.0, time.perf_counter() - t0,
                                {"waypoints": int(len(W))})
        else:
            res = plan_segment(world, name, q_start, q_goal, attached, config,
                               derive_seed(seed, "task segment", index), time_limit)
        res.info["tcp_length_mm"] = tcp_length(world.robot, res.waypoints) / MM
        segments.append(res)
        q_prev = res.waypoints[-1]
        if report is not None:
            extra = (f", planner {res.planning_time:.2f} s, {res.info['states_raw']} -> "
                     f"{res.info['states_simplified']} states" if kind == "planned" else "")
            report(f"segment {name} ({kind}, pipe {'attached' if attached else 'free'}): "
                   f"{len(res.waypoints)} waypoints{extra}, "
                   f"{res.info['tcp_length_mm']:.0f} mm TCP, {res.wall_time:.2f} s")
    try:
        traj, t_grasp, vl, al, info = retime_task(world, segments, retime)
    except RetimingError as exc:
        raise SegmentError("retiming", str(exc)) from None
    checks = check_trajectory(world, traj, t_grasp, vl, al)
    checks.update({k: v for k, v in info.items() if k != "alternative"})
    if report is not None:
        report(f"retimed ({retime}): {traj.duration:.2f} s, tilt "
               f"{checks['max_pipe_tilt_deg']:.3f} deg, ratios v {checks['max_velocity_ratio']:.4f}"
               f" a {checks['max_acceleration_ratio']:.4f}, "
               f"{'no collision' if checks['collision_free'] else 'COLLISION'}")
    return TaskPlan(traj, tuple(segments), t_grasp, vl, al, retime, checks,
                    info.get("alternative", {}))


def run_task(problem: Problem, config, seed: int, time_limit: float | None = None,
             retime: str = "toppra", report: Callable[[str], None] | None = None
             ) -> TaskResult:
    """The whole task with one planner configuration (the code path of ``plan_command``).

    Parameters
    ----------
    problem : Problem
    config : PlannerConfig (or anything with ``planner``, ``display_name``, ``make(si, **kw)``)
    seed : int
        Seeds the planners (per segment) and OMPL's global RNG (first call in a process).
    time_limit : float, optional
        Per planned segment [s]; default the problem's benchmark time limit.
    retime : ``"toppra"`` | ``"quintic"``
    """
    t0 = time.perf_counter()
    # OMPL's global RNG (stock planners draw from it) takes seeds in 1..2**31-2.
    seed_global_rng(int(seed) % (2**31 - 2) + 1)
    limit = problem.benchmark.time_limit if time_limit is None else float(time_limit)
    try:
        world = build_world(problem)
        plan = plan_task(world, config, seed, limit, retime, report)
    except SegmentError as exc:
        return TaskResult(False, math.nan, math.nan, 0.0, str(exc), exc.segment,
                          time.perf_counter() - t0)
    planning = sum(s.planning_time for s in plan.segments)
    ok = plan.checks["collision_free"] and plan.checks["max_pipe_tilt_deg"] <= math.degrees(
        MAX_TILT) + 1e-9
    message = "" if ok else "the final trajectory failed the dense re-check"
    return TaskResult(ok, plan.trajectory.duration, plan.checks["ee_path_length_mm"], planning,
                      message, "" if ok else "re-check", time.perf_counter() - t0, plan)


# -- the command -------------------------------------------------------------------------
def find_planner_config(name: str, directory: Path | None = None):
    """The planner file whose display name is ``name`` (else a bare config of that planner)."""
    from asdtrrt_ompl.planners.configs import (
        PlannerConfig,
        default_planner_dir,
        load_planner_configs,
    )

    directory = directory or default_planner_dir()
    if directory.is_dir():
        for c in load_planner_configs(directory):
            if c.display_name == name:
                return c
        for c in load_planner_configs(directory):
            if c.planner == name and c.display_name == c.planner:
                return c
    return PlannerConfig(display_name=name, planner=name)


def summary_dict(result: TaskResult, config, retime: str, seed: int, time_limit: float,
                 world: TaskWorld) -> dict:
    plan = result.plan
    c = plan.checks
    duration = plan.trajectory.duration
    segs = []
    for s in plan.segments:
        segs.append({"name": s.name, "kind": s.kind, "pipe_attached": s.pipe_attached,
                     "planning_time_s": s.planning_time, "wall_time_s": s.wall_time,
                     **s.info})
    alt = plan.alternative.get("duration_s")
    tilt_ok = c["max_pipe_tilt_deg"] <= math.degrees(MAX_TILT)
    targets = {
        "duration_s <= 0.5 x 142 s": {"value": duration, "bound": 0.5 * PAPER_OPERATION_TIME_S,
                                      "pass": duration <= 0.5 * PAPER_OPERATION_TIME_S},
        "ee_path_length_mm <= 6280": {"value": c["ee_path_length_mm"],
                                      "bound": PAPER_EE_PATH_MM,
                                      "pass": c["ee_path_length_mm"] <= PAPER_EE_PATH_MM},
        "max_pipe_tilt_deg <= 0.5": {"value": c["max_pipe_tilt_deg"], "bound": 0.5,
                                     "pass": tilt_ok},
    }
    if retime == "toppra" and alt:
        targets["duration_s <= 0.8 x quintic (same path)"] = {
            "value": duration, "bound": 0.8 * alt, "pass": duration <= 0.8 * alt}
    return {
        "problem": str(world.problem.file.name), "planner": config.display_name,
        "planner_algorithm": config.planner, "retime": retime, "seed": seed,
        "time_limit_per_segment_s": time_limit,
        "planning_time_s": result.planning_time, "wall_time_s": result.wall_time,
        "ee_path_length_mm": c["ee_path_length_mm"], "duration_s": duration,
        "grasp_time_s": plan.grasp_time,
        "max_velocity_ratio": c["max_velocity_ratio"],
        "max_acceleration_ratio": c["max_acceleration_ratio"],
        "max_pipe_tilt_deg": c["max_pipe_tilt_deg"], "min_clearance_m": c["min_clearance_m"],
        "collision_free": c["collision_free"], "checks": c,
        "alternative_retime": plan.alternative,
        "limits": {"free_phase": {"v": plan.v_limits[0].tolist(), "a": plan.a_limits[0].tolist()},
                   "carried_phase": {"v": plan.v_limits[1].tolist(),
                                     "a": plan.a_limits[1].tolist()},
                   "pipe_mass_kg": world.problem.pipe.mass,
                   "payload_capacity_kg": world.problem.robot.payload_capacity,
                   "derating_eq22": 1 - world.problem.pipe.mass
                   / world.problem.robot.payload_capacity},
        "planner_step": {"initial_step_m": world.problem.benchmark.initial_step,
                         "lever_arm_m": world.lever_arm, "range_state_units": world.step},
        "segments": segs, "targets": targets,
    }


def write_outputs(out_dir: Path, result: TaskResult, world: TaskWorld, summary: dict) -> None:
    """trajectory.csv, summary.json and the pictures into ``out_dir`` (must exist)."""
    from asdtrrt_ompl.outputs.task_plots import plot_key_poses
    from asdtrrt_ompl.outputs.trajectory_io import (
        plot_ee_path_3d,
        plot_joint_curves,
        write_trajectory_csv,
    )

    plan = result.plan
    traj, robot = plan.trajectory, world.robot
    times, q, qd, qdd = traj.sample_uniform(CONTROL_DT)
    ee = robot.fk_batch(q)[:, :3, 3]
    attached = times >= plan.grasp_time - 1e-9
    write_trajectory_csv(out_dir / "trajectory.csv", times, q, qd, qdd, ee, attached)
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    tf = np.append(np.arange(0.0, traj.duration, 0.02), traj.duration)
    qf, qdf, qddf = traj.sample(tf)
    att_f = tf >= plan.grasp_time - 1e-9
    vl = np.where(att_f[:, None], plan.v_limits[1], plan.v_limits[0])
    al = np.where(att_f[:, None], plan.a_limits[1], plan.a_limits[0])
    events = {"grasp": plan.grasp_time}
    knots = _segment_end_times(plan)
    for name, t in knots.items():
        events[name] = t
    plot_joint_curves(tf, qf, qdf, qddf, robot.joint_types, vl, al,
                      out_dir / "joint_curves.png", events=events,
                      title=f"{summary['planner']} + {summary['retime']}: joint curves (Fig 17)")
    key_points = {n: robot.fk(world.q(n))[:3, 3] for n in ("a1", "c1", "f", "d", "e")
                  if n in world.key}
    plot_ee_path_3d(robot.fk_batch(qf)[:, :3, 3], key_points, out_dir / "ee_path_3d.png",
                    pipe_attached=att_f,
                    title=f"end-effector path, {summary['ee_path_length_mm']:.0f} mm (Fig 20)")
    poses = [(n, world.q(n), world.key[n].pipe_attached)
             for n in ("a1", "c1", "a2", "f", "d", "e") if n in world.key]
    plot_key_poses(world, poses, out_dir / "key_poses.png", path=robot.fk_batch(qf)[:, :3, 3])


def _segment_end_times(plan: TaskPlan) -> dict:
    """Arrival time at each segment's end key pose (from the retimed knot times)."""
    kt = plan.trajectory.knot_times
    free = [s for s in plan.segments if not s.pipe_attached]
    n_free = sum(len(s.waypoints) - 1 for s in free) + 1
    out = {}
    for attached, base in ((False, 0), (True, n_free)):
        idx = base - 1
        first = True
        for s in plan.segments:
            if s.pipe_attached != attached:
                continue
            idx += len(s.waypoints) if first else len(s.waypoints) - 1
            first = False
            end = s.name.split("-")[1]
            if end != "c1" and idx < len(kt):
                out[end] = float(kt[idx])
    out["release"] = plan.trajectory.duration
    return out


def plan_command(args) -> int:
    """``python -m asdtrrt_ompl plan PROBLEM [--planner] [--retime] [--seed] [--time] --out``.

    Writes into a temporary directory beside ``--out`` and renames it at the end, so a
    failure leaves no output directory.  Exit 0 on success, 1 when a segment fails (the
    message names it) or the final trajectory fails its re-check.
    """
    from asdtrrt_ompl.cli.main import CommandError

    problem = load_problem(args.problem)
    retime = getattr(args, "retime", "toppra")
    seed = int(getattr(args, "seed", 1))
    limit = problem.benchmark.time_limit if getattr(args, "time", None) is None else \
        float(args.time)
    config = find_planner_config(args.planner)
    out = Path(args.out)

    def report(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    report(f"plan {problem.name}: planner {config.display_name}, retime {retime}, seed {seed}, "
           f"{limit:g} s per segment")
    result = run_task(problem, config, seed, limit, retime, report)
    if not result.success:
        raise CommandError(result.message)
    world = build_world(problem)
    summary = summary_dict(result, config, retime, seed, limit, world)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    try:
        write_outputs(tmp, result, world, summary)
        (tmp / "command.txt").write_text(
            f"python -m asdtrrt_ompl plan {args.problem} --planner {args.planner} "
            f"--retime {retime} --seed {seed}"
            + (f" --time {args.time:g}" if getattr(args, "time", None) is not None else "")
            + f" --out {args.out}\n")
        if out.exists():
            old = out.with_name(f".{out.name}.old-{os.getpid()}")
            out.rename(old)
            tmp.rename(out)
            shutil.rmtree(old, ignore_errors=True)
        else:
            tmp.rename(out)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    print(f"wrote {out}: duration {summary['duration_s']:.2f} s, EE path "
          f"{summary['ee_path_length_mm']:.0f} mm, tilt {summary['max_pipe_tilt_deg']:.3f} deg, "
          f"planning {summary['planning_time_s']:.2f} s")
    return 0


__all__ = ["SegmentError", "TaskResult", "TaskWorld", "build_world", "lever_arm",
           "plan_command", "plan_task", "run_task", "task_segments"]
