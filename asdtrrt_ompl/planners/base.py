"""The contract every Python planner of this suite keeps.

OMPL's Benchmark runs Python planners through the ``ompl.base.Planner`` interface, but its
Python bindings cannot take a Python planner's PlannerData, declared parameters or progress
properties (see ``docs/ompl-2.0.1-notes.md``).  :class:`PythonPlanner` gives every planner here the same
behaviour instead:

* its own ``ompl.util.RNG`` seeded from a ``seed`` parameter (default: a draw from OMPL's
  global RNG), so an explicit seed repeats a run exactly in any process;
* exceptions raised while solving become a ``CRASH`` status with the message logged,
  because an exception escaping ``solve`` aborts OMPL's whole Benchmark;
* counters (``self.counters``) readable after a run, which the benchmark records as run
  properties.
"""

from __future__ import annotations

import traceback

import numpy as np
import ompl.base as ob
import ompl.util as ou

from asdtrrt_ompl.planners.seeding import check_seed, draw_global_seed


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

    Subclasses implement :meth:`_solve` (and usually :meth:`_clear`, :meth:`_setup`); they
    draw every random number from :attr:`rng` and count their work in :attr:`counters`.

    Parameters
    ----------
    si : ompl.base.SpaceInformation
        The space the planner works in.
    name : str
        The planner's name as OMPL and the benchmark database show it.
    seed : int, optional
        Seed of the planner's own RNG.  Default: drawn from OMPL's global RNG.
    """

    def __init__(self, si: ob.SpaceInformation, name: str, seed: int | None = None):
        super().__init__(si, name)
        self._si = si
        self.counters: dict[str, float] = {}
        self.last_error: str | None = None
        self.seed = draw_global_seed() if seed is None else int(seed)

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
        """Run :meth:`_solve`; any exception becomes a CRASH status, logged."""
        try:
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
        self._setup()

    # -- for subclasses -------------------------------------------------------------------
    def _solve(self, ptc) -> ob.PlannerStatus:
        raise NotImplementedError

    def _clear(self) -> None:
        """Drop the search data; the RNG stream continues (so benchmark runs differ)."""

    def _setup(self) -> None:
        """Read space information once before the first solve."""
