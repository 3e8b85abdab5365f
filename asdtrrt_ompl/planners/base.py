"""The contract every Python planner of this suite keeps.

OMPL's Benchmark runs Python planners through the ``ompl.base.Planner`` interface, but its
Python bindings cannot take a Python planner's PlannerData, declared parameters or progress
properties (see ``docs/ompl-2.0.1-notes.md``).  :class:`PythonPlanner` gives every planner
here the same behaviour instead:

* its own ``ompl.util.RNG`` seeded from a ``seed`` parameter (default: a draw from OMPL's
  global RNG), so an explicit seed repeats a solve exactly in any process;
* exceptions raised while solving become a ``CRASH`` status with the message logged,
  because an exception escaping ``solve`` aborts OMPL's whole Benchmark;
* counters (``self.counters``) readable after a solve, which the benchmark records as run
  properties;
* the problem checked before any search, as OMPL's RRTConnect does: a goal that is not a
  ``GoalSampleableRegion`` is ``UNRECOGNIZED_GOAL_TYPE``, a goal whose states are all out of
  bounds or invalid is ``INVALID_GOAL`` and starts that all are ``INVALID_START``, at once
  instead of after the whole time limit; a new problem definition (``setProblemDefinition``
  without ``clear()``) drops the old problem's search data.
"""

from __future__ import annotations

import inspect
import math
import traceback
from typing import ClassVar

import numpy as np
import ompl.base as ob
import ompl.util as ou

from asdtrrt_ompl.planners.params import ParamTable, declare
from asdtrrt_ompl.planners.seeding import check_seed, draw_global_seed


def check_bounds(name: str, space: ob.RealVectorStateSpace, *, set_up: bool = False) -> None:
    """Refuse (ValueError, one line) a space a sampler cannot draw from: no dimension, a NaN
    or infinite bound, and once the space is in use (``set_up``) a dimension with
    low >= high."""
    if space.getDimension() < 1:
        raise ValueError(f"{name} plans in a space of at least one dimension, got "
                         f"{space.getDimension()}")
    bounds = space.getBounds()
    for k, (lo, hi) in enumerate(zip(bounds.low, bounds.high, strict=True)):
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise ValueError(f"{name} plans in a bounded space: dimension {k} has bounds "
                             f"[{lo:g}, {hi:g}] (set finite bounds on the state space)")
        if set_up and not lo < hi:
            raise ValueError(f"{name}: dimension {k} has bounds [{lo:g}, {hi:g}] (lower "
                             "bound not below upper bound)")


def _finite(state, dim: int) -> bool:
    return all(math.isfinite(state[k]) for k in range(dim))


def problem_status(planner: ob.Planner, si: ob.SpaceInformation) -> ob.PlannerStatus | None:
    """The status a solve must return at once for ``planner``'s problem, or None.

    What OMPL's RRTConnect finds before it searches (a goal of an unknown type, no start or
    no goal state within bounds and valid), and one thing it misses (a NaN state passes
    OMPL's bound and validity checks), so that every Python planner answers alike whatever
    it does with its states.  The problem is read through a :class:`ob.PlannerInputStates`
    of its own (the planner's stays untouched; never ``getStartState(i)``, see
    ``docs/ompl-2.0.1-notes.md``); goal states are drawn only from a goal made of a fixed
    set of them (``GoalState``, ``GoalStates``), so a region sampled on demand is left to
    the planner.
    """
    pdef = planner.getProblemDefinition()
    name = planner.getName()
    goal = pdef.getGoal() if pdef is not None else None
    if goal is None or not goal.hasType(ob.GoalType.GOAL_SAMPLEABLE_REGION):
        ou.OMPL_ERROR(f"{name}: the goal must be a GoalSampleableRegion")
        return ob.PlannerStatus(ob.PlannerStatus.UNRECOGNIZED_GOAL_TYPE)
    dim = si.getStateDimension()
    states = ob.PlannerInputStates()
    states.use(pdef)
    starts = []
    while (state := states.nextStart()) is not None:
        starts.append(_finite(state, dim))
    if not any(starts):
        ou.OMPL_ERROR(f"{name}: no start state is within bounds, finite and valid")
        return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
    if isinstance(goal, ob.GoalState | ob.GoalStates):
        # Bounded by the goal's state count: every one is tried once.
        ptc = ob.timedPlannerTerminationCondition(1.0)
        while (state := states.nextGoal(ptc)) is not None:
            if _finite(state, dim):
                return None
        ou.OMPL_ERROR(f"{name}: no goal state is within bounds, finite and valid")
        return ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
    return None


def termination_condition(ptc):
    """``ptc`` itself, or for a time limit in seconds OMPL's timed termination condition
    (``Planner.solve(double)`` in C++)."""
    if isinstance(ptc, int | float) and not isinstance(ptc, bool):
        return ob.timedPlannerTerminationCondition(float(ptc))
    return ptc


def crash_status(planner: ob.Planner, exc: BaseException) -> ob.PlannerStatus:
    """Record ``exc`` on ``planner`` (``last_error``, logged) and return a CRASH status.

    An exception escaping a Python ``solve`` aborts OMPL's whole Benchmark, so every Python
    solve ends here instead (:meth:`PythonPlanner.solve`, :func:`guard_solve`).
    """
    message = f"{type(exc).__name__}: {exc}"
    try:
        planner.last_error = message
    except AttributeError:  # a planner class with __slots__: the log line still says it
        pass
    ou.OMPL_ERROR(f"{planner.getName()}: crashed: {message}")
    ou.OMPL_DEBUG(traceback.format_exc())
    return ob.PlannerStatus(ob.PlannerStatus.CRASH)


def guard_solve(planner: ob.Planner) -> bool:
    """Make a Python planner's exceptions a CRASH status (:func:`crash_status`).

    For planners that do not derive from :class:`PythonPlanner` (plugins, planners written
    in a test): the instance attribute shadows the class's ``solve``, and nanobind's
    trampoline looks the method up on the instance, so C++ calls the guarded one.  C++
    planners have no Python ``solve`` to guard.  Returns True if a guard was installed.
    """
    if isinstance(planner, PythonPlanner) or (type(planner).__module__ or "").startswith("ompl."):
        return False
    inner = planner.solve

    def solve(ptc):
        try:
            return inner(ptc)
        except Exception as exc:  # noqa: BLE001 - must not escape into OMPL's Benchmark
            return crash_status(planner, exc)

    planner.solve = solve
    return True


class PythonPlanner(ob.Planner):
    """Base class of the suite's Python planners.

    Subclasses declare their parameters once in ``PARAMS`` (a
    :class:`~asdtrrt_ompl.planners.params.ParamTable`), name themselves in ``DEFAULT_NAME``,
    and implement :meth:`_solve` (and usually :meth:`_clear`, :meth:`_setup`); they draw
    every random number from :attr:`rng` and count their work in :attr:`counters`.

    As OMPL's own planners do, a planner here

    * refuses at construction a state space it cannot plan in, and a bad parameter value
      (NaN, out of range, unknown name), with one line naming the parameter;
    * sets itself up on the first ``solve`` if the caller did not call ``setup``;
    * accepts ``solve(seconds)`` as well as ``solve(ptc)``;
    * can solve again without ``clear`` (the search restarts from the problem's start and
      goal states).

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        The space the planner works in (a bounded ``RealVectorStateSpace``).
    seed : int, optional
        Seed of the planner's own RNG.  Default: drawn from OMPL's global RNG.
    name : str, optional
        The planner's name as OMPL and the benchmark database show it
        (default ``DEFAULT_NAME``).
    **params
        Values of the parameters in ``PARAMS``; each is also an attribute of that name.
        Change attributes between solves, not during one; they are checked again at solve.
    """

    PARAMS: ClassVar[ParamTable] = declare()
    DEFAULT_NAME: ClassVar[str] = "PythonPlanner"

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        # One table: the constructor's signature and the docstring's parameter list come
        # from PARAMS, so help(), inspect.signature and the registry all see the same names.
        lead = [inspect.Parameter("si", inspect.Parameter.POSITIONAL_ONLY)]
        extra = [inspect.Parameter("seed", inspect.Parameter.KEYWORD_ONLY, default=None),
                 inspect.Parameter("name", inspect.Parameter.KEYWORD_ONLY,
                                   default=cls.DEFAULT_NAME)]
        cls.__signature__ = cls.PARAMS.signature(lead + extra)
        if cls.__doc__ and "{parameters}" in cls.__doc__:
            text = cls.PARAMS.numpydoc().replace("\n", "\n    ")
            cls.__doc__ = cls.__doc__.replace("{parameters}", text)

    def __init__(self, si: ob.SpaceInformation, *, seed: int | None = None,
                 name: str | None = None, **params):
        name = self.DEFAULT_NAME if name is None else str(name)
        space = si.getStateSpace()
        if not isinstance(space, ob.RealVectorStateSpace):
            raise TypeError(f"{name} plans in a RealVectorStateSpace, got "
                            f"{type(space).__name__}")
        check_bounds(name, space)
        values = {**self.PARAMS.defaults(), **self.PARAMS.check(name, params)}
        super().__init__(si, name)
        self._si = si
        self._space = space
        self._is_setup = False
        self._problem = None  # the problem definition the search data belongs to
        self.counters: dict[str, float] = {}
        self.last_error: str | None = None
        for key, value in values.items():
            setattr(self, key, value)
        self.seed = draw_global_seed() if seed is None else seed

    # -- parameters -----------------------------------------------------------------------
    def check_parameters(self) -> None:
        """Check the current attribute values against ``PARAMS`` (ValueError, one line)."""
        values = self.PARAMS.check(self.getName(), {k: getattr(self, k)
                                                    for k in self.PARAMS.names()})
        for key, value in values.items():
            setattr(self, key, value)

    def parameter_values(self) -> dict[str, object]:
        """Every parameter's value, with "0 = derive from the space" defaults resolved."""
        out = {k: getattr(self, k) for k in self.PARAMS.names()}
        out.update(self._resolved_parameters())
        return out

    def _resolved_parameters(self) -> dict[str, object]:
        """Values derived from the space for parameters left at their automatic default."""
        return {}

    # -- seeding --------------------------------------------------------------------------
    @property
    def seed(self) -> int:
        """Seed of :attr:`rng`; setting it restarts the planner's random stream."""
        return self._seed

    @seed.setter
    def seed(self, value: int) -> None:
        value = check_seed(value)
        self._seed = value
        self.rng = ou.RNG(value)

    def uniform_state_values(self, low: np.ndarray, high: np.ndarray) -> np.ndarray:
        """Draw a point uniformly in the box [low, high] from the planner's own RNG."""
        return np.array([self.rng.uniformReal(lo, hi) for lo, hi in zip(low, high, strict=True)])

    # -- the ompl.base.Planner interface ------------------------------------------------
    def solve(self, ptc):  # noqa: D401 - OMPL's signature
        """Run :meth:`_solve`; any exception becomes a CRASH status, logged.

        ``ptc`` is a termination condition or a time limit in seconds.
        """
        try:
            ptc = termination_condition(ptc)
            pdef = self.getProblemDefinition()
            if self._problem is not None and pdef is not self._problem:
                self.clear()  # a new problem: the old one's trees must not answer it
            if not self._is_setup:
                self.setup()
            self.check_parameters()
            self._problem = pdef
            status = problem_status(self, self._si)
            if status is not None:
                return status
            return self._solve(ptc)
        except Exception as exc:  # noqa: BLE001 - must never escape into OMPL's Benchmark
            self.counters["crashed"] = 1.0
            return crash_status(self, exc)

    def clear(self):
        super().clear()
        self.counters = {}
        self.last_error = None
        self._clear()

    def setup(self):
        super().setup()
        check_bounds(self.getName(), self._space, set_up=True)
        self.check_parameters()
        self._setup()
        self._is_setup = True

    # -- for subclasses -------------------------------------------------------------------
    def _solve(self, ptc) -> ob.PlannerStatus:
        raise NotImplementedError

    def _clear(self) -> None:
        """Drop the search data; the RNG stream continues (so benchmark runs differ)."""

    def _setup(self) -> None:
        """Read space information once before the first solve."""


class WrappingPlanner(ob.Planner):
    """A planner that runs another one (:attr:`inner`) inside its own ``solve``.

    It forwards the problem definition, ``setup`` and ``clear`` to the inner planner.  It
    cannot forward ``getPlannerData`` (a Python override aborts the process, see
    ``docs/ompl-2.0.1-notes.md``), so callers that want the graph size read it from
    :attr:`inner` after a solve.
    """

    def __init__(self, inner: ob.Planner, name: str | None = None):
        super().__init__(inner.getSpaceInformation(), name or inner.getName())
        self.inner = inner

    def setup(self):
        super().setup()
        self.inner.setProblemDefinition(self.getProblemDefinition())
        self.inner.setup()

    def clear(self):
        super().clear()
        self.inner.clear()
