"""Problem file → (its protocol defaults, experiments): the default experiment source of a
campaign (:class:`~asdtrrt_ompl.bench.spec.ExperimentSource`).

The kind of problem is read from the file's top-level keys: a roadway problem has ``robot``
(experiments from :func:`asdtrrt_ompl.task.roadway.roadway_experiments`), a 2-D map has
``bounds`` (one experiment from :func:`asdtrrt_ompl.task.plane2d.plane2d_experiment`).  Problem
modules are imported only for the kind asked for, so a 2-D benchmark does not pay for
Pinocchio and coal.
"""

from __future__ import annotations

import json
from pathlib import Path

from asdtrrt_ompl.bench.spec import ProtocolDefaults, RunProtocol
from asdtrrt_ompl.errors import ProblemError, UsageError
from asdtrrt_ompl.problem.fields import read_yaml
from asdtrrt_ompl.task.experiment import Experiment

#: ``--quick`` preset of a 2-D map, whose file has no quick section: a few short runs.
PLANE2D_QUICK_RUNS = 3
PLANE2D_QUICK_TIME_LIMIT = 5.0


def problem_kind(path: str | Path) -> str:
    """``"roadway"`` or ``"plane2d"``, from the file's top-level keys."""
    fields, _ = read_yaml(path)
    if fields.has("robot"):
        return "roadway"
    if fields.has("bounds"):
        return "plane2d"
    raise ProblemError(f"{path}: <top level>: not a known problem (a roadway problem has "
                       "'robot', a 2-D map has 'bounds')")


def load_experiments(problem_path: str | Path, clearance: float | None = None,
                     robot_urdf: str | Path | None = None
                     ) -> tuple[ProtocolDefaults, list[Experiment]]:
    """Read a problem file into its protocol defaults and experiments.

    ``clearance`` [mm] replaces a roadway problem's ``safety.clearance`` (``--clearance``,
    validated as the file's value), ``robot_urdf`` its arm (``--robot-urdf``).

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
