"""A termination condition that turns true after a number of evaluations, not of seconds.

A test that a planner honours its termination condition then holds on a busy machine too:
it counts how often the planner asks, instead of timing it.
"""

from __future__ import annotations

import ompl.base as ob


class CountedStop:
    """``ptc`` turns true at its ``after + 1``-th evaluation; ``calls`` counts them all."""

    def __init__(self, after: int):
        self.after = after
        self.calls = 0
        self.ptc = ob.PlannerTerminationCondition(self._evaluate)

    def _evaluate(self) -> bool:
        self.calls += 1
        return self.calls > self.after

    @property
    def asked_after_stop(self) -> int:
        """Evaluations after the condition first answered true."""
        return max(0, self.calls - self.after - 1)


def assert_stops_searching(ss, planner, after: int = 300) -> None:
    """``planner`` on ``ss`` (a problem with no solution) searches until its termination
    condition turns true, then stops at once: TIMEOUT, no exact path, real work done."""
    ss.setPlanner(planner)
    stop = CountedStop(after)
    assert ss.solve(stop.ptc) == ob.PlannerStatus.TIMEOUT
    assert not ss.haveExactSolutionPath()
    assert stop.calls > stop.after and stop.asked_after_stop <= 2
    assert planner.counters["iterations"] > 100

