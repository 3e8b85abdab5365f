"""Problem file → (its protocol defaults, experiments): the default experiment source of a
campaign (:class:`~asdtrrt_ompl.bench.spec.ExperimentSource`).

The kind of problem is read from the file's top-level keys: a roadway problem has ``robot``
(experiments from :func:`asdtrrt_ompl.task.roadway.roadway_experiments`), a 2-D map has
``bounds`` (one experiment from :func:`asdtrrt_ompl.task.plane2d.plane2d_experiment`), a
roadway family has ``family`` (every scene's roadway experiments,
:func:`asdtrrt_ompl.task.family.family_experiments`).  Problem
modules are imported only for the kind asked for, so a 2-D benchmark does not pay for
Pinocchio and coal.
"""

from __future__ import annotations

import json
from pathlib import Path

from asdtrrt_ompl.bench.spec import ExperimentSource, ProtocolDefaults, RunProtocol
from asdtrrt_ompl.errors import ProblemError, UsageError
from asdtrrt_ompl.problem.fields import read_yaml
from asdtrrt_ompl.task.experiment import Experiment

#: ``--quick`` preset of a 2-D map, whose file has no quick section: a few short runs.
PLANE2D_QUICK_RUNS = 3
PLANE2D_QUICK_TIME_LIMIT = 5.0


def problem_kind(path: str | Path) -> str:
    """``"roadway"``, ``"plane2d"`` or ``"family"``, from the file's top-level keys."""
    fields, _ = read_yaml(path)
    if fields.has("robot"):
        return "roadway"
    if fields.has("bounds"):
        return "plane2d"
    if fields.has("family"):
        return "family"
    raise ProblemError(f"{path}: <top level>: not a known problem (a roadway problem has "
                       "'robot', a 2-D map has 'bounds', a roadway family has 'family')")


def load_experiments(problem_path: str | Path, clearance: float | None = None,
                     robot_urdf: str | Path | None = None, quick: bool = False,
                     workers: int = 1) -> tuple[ProtocolDefaults, list[Experiment]]:
    """Read a problem file into its protocol defaults and experiments.

    ``clearance`` [mm] replaces a roadway problem's ``safety.clearance`` (``--clearance``,
    validated as the file's value), ``robot_urdf`` its arm (``--robot-urdf``).  A roadway
    family (:mod:`asdtrrt_ompl.task.family`) is drawn and validated here, at ``clearance``
    when given (with ``quick``, only its quick preset's first scenes); its experiments are
    every scene's transport and approach, already set up once by the validation
    (``ProtocolDefaults.experiments_checked``), its scenes drawn in ``workers`` processes.

    Raises
    ------
    ProblemError
        One line naming the file and the bad field.
    UsageError
        A clearance for a 2-D map (it has no safety section).
    """
    kind = problem_kind(problem_path)
    if kind == "plane2d":
        if clearance is not None:
            raise UsageError(f"{problem_path}: --clearance applies to roadway problems (a 2-D "
                             "map has no safety section)")
        if robot_urdf is not None:
            raise ProblemError(f"--robot-urdf: {problem_path} is a 2-D map; only a roadway "
                               "problem has an arm")
        return _plane2d(problem_path)
    if kind == "family":
        if robot_urdf is not None:
            raise UsageError(f"{problem_path}: --robot-urdf applies to roadway problems, not "
                             "to a family file")
        return _family(problem_path, quick, clearance, workers)
    return _roadway(problem_path, clearance, robot_urdf)


def robot_source_argument(problem_path: str | Path, robot_urdf: str | Path) -> str:
    """The argument of :func:`load_experiments_with_robot`: both paths, absolute, as JSON."""
    return json.dumps({"problem": str(Path(problem_path).resolve()),
                       "robot_urdf": str(Path(robot_urdf).resolve())})


def load_experiments_with_robot(argument: str, clearance: float | None = None
                                ) -> tuple[ProtocolDefaults, list[Experiment]]:
    """:func:`load_experiments` of a roadway problem whose arm ``--robot-urdf`` replaces
    (``argument`` from :func:`robot_source_argument`; the workers' loader)."""
    spec = json.loads(argument)
    return load_experiments(spec["problem"], clearance, spec["robot_urdf"])


#: The last family drawn in this process (path, quick) -> Family, for :func:`family_source`.
_FAMILY: dict = {}


def _family(path, quick: bool, clearance: float | None, workers: int = 1
            ) -> tuple[ProtocolDefaults, list[Experiment]]:
    from asdtrrt_ompl.problem.family import load_family
    from asdtrrt_ompl.task.family import family_experiments, generate_family, scene_problems

    spec = load_family(path)
    b = spec.benchmark
    family = generate_family(spec, b.quick_scenes if quick else None, clearance=clearance,
                             workers=workers)
    _FAMILY.clear()
    _FAMILY[(str(Path(path).resolve()), quick)] = family
    base = _roadway_defaults(spec.base)
    protocol = RunProtocol(runs=b.runs, time_limit=b.time_limit,
                           max_iterations=base.protocol.max_iterations, seed=0)
    defaults = ProtocolDefaults(protocol, initial_step=base.initial_step, quick_runs=b.quick_runs,
                                quick_time_limit=b.quick_time_limit, experiments_checked=True,
                                planners=b.planners)
    problems = scene_problems(family, Path(path).parent)
    if clearance is not None:
        from asdtrrt_ompl.problem.safety import with_clearance

        problems = [(name, with_clearance(p, clearance)) for name, p in problems]
    return defaults, family_experiments(problems)


def _roadway_defaults(path) -> ProtocolDefaults:
    from asdtrrt_ompl.problem.roadway import load_problem

    b = load_problem(path).benchmark
    return _defaults(b, b.quick_runs, b.quick_time_limit)


def family_source(problem_path: str | Path, quick: bool, write) -> ExperimentSource | None:
    """Where workers rebuild a campaign's experiments.

    For a family, its scenes (drawn by :func:`load_experiments` in this process) are written
    first through ``write(name, text)`` (into the campaign's ``scenes/``, which must be at
    the same absolute path for Dask workers) and the workers read them from there
    (:func:`load_written_family`); None for any other problem.
    """
    resolved = str(Path(problem_path).resolve())
    family = _FAMILY.get((resolved, quick))
    if family is None:
        return None
    from asdtrrt_ompl.task.family import INDEX, write_family

    index = write_family(family, write)
    return ExperimentSource(loader="asdtrrt_ompl.bench.problem_file:load_written_family",
                            argument=str(Path(index).parent / INDEX))


def load_written_family(index: str, clearance: float | None = None
                        ) -> tuple[ProtocolDefaults | None, list[Experiment]]:
    """The experiments of the family written at ``index`` (its ``family.json``), at the
    scenes' safety clearance or ``clearance`` [mm]."""
    from asdtrrt_ompl.task.family import family_experiments, read_written

    return None, family_experiments(read_written(index, clearance))


def _defaults(b, quick_runs: int, quick_time_limit: float) -> ProtocolDefaults:
    """The defaults of a problem's ``benchmark`` section ``b`` (seed 0)."""
    protocol = RunProtocol(runs=b.runs, time_limit=b.time_limit,
                           max_iterations=b.max_iterations, seed=0)
    return ProtocolDefaults(protocol, initial_step=b.initial_step, quick_runs=quick_runs,
                            quick_time_limit=quick_time_limit)


def _roadway(path, clearance: float | None, robot_urdf=None
             ) -> tuple[ProtocolDefaults, list[Experiment]]:
    from asdtrrt_ompl.problem.roadway import load_problem
    from asdtrrt_ompl.problem.safety import with_clearance
    from asdtrrt_ompl.task.roadway import roadway_experiments

    problem = load_problem(path, robot_urdf=robot_urdf)
    if clearance is not None:
        problem = with_clearance(problem, clearance)
    b = problem.benchmark
    return _defaults(b, b.quick_runs, b.quick_time_limit), list(roadway_experiments(problem))


def _plane2d(path) -> tuple[ProtocolDefaults, list[Experiment]]:
    from asdtrrt_ompl.problem.plane2d import load_plane2d
    from asdtrrt_ompl.task.plane2d import plane2d_experiment

    problem = load_plane2d(path)
    b = problem.benchmark
    defaults = _defaults(b, min(PLANE2D_QUICK_RUNS, b.runs),
                         min(PLANE2D_QUICK_TIME_LIMIT, b.time_limit))
    return defaults, [plane2d_experiment(problem)]
