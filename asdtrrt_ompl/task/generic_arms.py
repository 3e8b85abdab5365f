"""The generic-arms benchmark's experiments: published arms in seeded scenes, two checkers.

An experiment is one query (:mod:`~asdtrrt_ompl.task.arm_queries`) of one arm
(:mod:`~asdtrrt_ompl.task.arm_models`) in one scene (:mod:`~asdtrrt_ompl.task.arm_scenes`)
under one checker variant (:data:`~asdtrrt_ompl.task.arm_checker.CHECKERS`), named
``<arm>-<scene>-q<k>-<checker>`` (:func:`experiment_name`, :func:`parse_experiment_name`).
Both checker variants of an arm and scene share the same queries.  Every run records

* ``dense audit clipping segments`` (the returned segments with a state in collision at
  ``1 / AUDIT_FACTOR`` of the validator's longest valid segment), ``dense audit states``
  and ``ee path length m`` (:func:`~asdtrrt_ompl.task.arm_checker.audit_path`);
* ``checker validity calls`` and, with the clearance variant, ``checker clearance calls``:
  the checker's calls from the run's start to its record (the planner's solve and OMPL's
  own checks of the returned path), for every planner alike.

:func:`campaign_argument` draws the queries (in the calling process, once) and writes them
with the arms' files into the JSON argument of :func:`load_arms`, the benchmark's experiment
loader (:class:`~asdtrrt_ompl.bench.ExperimentSource`): a worker process rebuilds exactly the
campaign's experiments, loading only the arm and scene it runs.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.ompl_bridge.convert import path_values
from asdtrrt_ompl.task.arm_checker import (
    AUDIT_FACTOR,
    CHECKERS,
    RESOLUTION,
    ArmWorld,
    audit_path,
    make_arm_setup,
    validator_step,
)
from asdtrrt_ompl.task.arm_models import ArmSpec, load_arm
from asdtrrt_ompl.task.arm_queries import Query, draw_queries, query_rng
from asdtrrt_ompl.task.arm_scenes import SCENES, scene_layout
from asdtrrt_ompl.task.experiment import Experiment

#: Queries per arm and scene of the default run.
DEFAULT_QUERIES = 3
_NAME = re.compile(r"^(?P<arm>[A-Za-z0-9_]+)-(?P<scene>[A-Za-z0-9_]+)-q(?P<query>\d+)-"
                   r"(?P<checker>[A-Za-z0-9_]+)$")


def experiment_name(arm: str, scene: str, query: int, checker: str) -> str:
    """``ur5-table-q0-isvalid``."""
    return f"{arm}-{scene}-q{int(query)}-{checker}"


def parse_experiment_name(name: str) -> tuple[str, str, int, str] | None:
    """``(arm, scene, query, checker)`` of an :func:`experiment_name`, else None."""
    m = _NAME.match(str(name))
    if m is None:
        return None
    return m["arm"], m["scene"], int(m["query"]), m["checker"]


def parse_names(text: str, known: Sequence[str], flag: str) -> list[str]:
    """``"a,b"`` -> ``["a", "b"]``, each among ``known``.

    Raises
    ------
    UsageError
        One line naming the bad entry, a repeat, or an empty list.
    """
    names = [n.strip() for n in str(text).split(",") if n.strip()]
    for n in names:
        if n not in known:
            raise UsageError(f"{flag}: unknown entry {n!r} (known: {', '.join(known)})")
    if len(set(names)) != len(names):
        raise UsageError(f"{flag}: an entry is given twice in {text!r}")
    if not names:
        raise UsageError(f"{flag}: give at least one of {', '.join(known)}")
    return names


_WORLDS: dict[tuple[ArmSpec, str], ArmWorld] = {}


def arm_world(spec: ArmSpec, scene: str) -> ArmWorld:
    """The world of ``spec`` in ``scene``, built once per process."""
    key = (spec, scene)
    if key not in _WORLDS:
        same_arm = next((w.arm for (s, _), w in _WORLDS.items() if s == spec), None)
        arm = same_arm or load_arm(spec)
        _WORLDS[key] = ArmWorld(arm, scene_layout(scene, spec.reach))
    return _WORLDS[key]


def campaign_argument(arms: Sequence[ArmSpec], scenes: Sequence[str], checkers: Sequence[str],
                      seed: int, queries: int = DEFAULT_QUERIES,
                      resolution: float = RESOLUTION, audit_factor: int = AUDIT_FACTOR) -> str:
    """The argument of :func:`load_arms`: the arms' files, the scenes, the checker variants
    and every (arm, scene)'s ``queries`` queries drawn from :func:`query_rng` (seed, arm,
    scene).

    Raises
    ------
    ValueError
        An unknown scene or checker, a non-positive count, or a query that cannot be drawn.
    """
    unknown = [s for s in scenes if s not in SCENES] + [c for c in checkers if c not in CHECKERS]
    if unknown:
        raise ValueError(f"unknown scenes or checkers {unknown}")
    if queries < 1 or not 0 < resolution < 1 or audit_factor < 1:
        raise ValueError("queries and the audit factor must be at least 1, the resolution "
                         "in (0, 1)")
    drawn = {}
    for spec in arms:
        for scene in scenes:
            world = arm_world(spec, scene)
            found = draw_queries(world, query_rng(seed, spec.name, scene), queries,
                                 validator_step(world.arm, resolution))
            drawn[f"{spec.name}-{scene}"] = [q.to_json() for q in found]
    return json.dumps({"seed": int(seed), "arms": [a.to_json() for a in arms],
                       "scenes": list(scenes), "checkers": list(checkers),
                       "resolution": float(resolution), "audit_factor": int(audit_factor),
                       "queries": drawn}, sort_keys=True)


def arm_experiment(spec: ArmSpec, scene: str, index: int, query: Query, checker: str,
                   resolution: float = RESOLUTION, audit_factor: int = AUDIT_FACTOR
                   ) -> Experiment:
    """One query as an :class:`Experiment` (module docstring); the world is built at the
    first ``make_setup``."""
    checkers: dict[int, object] = {}

    def make_setup():
        ss = make_arm_setup(arm_world(spec, scene), query.start, query.goal, checker,
                            resolution)
        checkers[id(ss)] = ss._arm_checker
        return ss

    def path_metrics(setup, path) -> dict[str, float]:
        world = arm_world(spec, scene)
        step = setup.getSpaceInformation().getStateSpace().getLongestValidSegmentLength()
        audit = audit_path(world, path_values(path, world.dimension), step / audit_factor)
        return {"dense audit clipping segments REAL": float(audit.clipping_segments),
                "dense audit states REAL": float(audit.states),
                "ee path length m REAL": audit.ee_path_length}

    def run_started(setup) -> None:
        checkers[id(setup)].reset_counts()

    def run_metrics(setup) -> dict[str, float]:
        return checkers[id(setup)].counts()

    return Experiment(
        name=experiment_name(spec.name, scene, index, checker), make_setup=make_setup,
        path_metrics=path_metrics, run_started=run_started, run_metrics=run_metrics,
        description=f"{spec.description or spec.name} in {scene}: {query.start_region} -> "
                    f"{query.goal_region}, checker {checker}",
        settings={"arm": spec.name, "arm urdf": spec.urdf.rsplit("/", 1)[-1],
                  "scene": scene, "checker": checker,
                  "validity resolution": f"{resolution:g}",
                  "dense audit factor": str(audit_factor),
                  "query": f"{query.start_region} -> {query.goal_region}"})


def load_arms(argument: str):
    """``(None, [Experiment])`` of a campaign (:func:`campaign_argument`)."""
    spec = json.loads(argument)
    experiments = []
    for arm in map(ArmSpec.from_json, spec["arms"]):
        for scene in spec["scenes"]:
            for k, data in enumerate(spec["queries"][f"{arm.name}-{scene}"]):
                for checker in spec["checkers"]:
                    experiments.append(arm_experiment(
                        arm, scene, k, Query.from_json(data), checker, spec["resolution"],
                        spec["audit_factor"]))
    return None, experiments


__all__ = ["DEFAULT_QUERIES", "arm_experiment", "arm_world", "campaign_argument",
           "experiment_name", "load_arms", "parse_experiment_name", "parse_names"]
