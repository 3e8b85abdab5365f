"""A planner that crashes its process natively (reads address 0) when asked to solve, as a
stock planner's bug would: for the whole-task isolation test."""

from __future__ import annotations

import ctypes

import ompl.base as ob


def CrashPlanner(si, **params):  # noqa: N802 - a factory named like the class it makes
    return _Crash(si)


class _Crash(ob.Planner):
    def __init__(self, si):
        super().__init__(si, "Crash")

    def solve(self, ptc):
        ctypes.string_at(0)

    def clear(self):
        super().clear()

    def setup(self):
        super().setup()
