"""Limits both problem files share: the generated point cloud and the benchmark section.

The roadway loader (:mod:`asdtrrt_ompl.problem.roadway`) and the 2-D map loader
(:mod:`asdtrrt_ompl.problem.plane2d`) refuse values beyond these; the limits that only one
file has stay with it (:mod:`asdtrrt_ompl.problem.roadway_rules`, the top of ``plane2d``).
"""

from __future__ import annotations

#: Most points of a generated point cloud (the roadway's ``point_cloud.count``, the 2-D map's
#: obstacle outlines): memory and generation time stay bounded.
MAX_CLOUD_POINTS = 1_000_000
#: Largest benchmark run count, time limit [s] and iteration cap.
MAX_RUNS = 100_000
MAX_TIME_LIMIT = 1e6
MAX_ITERATIONS = 10**9

__all__ = ["MAX_CLOUD_POINTS", "MAX_ITERATIONS", "MAX_RUNS", "MAX_TIME_LIMIT"]
