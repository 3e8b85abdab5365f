"""What the benchmark adds to each run's record beyond OMPL's own properties.

OMPL records time, memory, status and the solution's measures; a run of this benchmark also
records (:func:`run_extras`) its run and shard numbers and seeds, the planner's counters (a
Python planner's ``counters``, e.g. AS-DTRRT's checks), its last error, the innermost
planner's graph size, the experiment's path metrics, and (:func:`run_metrics`) the
experiment's per-run metrics such as a checker's own call counts.  A metric that fails is
logged and left out: it never loses the run.
"""

from __future__ import annotations

import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou

from asdtrrt_ompl.bench.records import log_value, property_name
from asdtrrt_ompl.ompl_bridge.convert import make_path


def run_metrics(ss: og.SimpleSetup, experiment) -> dict[str, str]:
    """The experiment's per-run properties (``Experiment.run_metrics``), as log values."""
    try:
        metrics = experiment.run_metrics(ss)
    except Exception as exc:  # noqa: BLE001 - a metric bug must not lose the run
        ou.OMPL_WARN(f"{experiment.name}: run metrics failed: {type(exc).__name__}: {exc}")
        return {}
    return {key: log_value(float(value)) for key, value in metrics.items()}


def planner_counters(chain: list[ob.Planner]) -> dict:
    """The first planner of ``chain`` (outermost first) that keeps ``counters``: a copy."""
    for p in chain:
        counters = getattr(p, "counters", None)
        if isinstance(counters, dict):
            return dict(counters)
    return {}


def planner_error(chain: list[ob.Planner]) -> str | None:
    """The first ``last_error`` a planner of ``chain`` reports, or None."""
    for p in chain:
        error = getattr(p, "last_error", None)
        if error:
            return error
    return None


def run_extras(ss: og.SimpleSetup, experiment, run: int, seed: int | None, global_seed: int,
            values, graph, counters: dict, error: str | None, shard: int) -> dict[str, str]:
    """The properties a run's record adds (module docstring), as OMPL log values;
    ``values`` is the returned path (K, D) or None."""
    out = {"run INTEGER": str(run), "shard INTEGER": str(shard),
           "global seed INTEGER": str(global_seed)}
    if seed is not None:
        out["seed INTEGER"] = str(seed)
    for key, value in sorted(counters.items()):
        try:
            out[f"{property_name(key)} REAL"] = log_value(float(value))
        except (TypeError, ValueError):
            continue
    if error:
        out["crash message VARCHAR"] = log_value(error)[:400]
    if graph is not None:
        out["graph states INTEGER"], out["graph motions INTEGER"] = map(str, graph)
    if values is not None and len(values):
        si = ss.getSpaceInformation()
        try:
            metrics = experiment.path_metrics(ss, make_path(si, values))
        except Exception as exc:  # noqa: BLE001 - a metric bug must not lose the run
            ou.OMPL_WARN(f"{experiment.name}: path metrics failed: {type(exc).__name__}: {exc}")
            metrics = {}
        for key, value in metrics.items():
            out[key] = log_value(float(value))
    return out


__all__ = ["planner_counters", "planner_error", "run_extras", "run_metrics"]
