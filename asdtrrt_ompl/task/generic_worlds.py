"""The generic benchmark's queries: random worlds of each family, the 2-D map, the approach.

Families of random worlds (:data:`FAMILY_SPECS`): 2-D circle worlds
(:mod:`~asdtrrt_ompl.task.circles2d`) and 4-D and 7-D box worlds
(:mod:`~asdtrrt_ompl.task.boxes_nd`), every one an OMPL problem as a user writes it (a
Python validity checker with a signed-distance ``clearance()``, OMPL's discrete motion
validator, every planner's defaults).  The worlds of a family are drawn in order from one
numpy ``Generator`` (:func:`family_rng`: the campaign seed and the family's index), so
``--seed`` fixes every world.  Besides them the benchmark may run two queries of this
project with their own parameters: the 2-D map (``problems/plane2d.yaml``, experiment
``plane2d``) and the arm's free approach (``roadway-approach``).

:func:`load_generic` is the benchmark's experiment loader
(:class:`~asdtrrt_ompl.bench.ExperimentSource`); its argument is a JSON object
(:func:`loader_argument`), so a worker process rebuilds exactly the campaign's worlds.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.ompl_bridge.convert import path_values
from asdtrrt_ompl.task import boxes_nd, circles2d
from asdtrrt_ompl.task.circles2d import clipping_segments
from asdtrrt_ompl.task.experiment import Experiment


@dataclass(frozen=True)
class FamilySpec:
    """A family of random worlds: its name and how one world is drawn from a Generator."""

    name: str
    draw: Callable[[np.random.Generator], object]
    experiment: Callable[[object, str], Experiment]
    description: str


#: The families, in the order their generators are seeded.
FAMILY_SPECS: dict[str, FamilySpec] = {
    "circles2d": FamilySpec(
        "circles2d", lambda rng: circles2d.random_world(rng, 30, (0.04, 0.09)),
        circles2d.circles_experiment, "unit square, 30 discs of radius 0.04-0.09"),
    "boxes4d": FamilySpec(
        "boxes4d", lambda rng: boxes_nd.random_world(rng, 4, 40, 0.3),
        boxes_nd.boxes_experiment, "unit 4-cube, wall with a window, 40 boxes of side 0.3"),
    "boxes7d": FamilySpec(
        "boxes7d", lambda rng: boxes_nd.random_world(rng, 7, 40, 0.45),
        boxes_nd.boxes_experiment, "unit 7-cube, wall with a window, 40 boxes of side 0.45"),
}


#: Random worlds per family of the benchmark's default run.
DEFAULT_WORLDS = "circles2d=4,boxes4d=3,boxes7d=3"


def parse_world_counts(text: str) -> dict[str, int]:
    """``"circles2d=4,boxes4d=3"`` -> ``{"circles2d": 4, "boxes4d": 3}`` (a count of 0
    leaves a family out).

    Raises
    ------
    UsageError
        One line naming the bad entry.
    """
    out: dict[str, int] = {}
    for item in filter(None, (p.strip() for p in text.split(","))):
        name, sep, count = item.partition("=")
        if not sep or name not in FAMILY_SPECS or not count.strip().isdigit():
            raise UsageError(f"--worlds: bad entry {item!r} (expected FAMILY=COUNT with a "
                             f"family among {', '.join(FAMILY_SPECS)})")
        if name in out:
            raise UsageError(f"--worlds: {name} given twice")
        if int(count):
            out[name] = int(count)
    return out


def family_rng(seed: int, family: str) -> np.random.Generator:
    """The Generator the worlds of ``family`` are drawn from under campaign seed ``seed``."""
    return np.random.default_rng([int(seed), list(FAMILY_SPECS).index(family)])


def world_name(family: str, index: int) -> str:
    """The experiment name of world ``index`` of ``family`` (``circles2d-w0``, ...)."""
    return f"{family}-w{index}"


def draw_worlds(spec: FamilySpec, count: int, rng: np.random.Generator) -> list[Experiment]:
    """The first ``count`` worlds of ``spec`` drawn from ``rng``, as experiments (each a
    point robot: :func:`point_robot_params`)."""
    return [replace(spec.experiment(spec.draw(rng), world_name(spec.name, k)),
                    planner_params=point_robot_params)
            for k in range(count)]


def point_robot_params(planner: str) -> dict:
    """What a user of a random world tells a planner: the state is the point itself and the
    checker's ``clearance()`` is its signed distance in the state's own units, so it is
    1-Lipschitz (``clearance_lipschitz = 1`` where the planner takes it)."""
    from asdtrrt_ompl.planners.registry import planner_params as accepted

    return {"clearance_lipschitz": 1.0} if "clearance_lipschitz" in (accepted(planner) or ()) \
        else {}


def with_clipping(experiment: Experiment, segment_free, dim: int) -> Experiment:
    """``experiment`` whose runs also record ``exact clipping segments`` (the returned
    segments that ``segment_free``, an exact segment test, refuses)."""
    def path_metrics(setup, path) -> dict[str, float]:
        pts = path_values(path, dim)
        return {**experiment.path_metrics(setup, path),
                "exact clipping segments REAL": float(clipping_segments(segment_free, pts))}

    return replace(experiment, path_metrics=path_metrics)


def loader_argument(seed: int, worlds: dict[str, int], plane2d: str | None = None,
                    roadway: str | None = None) -> str:
    """The argument of :func:`load_generic`: campaign seed, worlds per family, and the
    (absolute) problem files of the 2-D map and the roadway, or None to leave them out."""
    unknown = sorted(set(worlds) - set(FAMILY_SPECS))
    if unknown:
        raise ValueError(f"unknown world families {unknown}; known: {sorted(FAMILY_SPECS)}")
    return json.dumps({"seed": int(seed), "worlds": {k: int(v) for k, v in worlds.items()},
                       "plane2d": plane2d, "roadway": roadway}, sort_keys=True)


def load_generic(argument: str):
    """``(None, [Experiment])`` of a generic campaign (:func:`loader_argument`)."""
    spec = json.loads(argument)
    experiments: list[Experiment] = []
    for family, count in spec["worlds"].items():
        experiments += draw_worlds(FAMILY_SPECS[family], count,
                                   family_rng(spec["seed"], family))
    if spec.get("plane2d"):
        from asdtrrt_ompl.problem.plane2d import Plane2DGeometry, load_plane2d
        from asdtrrt_ompl.task.plane2d import plane2d_experiment

        problem = load_plane2d(Path(spec["plane2d"]))
        experiments.append(with_clipping(plane2d_experiment(problem),
                                         Plane2DGeometry(problem).segment_free, 2))
    if spec.get("roadway"):
        from asdtrrt_ompl.problem.roadway import load_problem
        from asdtrrt_ompl.task.roadway import roadway_experiments

        experiments += [e for e in roadway_experiments(load_problem(Path(spec["roadway"])))
                        if e.name == "roadway-approach"]
    return None, experiments


__all__ = ["DEFAULT_WORLDS", "FAMILY_SPECS", "FamilySpec", "draw_worlds", "family_rng",
           "load_generic", "loader_argument", "parse_world_counts", "point_robot_params",
           "with_clipping",
           "world_name"]
