"""The 2-D map as a benchmark experiment: its query, AS-DTRRT's point-cloud environment and
the paper's Table 2 protocol parameters (§3.1.3)."""

from __future__ import annotations

from pathlib import Path

from asdtrrt_ompl.ompl_bridge.plane2d import make_setup
from asdtrrt_ompl.planners.environment import NoEnvironment, PointCloudEnvironment
from asdtrrt_ompl.problem.plane2d import Plane2DProblem, obstacle_cloud
from asdtrrt_ompl.task.experiment import Experiment


def make_environment(problem: Plane2DProblem, cell: float | None = None
                     ) -> PointCloudEnvironment | NoEnvironment:
    """The :class:`PointCloudEnvironment` of the map's obstacle outlines.

    ``cell`` (mm) is the bucket width; default twice the initial step, which is the
    neighbourhood radius AS-DTRRT uses by default.  A map without obstacles has nothing to
    guide by: :class:`NoEnvironment` (no repulsion, ``N_obs = 0``).
    """
    cloud = obstacle_cloud(problem)
    if len(cloud) == 0:
        return NoEnvironment()
    return PointCloudEnvironment(cloud, cell or 2.0 * problem.benchmark.initial_step)


def asdtrrt_params(problem: Plane2DProblem) -> dict:
    """AS-DTRRT keywords for this map under the paper's protocol.

    ``step_size`` and ``max_iterations`` come from the ``benchmark:`` section.  ``d_obs``
    follows eq (11)'s definition of D_obs, "the maximum reasonable number of obstacle points
    in the neighbourhood": the points a straight obstacle outline through the centre of the
    neighbourhood ball (radius ``2 S0``, the planner's default) leaves in the cloud,
    ``2 * radius / cloud_spacing``.  So ``delta`` is about ``exp(-1)`` beside one wall and
    smaller in clutter.
    """
    s0 = problem.benchmark.initial_step
    radius = 2.0 * s0
    return {
        "step_size": s0,
        "max_iterations": problem.benchmark.max_iterations,
        "radius": radius,
        "d_obs": 2.0 * radius / problem.cloud_spacing,
        "environment": make_environment(problem),
    }


def plane2d_experiment(problem: Plane2DProblem) -> Experiment:
    """The map's one query as an :class:`Experiment`.

    Every planner that takes a step grows its tree in steps of the protocol's S0 (the
    paper's 10 mm: "the core parameters of the comparison algorithms are matched"):
    AS-DTRRT's ``step_size`` (with the rest of :func:`asdtrrt_params`), the RRT family's
    ``range``.
    """
    from asdtrrt_ompl.planners.registry import planner_params as accepted

    def planner_params(name: str) -> dict:
        known = accepted(name) or frozenset()
        wanted = {"range": problem.benchmark.initial_step}
        if "environment" in known:
            wanted.update(asdtrrt_params(problem))
        return {k: v for k, v in wanted.items() if k in known}

    def path_metrics(setup, path) -> dict[str, float]:
        # The state is the point itself, in mm: its path is the "end-effector" path.
        return {"ee path length mm REAL": float(path.length())}

    return Experiment(
        name=problem.name, make_setup=lambda: make_setup(problem),
        planner_params=planner_params, path_metrics=path_metrics,
        description=f"2-D map {Path(problem.file).name}: {list(problem.start)} -> "
                    f"{list(problem.goal)} mm")
