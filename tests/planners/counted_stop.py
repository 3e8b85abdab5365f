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
