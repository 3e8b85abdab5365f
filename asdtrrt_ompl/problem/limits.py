"""Limits both problem files share: the generated point cloud and the benchmark section.

The roadway loader (:mod:`asdtrrt_ompl.problem.roadway`) and the 2-D map loader
(:mod:`asdtrrt_ompl.problem.plane2d`) refuse values beyond these; the limits that only one
file has stay with it (:mod:`asdtrrt_ompl.problem.roadway_rules`, the top of ``plane2d``).
"""

from __future__ import annotations

import math
from numbers import Real

#: Most points of a generated point cloud (the roadway's ``point_cloud.count``, the 2-D map's
#: obstacle outlines): memory and generation time stay bounded.
MAX_CLOUD_POINTS = 1_000_000
#: Largest benchmark run count, time limit [s] and iteration cap.
MAX_RUNS = 100_000
MAX_TIME_LIMIT = 1e6
MAX_ITERATIONS = 10**9


def time_limit_error(value: object, shown: str | None = None) -> str | None:
    """Why ``value`` is not a time limit [s] (a few words), or None when it is one: a
    number, positive, finite and at most :data:`MAX_TIME_LIMIT`.

    The one rule of every entry point: the command line's ``--time``, the problem files'
    ``time_limit`` and the Python API's ``time_limit``.  ``shown`` is how the message quotes
    the value (the text given; ``value`` itself by default).
    """
    shown = str(value)[:30] if shown is None else shown
    if isinstance(value, bool) or not isinstance(value, Real):
        return f"expected a number of seconds, got {shown!r}"
    try:
        number = float(value)
    except OverflowError:  # a 400-digit integer
        number = math.inf
    if not (math.isfinite(number) and 0 < number <= MAX_TIME_LIMIT):
        return f"must be a positive finite number of seconds of at most {MAX_TIME_LIMIT:g}, " \
               f"got {shown}"
    return None


def read_time_limit(section, key: str, default: object = ...) -> float:
    """A problem file's time limit ``section[key]`` [s], checked by :func:`time_limit_error`.

    ``section`` is the file's section (:class:`asdtrrt_ompl.problem.fields.Fields`): a bad
    value is its one-line :class:`~asdtrrt_ompl.errors.ProblemError` naming file and field.
    """
    value = section.raw(key, default)
    why = time_limit_error(value)
    if why is not None:
        raise section.error(key, why)
    return float(value)


__all__ = ["MAX_CLOUD_POINTS", "MAX_ITERATIONS", "MAX_RUNS", "MAX_TIME_LIMIT",
           "read_time_limit", "time_limit_error"]
