"""Problem file → (benchmark protocol, experiments), for ``benchmark/run.py``.

The kind of problem is read from the file's top-level keys: a roadway problem has ``robot``
(experiments from :func:`asdtrrt_ompl.task.plan.roadway_experiments`), a 2-D map has ``bounds``
(one experiment from :mod:`asdtrrt_ompl.problem.plane2d`).  Problem modules are imported only for the
kind asked for, so a 2-D benchmark does not pay for Pinocchio and coal.
"""

from __future__ import annotations

from pathlib import Path

from asdtrrt_ompl.bench.experiment import Experiment
from asdtrrt_ompl.bench.spec import Protocol
from asdtrrt_ompl.errors import ProblemError
from asdtrrt_ompl.problem.fields import read_yaml

#: ``--quick`` preset of a 2-D map, whose file has no quick section: a few short runs.
PLANE2D_QUICK_RUNS = 3
PLANE2D_QUICK_TIME_LIMIT = 5.0

# Planners whose step is set to the protocol's initial step on the 2-D map, so every planner
# grows its tree in steps of the paper's S0 (10 mm): AS-DTRRT's S0 is ``step_size``, the RRT
# family's is ``range``.
_STEP_PARAM = {"ASDTRRT": "step_size"}


def problem_kind(path: str | Path) -> str:
    """``"roadway"`` or ``"plane2d"``, from the file's top-level keys."""
    fields, _ = read_yaml(path)
    if fields.has("robot"):
        return "roadway"
    if fields.has("bounds"):
        return "plane2d"
    raise ProblemError(f"{path}: <top level>: not a known problem (a roadway problem has "
                       "'robot', a 2-D map has 'bounds')")


def load_experiments(problem_path: str | Path) -> tuple[Protocol, list[Experiment]]:
    """Read a problem file into its benchmark protocol and experiments.

    Raises
    ------
    ProblemError
        One line naming the file and the bad field.
    """
    kind = problem_kind(problem_path)
    if kind == "plane2d":
        return _plane2d(problem_path)
    return _roadway(problem_path)


def _roadway(path) -> tuple[Protocol, list[Experiment]]:
    from asdtrrt_ompl.problem.roadway import load_problem

    problem = load_problem(path)
    try:
        from asdtrrt_ompl.task.plan import roadway_experiments
    except ModuleNotFoundError as exc:
        if exc.name != "asdtrrt_ompl.task.plan":
            raise
        raise ProblemError(f"{path}: the roadway experiments need asdtrrt_ompl.task.plan, which "
                           "is not written yet") from None
    b = problem.benchmark
    protocol = Protocol(runs=b.runs, time_limit=b.time_limit, initial_step=b.initial_step,
                        max_iterations=b.max_iterations, quick_runs=b.quick_runs,
                        quick_time_limit=b.quick_time_limit)
    return protocol, list(roadway_experiments(problem))


def _plane2d(path) -> tuple[Protocol, list[Experiment]]:
    from asdtrrt_ompl.problem import plane2d

    problem = plane2d.load_plane2d(path)
    b = problem.benchmark
    protocol = Protocol(runs=b.runs, time_limit=b.time_limit, initial_step=b.initial_step,
                        max_iterations=b.max_iterations, quick_runs=min(PLANE2D_QUICK_RUNS, b.runs),
                        quick_time_limit=min(PLANE2D_QUICK_TIME_LIMIT, b.time_limit))

    def planner_params(name: str) -> dict:
        from asdtrrt_ompl.planners.registry import planner_params as accepted

        known = accepted(name) or frozenset()
        key = _STEP_PARAM.get(name, "range")
        params = {key: b.initial_step} if key in known else {}
        if "environment" in known:
            params["environment"] = plane2d.make_environment(problem)
        return params

    def path_metrics(setup, path) -> dict[str, float]:
        # The state is the point itself, in mm: its path is the "end-effector" path.
        return {"ee path length mm REAL": float(path.length())}

    experiment = Experiment(
        name=problem.name, make_setup=lambda: plane2d.make_setup(problem),
        planner_params=planner_params, path_metrics=path_metrics,
        description=f"2-D map {Path(path).name}: {list(problem.start)} -> {list(problem.goal)} mm")
    return protocol, [experiment]
