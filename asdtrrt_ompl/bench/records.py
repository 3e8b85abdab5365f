"""What the benchmark records beyond OMPL's own columns, as plain picklable data.

* :class:`RunRecord` / :class:`PlannerRecord`: one run, and every run of one planner of a
  shard, as the log writer (:mod:`asdtrrt_ompl.bench.logfile`) needs them;
* :func:`planner_settings`: what ``plannerConfigs.settings`` shows for a planner — every
  parameter value (our planners' ``parameter_values()``; a wrapped stock planner's values
  read through its getters, since OMPL records only the outer planner's parameters), the
  pipeline's post-processor and budget, which code ran, how the first-solution stop was
  made, its seed group, and the package versions;
* :func:`lost_run`: the record of a run whose worker process died (OMPL's CRASH status) or
  was killed for overrunning its time limit (TIMEOUT, with the time it really took).
"""

from __future__ import annotations

import math
import platform
from dataclasses import dataclass, field
from importlib import metadata

import ompl.base as ob
import ompl.util as ou

from asdtrrt_ompl.planners.base import PythonPlanner
from asdtrrt_ompl.planners.configs import PlannerConfig
from asdtrrt_ompl.planners.pipeline import PostProcessed
from asdtrrt_ompl.planners.registry import implementation_of, stock_params

#: OMPL's ``status`` enum, as the log writes it (``docs/ompl-2.0.1-notes.md``).
STATUS_TIMEOUT = 4
STATUS_EXACT = 6
STATUS_CRASH = 7
#: Distributions whose versions every planner's settings record.
VERSIONED = ("asdtrrt-ompl", "ompl", "pin", "coal", "toppra", "numpy")


@dataclass(frozen=True)
class RunEvent:
    """One finished (or lost) run, for progress displays.

    Attributes
    ----------
    experiment, planner : str
        Experiment name and the planner's display name.
    run : int
        Global run index.
    status : int
        OMPL's status of the run (:data:`STATUS_EXACT`, :data:`STATUS_CRASH`, ...).
    time : float
        Its solve time [s].
    shard : int
        The shard that ran it.
    """

    experiment: str
    planner: str
    run: int
    status: int
    time: float
    shard: int


@dataclass
class RunRecord:
    """One run as the log holds it: ``props`` are ``"name TYPE" -> text`` pairs."""

    planner: int
    run: int
    name: str
    common: dict[str, str]
    props: dict[str, str]
    progress_names: list[str] = field(default_factory=list)
    progress: list[dict[str, str]] = field(default_factory=list)


@dataclass
class PlannerRecord:
    """Every recorded run of one planner of a shard."""

    name: str
    common: dict[str, str] = field(default_factory=dict)
    runs: list[dict[str, str]] = field(default_factory=list)
    progress_names: list[str] = field(default_factory=list)
    progress: list[list[dict[str, str]]] = field(default_factory=list)

    def add(self, rec: RunRecord) -> None:
        """Append ``rec``; its settings complete the planner's (a lost first run has few)."""
        self.name = rec.name or self.name
        self.common = {**self.common, **rec.common}
        self.runs.append(rec.props)
        if rec.progress_names:
            self.progress_names = sorted(set(self.progress_names) | set(rec.progress_names))
        self.progress.append(rec.progress)


# -- log values ---------------------------------------------------------------------------
def property_name(key: str) -> str:
    """A counter name that survives the log format and SQL (letters, digits, spaces)."""
    cleaned = "".join(c if c.isalnum() else " " for c in key)
    return " ".join(cleaned.split()) or "value"


def log_value(x) -> str:
    """A log value: the log is split on '; ' (and progress on ','), so neither may appear."""
    if isinstance(x, bool):
        return "1" if x else "0"
    if isinstance(x, float):
        return repr(x) if math.isfinite(x) else ("inf" if x > 0 else "nan")
    return " ".join(str(x).replace(";", " ").replace(",", " ").split())


def _setting(x) -> str:
    """A parameter value for the settings: stable text (no addresses of objects)."""
    if x is None or isinstance(x, bool | int | float | str):
        return log_value(x) if x is not None else "none"
    return type(x).__qualname__


# -- planners -----------------------------------------------------------------------------
def planner_chain(planner: ob.Planner) -> list[ob.Planner]:
    """``planner`` and the planners it wraps (``.inner``), outermost first."""
    chain = [planner]
    while getattr(chain[-1], "inner", None) is not None and len(chain) < 8:
        chain.append(chain[-1].inner)
    return chain


def stock_parameter_values(planner: ob.Planner) -> dict[str, object]:
    """A C++ planner's parameters read through its getters (``range`` ← ``getRange()``)."""
    if not (type(planner).__module__ or "").startswith("ompl."):
        return {}
    out = {}
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)  # BITstar warns that some getters are obsolete
    try:
        for name, setter in stock_params(type(planner)).items():
            getter = getattr(planner, "get" + setter[3:], None)
            if not callable(getter):
                continue
            try:
                out[name] = getter()
            except (TypeError, ValueError, RuntimeError):
                continue
    finally:
        ou.setLogLevel(level)
    return out


def parameter_values(planner: ob.Planner) -> dict[str, object]:
    """Every parameter value of one (unwrapped) planner, as far as it can be read."""
    if isinstance(planner, PythonPlanner):
        return dict(planner.parameter_values())
    return stock_parameter_values(planner)


def package_versions() -> dict[str, str]:
    """``version <distribution>`` for the packages a result depends on, and Python's."""
    out = {}
    for dist in VERSIONED:
        try:
            out[f"version {dist}"] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[f"version {dist}"] = "not installed"
    out["version python"] = platform.python_version()
    return out


def planner_settings(config: PlannerConfig, planner: ob.Planner, stop_how: str,
                     first_solution: bool) -> dict[str, str]:
    """The settings recorded for ``config`` (made into ``planner``, after a run).

    Keys OMPL records itself for an unwrapped stock planner (its declared parameters) are
    added to these by the runner; for a wrapped planner these are the only record.
    """
    chain = planner_chain(planner)
    core = chain[-1]
    out = {f"{k}": _setting(v) for k, v in sorted(parameter_values(core).items())}
    for p in chain:
        if isinstance(p, PostProcessed):
            out["postprocess"] = p.method
            out["postprocess budget"] = log_value(float(p.budget))
    out.update({
        "planner": config.planner,
        "implementation": implementation_of(core),
        "first solution stop": stop_how,
        "protocol": "first solution" if first_solution else "equal time",
    })
    if config.factory is not None:
        out["factory"] = log_value(config.factory)
    if config.seed_group is not None:
        out["seed group"] = log_value(config.seed_group)
    out.update(package_versions())
    return out


def ompl_name(config: PlannerConfig) -> str:
    """The planner's name as OMPL's Benchmark logs it (its kind, then the display name)."""
    return "geometric_" + config.display_name


def lost_run(config: PlannerConfig, index: int, run: int, status: int, elapsed: float,
             limit: float, message: str, extra: dict[str, str],
             settings: dict[str, str] | None = None) -> RunRecord:
    """The record of a run that OMPL never finished recording.

    ``settings`` are those its worker reported for the run before it started (the settings
    of a finished run of the planner, so both are one ``plannerConfigs`` row).

    ``status`` is :data:`STATUS_CRASH` (the worker process died: the time is capped at the
    limit, as for a Python planner's exception) or :data:`STATUS_TIMEOUT` (killed after
    overrunning the limit: the time is what the run took until then, as OMPL would have
    measured it).
    """
    time_s = min(elapsed, limit) if status == STATUS_CRASH else elapsed
    props = {"status ENUM": str(status), "solved BOOLEAN": "0",
             "approximate solution BOOLEAN": "0", "time REAL": log_value(float(time_s)),
             "run INTEGER": str(run), **extra}
    key = "crash message VARCHAR" if status == STATUS_CRASH else "note VARCHAR"
    props[key] = log_value(message)[:400]
    common = {"planner": config.planner, **(settings or {})}
    return RunRecord(planner=index, run=run, name=ompl_name(config), common=common, props=props)


__all__ = ["STATUS_CRASH", "STATUS_EXACT", "STATUS_TIMEOUT", "PlannerRecord", "RunEvent",
           "RunRecord",
           "log_value", "lost_run", "ompl_name", "package_versions", "parameter_values",
           "planner_chain", "planner_settings", "property_name", "stock_parameter_values"]
