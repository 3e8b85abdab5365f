"""AS-DTRRT as an OMPL planner: solves, is valid, repeatable, honours ptc, crashes safely."""

from __future__ import annotations

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.tools as ot
import ompl.util as ou
import pytest
from counted_stop import assert_stops_searching

from asdtrrt_ompl import ASDTRRT
from asdtrrt_ompl.errors import PlannerParamError
from asdtrrt_ompl.planners.asdtrrt import STEP_HIST_EDGES
from asdtrrt_ompl.planners.environment import (
    ClearanceEnvironment,
    NoEnvironment,
    PointCloudEnvironment,
    repulsive_magnitude,
)
from asdtrrt_ompl.planners.environment import query as env_query
from asdtrrt_ompl.planners.params import declare, switch
from asdtrrt_ompl.planners.registry import make_planner

ou.setLogLevel(ou.LOG_WARN)
_ALIVE: list = []  # Python checkers handed to C++ must outlive their setups
EXACT = "6"  # ompl::base::PlannerStatus::EXACT_SOLUTION in the log's status ENUM
CRASH = "7"  # ompl::base::PlannerStatus::CRASH


class BallChecker(ob.StateValidityChecker):
    """Unit box [0, 1]^D with spherical obstacles; clearance = signed distance."""

    def __init__(self, si, centres, radii):
        super().__init__(si)
        self.centres, self.radii = np.asarray(centres, float), np.asarray(radii, float)
        self.dim = self.centres.shape[1]

    def _x(self, s):
        return np.array([s[i] for i in range(self.dim)])

    def isValid(self, s):  # noqa: N802
        return bool(self.clearance(s) > 0)

    def clearance(self, s):
        return float(np.min(np.linalg.norm(self.centres - self._x(s), axis=1) - self.radii))


def make_problem(dim, centres, radii, start, goal, resolution=0.005):
    space = ob.RealVectorStateSpace(dim)
    space.setBounds(0.0, 1.0)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    checker = BallChecker(si, centres, radii)
    _ALIVE.append(checker)
    ss.setStateValidityChecker(checker)
    si.setStateValidityCheckingResolution(resolution)
    s, g = space.allocState(), space.allocState()
    for i in range(dim):
        s[i], g[i] = start[i], goal[i]
    ss.setStartAndGoalStates(s, g)
    return ss, checker


def sphere_cloud(centres, radii, n=60, seed=0):
    """Points on the obstacle surfaces (a fixed-seed 'scan')."""
    rng = np.random.default_rng(seed)
    pts = []
    for c, r in zip(centres, radii, strict=True):
        v = rng.normal(size=(n, len(c)))
        pts.append(c + r * v / np.linalg.norm(v, axis=1, keepdims=True))
    return np.concatenate(pts)


def point_problem(dim):
    """A ball squarely across the diagonal, plus smaller ones: the straight line is blocked."""
    centres = [[0.5] * dim, [0.25] + [0.7] * (dim - 1), [0.75] + [0.3] * (dim - 1)]
    radii = [0.22, 0.1, 0.1]
    ss, checker = make_problem(dim, centres, radii, [0.1] * dim, [0.9] * dim)
    env = PointCloudEnvironment(sphere_cloud(np.array(centres), radii), cell=0.1)
    return ss, env


def random_boxes_6d(seed=7):
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0.2, 0.8, size=(12, 6))
    centres[0] = 0.5  # always one across the straight line
    radii = np.full(12, 0.18)
    radii[0] = 0.3
    start, goal = np.full(6, 0.05), np.full(6, 0.95)
    keep = (np.linalg.norm(centres - start, axis=1) > radii + 0.05) & (
        np.linalg.norm(centres - goal, axis=1) > radii + 0.05
    )
    return make_problem(6, centres[keep], radii[keep], start, goal, resolution=0.01)


def assert_valid_path(ss, planner=None):
    si = ss.getSpaceInformation()
    path = ss.getSolutionPath()
    n = path.getStateCount()
    assert n >= 2
    states = [path.getState(i) for i in range(n)]
    for a, b in zip(states, states[1:], strict=False):
        assert si.checkMotion(a, b)
    assert path.check()
    assert ss.getProblemDefinition().getGoal().isSatisfied(states[-1])
    if planner is not None:
        got = np.array([[s[i] for i in range(si.getStateDimension())] for s in states])
        np.testing.assert_allclose(got, planner.last_solve.path)
        assert not si.checkMotion(states[0], states[-1]) or n == 2


@pytest.mark.parametrize("dim", [2, 3])
def test_solves_point_problems_with_point_cloud(dim):
    ss, env = point_problem(dim)
    planner = ASDTRRT(ss.getSpaceInformation(), seed=11, environment=env)
    ss.setPlanner(planner)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert ss.haveExactSolutionPath()
    assert_valid_path(ss, planner)
    c = planner.counters
    assert c["start tree size"] == len(planner.last_solve.start_tree) >= 1
    assert c["goal tree size"] == len(planner.last_solve.goal_tree) >= 1
    assert c["collision checks"] == c["validity checks"] + c["motion checks"] > 0
    n_bins = len(STEP_HIST_EDGES) - 1
    steps = planner.last_solve.step_sizes
    assert sum(c[f"step hist {i}"] for i in range(n_bins)) == c["steps"] == len(steps)
    # eq (10): every step lies in (0, 2 S0]
    assert 0 < min(steps) and max(steps) <= 2 * c["S0"] + 1e-9
    edges = planner.last_solve.start_tree.edges()
    assert edges.shape[1:] == (2, dim)


def test_solves_6d_random_obstacles_with_clearance_environment():
    ss, _ = random_boxes_6d()
    si = ss.getSpaceInformation()
    env = ClearanceEnvironment(si, h=1e-3)
    planner = ASDTRRT(si, seed=5, environment=env)
    ss.setPlanner(planner)
    assert ss.solve(10.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert_valid_path(ss, planner)
    assert env.calls > 0


@pytest.mark.slow
def test_in_ompl_benchmark_2d_3d_6d():
    for ss, env in (point_problem(2), point_problem(3), (random_boxes_6d()[0], None)):
        b = ot.Benchmark(ss, "asdtrrt-test")
        b.addPlanner(ASDTRRT(ss.getSpaceInformation(), seed=3, environment=env))
        req = ot.Request(5.0, 4096.0, 3)
        req.displayProgress = False
        req.saveConsoleOutput = False
        b.benchmark(req)
        (pe,) = b.getRecordedExperimentData().planners
        assert pe.name == "geometric_ASDTRRT"
        runs = [r.to_dict() for r in pe.runs]
        assert len(runs) == 3
        assert all(r["status ENUM"] == EXACT and r["correct solution BOOLEAN"] == "1" for r in runs)


def test_same_seed_same_path_and_other_seed_differs():
    paths = []
    for seed in (42, 42, 43):
        ss, env = point_problem(2)
        planner = ASDTRRT(ss.getSpaceInformation(), seed=seed, environment=env)
        ss.setPlanner(planner)
        assert ss.solve(5.0)
        paths.append((planner.last_solve.raw_path.copy(), planner.counters["iterations"]))
    np.testing.assert_array_equal(paths[0][0], paths[1][0])
    assert paths[0][1] == paths[1][1]
    assert paths[0][0].shape != paths[2][0].shape or not np.array_equal(paths[0][0], paths[2][0])


def walled_goal_problem():
    """The goal sits inside a closed shell: impossible, but start and goal are valid."""

    class Shell(ob.StateValidityChecker):
        def isValid(self, s):  # noqa: N802
            r = np.hypot(s[0] - 0.7, s[1] - 0.7)
            return bool(not 0.1 <= r <= 0.15)

    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 1.0)
    ss = og.SimpleSetup(space)
    checker = Shell(ss.getSpaceInformation())
    _ALIVE.append(checker)
    ss.setStateValidityChecker(checker)
    s, g = space.allocState(), space.allocState()
    s[0], s[1], g[0], g[1] = 0.1, 0.1, 0.7, 0.7
    ss.setStartAndGoalStates(s, g)
    return ss


def test_ptc_honoured_on_impossible_problem():
    ss = walled_goal_problem()
    assert_stops_searching(ss, ASDTRRT(ss.getSpaceInformation(), seed=1))
    assert not ss.haveSolutionPath()  # not even an approximate one


def test_max_iterations_gives_timeout_not_fake():
    ss = walled_goal_problem()
    planner = ASDTRRT(ss.getSpaceInformation(), seed=1, max_iterations=50)
    ss.setPlanner(planner)
    assert ss.solve(5.0) == ob.PlannerStatus.TIMEOUT
    assert planner.counters["iterations"] == 50
    assert planner.counters["iteration limit"] == 1
    assert not ss.haveSolutionPath()


class ExplodingEnvironment(NoEnvironment):
    def repulsion(self, x, phi_rep, d0):
        raise RuntimeError("sensor offline")


def test_environment_exception_is_crash_and_benchmark_carries_on():
    ss, _ = point_problem(2)
    si = ss.getSpaceInformation()
    bad = ASDTRRT(si, seed=1, environment=ExplodingEnvironment(), name="ASDTRRT-bad")
    ss.setPlanner(bad)
    assert ss.solve(1.0) == ob.PlannerStatus.CRASH
    assert "sensor offline" in bad.last_error

    b = ot.Benchmark(ss, "crash-test")
    b.addPlanner(ASDTRRT(si, seed=1, environment=ExplodingEnvironment(), name="ASDTRRT-bad"))
    b.addPlanner(ASDTRRT(si, seed=2))
    req = ot.Request(2.0, 4096.0, 2)
    req.displayProgress = False
    req.saveConsoleOutput = False
    b.benchmark(req)
    bad_pe, good_pe = b.getRecordedExperimentData().planners
    assert [r.to_dict()["status ENUM"] for r in bad_pe.runs] == [CRASH, CRASH]
    assert [r.to_dict()["status ENUM"] for r in good_pe.runs] == [EXACT, EXACT]


def test_ablation_all_off_is_a_plain_dual_tree_rrt():
    ss, env = point_problem(2)
    planner = ASDTRRT(ss.getSpaceInformation(), seed=9, apf=False, adaptive_step=False,
                      shrink_retry=False, environment=env)
    ss.setPlanner(planner)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert_valid_path(ss, planner)
    c = planner.counters
    assert c["environment queries"] == 0 and c["shrink retries"] == 0
    assert max(planner.last_solve.step_sizes) <= c["S0"] + 1e-9


def test_fixed_step_and_shrink_retry_are_separate_switches():
    """adaptive_step=False fixes the step (eqs (10)-(12) off) but keeps §3.1.2's retry."""
    ss, env = point_problem(2)
    fixed = ASDTRRT(ss.getSpaceInformation(), seed=9, adaptive_step=False, environment=env)
    ss.setPlanner(fixed)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert fixed.counters["shrink retries"] > 0
    assert max(fixed.last_solve.step_sizes) <= fixed.counters["S0"] + 1e-9
    ss2, env2 = point_problem(2)
    no_retry = ASDTRRT(ss2.getSpaceInformation(), seed=9, shrink_retry=False, environment=env2)
    ss2.setPlanner(no_retry)
    assert ss2.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert no_retry.counters["shrink retries"] == 0
    # the adaptive step still acts
    assert max(no_retry.last_solve.step_sizes) > no_retry.counters["S0"]


def test_rho_forms_and_the_query_scaled_alpha():
    """alpha = 0 resolves to ln(10)/D from the query; the two forms of eq (12) differ."""
    import math

    lengths = {}
    for form in ("printed", "prose"):
        ss, env = point_problem(2)
        p = ASDTRRT(ss.getSpaceInformation(), seed=4, rho_form=form, environment=env)
        ss.setPlanner(p)
        assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
        assert_valid_path(ss, p)
        start = np.array([ss.getSolutionPath().getState(0)[i] for i in range(2)])
        goal = p.last_solve.raw_path[-1]
        assert p.counters["alpha"] == pytest.approx(math.log(10) / np.linalg.norm(goal - start))
        assert p.parameter_values()["alpha"] == pytest.approx(p.counters["alpha"])
        lengths[form] = p.counters["step mean"]
    assert lengths["printed"] != lengths["prose"]
    with pytest.raises(ValueError, match="rho_form"):
        ASDTRRT(point_problem(2)[0].getSpaceInformation(), rho_form="both")


def test_adaptive_step_range_and_shrinks():
    ss, env = point_problem(2)
    planner = ASDTRRT(ss.getSpaceInformation(), seed=9, environment=env)
    ss.setPlanner(planner)
    assert ss.solve(5.0)
    c = planner.counters
    assert c["environment queries"] > 0
    assert max(planner.last_solve.step_sizes) > 1.2 * c["S0"]  # open space: delta * rho near 1
    assert c["shrink retries"] > 0  # the blocked-step retry of §3.1.2 happened


class BallGoal(ob.GoalSampleableRegion):
    """Goal region: a disc, sampled from its own fixed-seed RNG."""

    def __init__(self, si, centre, radius):
        super().__init__(si)
        self.setThreshold(radius)
        self.centre, self.radius = np.asarray(centre), radius
        self.rng = ou.RNG(5)

    def distanceGoal(self, s):  # noqa: N802
        return float(np.hypot(s[0] - self.centre[0], s[1] - self.centre[1]))

    def sampleGoal(self, s):  # noqa: N802
        r, t = self.radius * 0.9 * self.rng.uniform01() ** 0.5, self.rng.uniformReal(0, 6.283)
        s[0], s[1] = self.centre[0] + r * np.cos(t), self.centre[1] + r * np.sin(t)

    def maxSampleCount(self):  # noqa: N802
        return 1000


def test_goal_sampleable_region():
    ss, env = point_problem(2)
    si = ss.getSpaceInformation()
    goal = BallGoal(si, [0.9, 0.9], 0.05)
    _ALIVE.append(goal)
    ss.setGoal(goal)
    planner = ASDTRRT(si, seed=4, environment=env)
    ss.setPlanner(planner)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert_valid_path(ss)
    assert planner.counters["goal states"] >= 1


def test_keyword_parameters_are_attributes_and_checked():
    ss, _ = point_problem(2)
    si = ss.getSpaceInformation()
    p = ASDTRRT(si, seed=1, alpha=0.5, phi_att=0.3, goal_bias=0.1, name="X")
    assert (p.alpha, p.phi_att, p.goal_bias, p.getName()) == (0.5, 0.3, 0.1, "X")
    assert p.parameter_values()["step_size"] == pytest.approx(0.1 * np.sqrt(2))
    assert ASDTRRT(si).alpha == 0.0  # 0: scaled to the query at solve
    for bad in ({"shrink": 1.0}, {"goal_bias": 2.0}, {"d_obs": 0.0}, {"step_size": -1.0},
                {"step_size": float("nan")}, {"alpha": float("nan")}, {"alpha": float("inf")},
                {"max_iterations": 1.5}, {"apf": "yes"}, {"attract_to": "goal"}):
        with pytest.raises(ValueError):
            ASDTRRT(si, **bad)


def test_point_cloud_environment_matches_brute_force():
    rng = np.random.default_rng(0)
    pts = rng.uniform(0, 10, size=(500, 3))
    env = PointCloudEnvironment(pts, cell=1.5)
    for x in rng.uniform(0, 10, size=(20, 3)):
        d = np.linalg.norm(pts - x, axis=1)
        assert env.obstacle_count(x, 2.0) == np.count_nonzero(d <= 2.0)
        inside = d <= 1.0
        expect = np.zeros(3)
        if inside.any():
            mag = repulsive_magnitude(d[inside], 0.5, 1.0)
            expect = ((x - pts[inside]) / d[inside, None] * mag[:, None]).mean(axis=0)
        np.testing.assert_allclose(env.repulsion(x, 0.5, 1.0), expect, atol=1e-12)


def test_repulsion_points_away_and_vanishes_beyond_d0():
    env = PointCloudEnvironment([[0.0, 0.0]], cell=1.0)
    f = env.repulsion(np.array([0.3, 0.0]), 1.0, 1.0)
    assert f[0] > 0 and f[1] == 0
    assert np.all(env.repulsion(np.array([1.5, 0.0]), 1.0, 1.0) == 0)
    assert repulsive_magnitude(0.5, 1.0, 1.0) == pytest.approx(4.0)


def test_clearance_environment_gradient_direction():
    ss, _ = make_problem(2, [[0.5, 0.5]], [0.2], [0.1, 0.1], [0.9, 0.9])
    env = ClearanceEnvironment(ss.getSpaceInformation(), h=1e-4)
    f = env.repulsion(np.array([0.75, 0.5]), 1.0, 0.1)
    # forward differences: the sideways error is about h / (2 r) of the push
    assert f[0] > 0 and abs(f[1]) < 1e-3 * abs(f[0])
    assert np.all(env.repulsion(np.array([0.1, 0.1]), 1.0, 0.05) == 0)
    assert env.obstacle_count(np.array([0.1, 0.1]), 0.05) == 0


# -- the guidance, step and corner cutting as the module docstring describes them ---------
class RecordingMotionValidator(ob.MotionValidator):
    """A Python validator (as the arm's swept check will be) that records every motion."""

    def __init__(self, si, checker, resolution):
        super().__init__(si)
        self.checker, self.resolution, self.calls = checker, resolution, []
        self.dim = si.getStateDimension()

    def checkMotion(self, s1, s2):  # noqa: N802
        a = np.array([s1[i] for i in range(self.dim)])
        b = np.array([s2[i] for i in range(self.dim)])
        self.calls.append((tuple(a), tuple(b)))
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / self.resolution)))
        for t in np.linspace(0.0, 1.0, n + 1)[1:]:
            if self.checker.clearance_at(a + t * (b - a)) <= 0:
                return False
        return True


class ArrayBallChecker(BallChecker):
    def clearance_at(self, x):
        return float(np.min(np.linalg.norm(self.centres - x, axis=1) - self.radii))


def test_no_motion_is_checked_twice_and_path_is_valid_under_a_python_validator():
    centres, radii = [[0.5, 0.5], [0.25, 0.7], [0.75, 0.3]], [0.22, 0.1, 0.1]
    ss, _ = make_problem(2, centres, radii, [0.1, 0.1], [0.9, 0.9])
    si = ss.getSpaceInformation()
    checker = ArrayBallChecker(si, centres, radii)
    _ALIVE.append(checker)
    ss.setStateValidityChecker(checker)
    mv = RecordingMotionValidator(si, checker, 0.005)
    _ALIVE.append(mv)
    si.setMotionValidator(mv)
    env = PointCloudEnvironment(sphere_cloud(np.array(centres), radii), cell=0.1)
    planner = ASDTRRT(si, seed=21, environment=env, clearance_lipschitz=1.0)
    ss.setPlanner(planner)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert_valid_path(ss, planner)
    c = planner.counters
    # lazy: the search and the cutting decided by the clearance certificate (the checker's
    # clearance is a signed distance in the state's units: 1-Lipschitz, as stated), the
    # returned motions were certified by the validator
    # (the calls after those are assert_valid_path's)
    assert c["clearance certificate"] == 1.0
    planner_calls = mv.calls[: int(c["full motion checks"])]
    unordered = [frozenset(m) for m in planner_calls]
    assert len(unordered) == len(set(unordered)) > 0, "a motion was checked twice"
    assert (c["search motion checks"] + c["cut motion checks"] + c["full motion checks"]
            == c["motion checks"])


def _length(pts):
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())


def test_corner_cuts_shorten_beyond_cuts_between_tree_nodes():
    """Rounds of cuts at the corners beat cutting only between tree nodes (same search)."""
    ratios = []
    for seed in range(1, 7):
        lengths = {}
        for rounds in (0, 3):
            ss, env = point_problem(2)
            planner = ASDTRRT(
                ss.getSpaceInformation(), seed=seed, environment=env, cut_rounds=rounds
            )
            ss.setPlanner(planner)
            assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
            assert_valid_path(ss, planner)
            assert _length(planner.last_solve.path) <= _length(planner.last_solve.raw_path) + 1e-9
            lengths[rounds] = (_length(planner.last_solve.path), planner.last_solve.raw_path.copy())
        np.testing.assert_array_equal(lengths[0][1], lengths[3][1])  # same search
        assert lengths[3][0] <= lengths[0][0] + 1e-9
        ratios.append(lengths[3][0] / lengths[0][0])
    assert np.median(ratios) < 0.99


class ConstantPushEnvironment(NoEnvironment):
    """eq (8) gone wild: an enormous repulsion straight back toward the start everywhere."""

    def repulsion(self, x, phi_rep, d0):
        return -1e6 * np.ones(len(x))


def test_repulsion_is_capped_so_it_cannot_stop_the_search():
    ss, _ = point_problem(2)
    si = ss.getSpaceInformation()
    capped = ASDTRRT(si, seed=3, environment=ConstantPushEnvironment(), max_iterations=3000)
    ss.setPlanner(capped)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert_valid_path(ss, capped)


def test_blocked_guided_nodes_fall_back_to_random_direction():
    ss, env = point_problem(2)
    planner = ASDTRRT(ss.getSpaceInformation(), seed=9, environment=env)
    ss.setPlanner(planner)
    assert ss.solve(5.0)
    c = planner.counters
    assert c["unguided nodes"] >= 1  # a blocked APF step marked its node
    assert c["unguided nodes"] <= c["blocked extensions"]


def test_attract_to_root_solves_and_bad_choice_is_rejected():
    ss, env = point_problem(3)
    si = ss.getSpaceInformation()
    planner = ASDTRRT(si, seed=8, environment=env, attract_to="root")
    ss.setPlanner(planner)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert_valid_path(ss, planner)
    for bad in ({"attract_to": "goal"}, {"rep_limit": -1.0}, {"cut_rounds": -1}):
        with pytest.raises(ValueError):
            ASDTRRT(si, **bad)


def test_cut_corners_false_returns_the_raw_path_and_the_old_name_is_refused():
    ss, env = point_problem(2)
    si = ss.getSpaceInformation()
    raw = ASDTRRT(si, seed=4, environment=env, cut_corners=False)
    ss.setPlanner(raw)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    np.testing.assert_array_equal(raw.last_solve.path, raw.last_solve.raw_path)
    assert raw.counters["cut motion checks"] == 0.0
    # "simplify" now means only OMPL's PathSimplifier: the old keyword names the new one.
    hint = r"^ASDTRRT: simplify: renamed to cut_corners$"
    with pytest.raises(PlannerParamError, match=hint):
        ASDTRRT(si, simplify=False)
    with pytest.raises(PlannerParamError, match=hint):
        make_planner("ASDTRRT", si, simplify=False)
    assert ASDTRRT.PARAMS.renamed == {"simplify": "cut_corners", "shortcut_rounds": "cut_rounds"}
    assert "simplify" not in ASDTRRT.PARAMS


def test_a_rename_must_point_at_a_declared_parameter():
    with pytest.raises(ValueError, match="must be declared"):
        declare(switch("cut_corners", True, "doc"), renamed={"simplify": "cut"})
    with pytest.raises(ValueError, match="must not be"):
        declare(switch("a", True, "doc"), switch("b", True, "doc"), renamed={"a": "b"})


def test_environment_query_matches_the_two_methods():
    rng = np.random.default_rng(1)
    pts = rng.uniform(0, 10, size=(400, 2))
    cloud = PointCloudEnvironment(pts, cell=2.0)
    ss, _ = make_problem(2, [[0.5, 0.5]], [0.2], [0.1, 0.1], [0.9, 0.9])
    clearance = ClearanceEnvironment(ss.getSpaceInformation(), h=1e-4)
    for env, scale in ((cloud, 10.0), (clearance, 1.0), (NoEnvironment(), 1.0)):
        for x in rng.uniform(0, scale, size=(15, 2)):
            force, count = env_query(env, x, 0.5, 0.1 * scale, 0.3 * scale)
            np.testing.assert_allclose(force, env.repulsion(x, 0.5, 0.1 * scale), atol=1e-12)
            assert count == env.obstacle_count(x, 0.3 * scale)
