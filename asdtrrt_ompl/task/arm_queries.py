"""Seeded queries of the generic-arms benchmark: start and goal joint configurations with
the end effector in a scene's target regions.

A query (:func:`draw_query`) picks one of the scene's region pairs, then draws a start and a
goal by rejection sampling: joint configurations uniform in the joint limits until one has
its end-effector frame inside the region and no pair of the world in collision or closer
than :data:`QUERY_MARGIN` (a start or goal wedged against an obstacle can make a query
that no planner solves in any time).  The pair
is kept only if the straight joint motion between them is invalid at the validator's own
density (:func:`~asdtrrt_ompl.task.arm_checker.motion_free` at OMPL's longest valid
segment), so no planner can answer with the direct motion: planning is needed.

Every draw comes from the numpy ``Generator`` passed in; :func:`query_rng` makes the one of
an (arm, scene) from the campaign seed and the two names, so one arm's queries do not
depend on which other arms or scenes a campaign runs.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np

from asdtrrt_ompl.task.arm_checker import ArmWorld, motion_free
from asdtrrt_ompl.task.arm_scenes import Box

#: Smallest distance [m] of a query's start or goal between any pair of the world.
QUERY_MARGIN = 0.01
#: Joint configurations drawn per region before giving up.
MAX_DRAWS = 200_000
#: (start, goal) pairs drawn per query before giving up (each must not be connectable).
MAX_PAIRS = 50
#: Configurations drawn at once.
BATCH = 256


@dataclass(frozen=True)
class Query:
    """A start and a goal [rad] and the regions their end effectors lie in."""

    start: tuple[float, ...]
    goal: tuple[float, ...]
    start_region: str
    goal_region: str

    def to_json(self) -> dict:
        return {"start": list(self.start), "goal": list(self.goal),
                "start_region": self.start_region, "goal_region": self.goal_region}

    @classmethod
    def from_json(cls, data: dict) -> Query:
        return cls(tuple(map(float, data["start"])), tuple(map(float, data["goal"])),
                   str(data["start_region"]), str(data["goal_region"]))


def query_rng(seed: int, arm: str, scene: str) -> np.random.Generator:
    """The Generator of the queries of ``arm`` in ``scene`` under campaign seed ``seed``."""
    return np.random.default_rng([int(seed), zlib.crc32(arm.encode()),
                                  zlib.crc32(scene.encode())])


def state_in_region(world: ArmWorld, region: Box, rng: np.random.Generator,
                    max_draws: int = MAX_DRAWS) -> np.ndarray:
    """A configuration whose end effector lies in ``region`` and whose every pair keeps
    :data:`QUERY_MARGIN`.

    Raises
    ------
    RuntimeError
        When ``max_draws`` configurations give none (one line naming the region).
    """
    low, high = world.arm.lower, world.arm.upper
    drawn = 0
    while drawn < max_draws:
        batch = rng.uniform(low, high, (min(BATCH, max_draws - drawn), len(low)))
        drawn += len(batch)
        for q in batch:
            if region.contains(world.ee_position(q)) and not world.closer_than(q, QUERY_MARGIN):
                return q
    raise RuntimeError(f"{world.arm.spec.name}: no configuration {QUERY_MARGIN:g} m clear with "
                       f"the end effector in region {region.name} in {max_draws} draws")


def draw_query(world: ArmWorld, rng: np.random.Generator, step: float,
               max_pairs: int = MAX_PAIRS) -> Query:
    """One query in ``world``'s scene whose straight motion is invalid at ``step`` (the
    validator's longest valid segment).

    Raises
    ------
    ValueError
        When the world has no scene.
    RuntimeError
        When ``max_pairs`` drawn pairs are all directly connectable, or a region yields no
        configuration (:func:`state_in_region`).
    """
    layout = world.layout
    if layout is None or not layout.pairs:
        raise ValueError("queries need a scene with target regions")
    for _ in range(max_pairs):
        a, b = layout.pairs[int(rng.integers(len(layout.pairs)))]
        start = state_in_region(world, layout.regions[a], rng)
        goal = state_in_region(world, layout.regions[b], rng)
        if not motion_free(world, start, goal, step):
            return Query(tuple(map(float, start)), tuple(map(float, goal)),
                         layout.regions[a].name, layout.regions[b].name)
    raise RuntimeError(f"{world.arm.spec.name} in {layout.name}: {max_pairs} drawn start-goal "
                       "pairs were all directly connectable")


def draw_queries(world: ArmWorld, rng: np.random.Generator, count: int, step: float
                 ) -> list[Query]:
    """``count`` queries (:func:`draw_query`), in order from ``rng``."""
    return [draw_query(world, rng, step) for _ in range(count)]


__all__ = ["MAX_DRAWS", "QUERY_MARGIN", "Query", "draw_queries", "draw_query", "query_rng",
           "state_in_region"]
