"""One place that hands out planners by name.

Three kinds of planner share one namespace:

* **stock** — every ``ompl.base.Planner`` class that ``ompl.geometric`` binds, by its OMPL
  name (``RRTConnect``, ``RRTstar``, ``AORRTC``, …);
* **ours** — ``ASDTRRT`` and ``BiTRRT`` from this package.  A stock planner of the same name
  wins, so "BiTRRT" is OMPL's C++ planner as soon as a wheel binds it, and ours until then;
* **plugins** — callables ``factory(si, **params) -> ompl.base.Planner`` registered by any
  installed distribution under the entry-point group ``asdtrrt_ompl.planners``::

      [project.entry-points."asdtrrt_ompl.planners"]
      MyPlanner = "my_package.planner:MyPlanner"

  A plugin cannot shadow a built-in name (it is skipped with a warning).

Parameters use OMPL's names.  The Python bindings cannot convert a stock planner's
``params()`` (``ParamSet`` is unbound in ompl 2.0.1), so a stock parameter is set through
the setter OMPL's ``declareParam`` uses for it (``goal_bias`` → ``setGoalBias``;
``delay_collision_checking`` → ``setDelayCC``, …).  The key ``display_name`` renames any
planner (``planner.setName``), so an ablation gets its own name in the benchmark database.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import inspect
import re
import warnings
from collections.abc import Callable
from typing import Any

import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.errors import (
    PlannerParamError,
    PlannerUnavailableError,
    UnknownPlannerError,
    did_you_mean,
)
from asdtrrt_ompl.planners.params import ParamTable

ENTRY_POINT_GROUP = "asdtrrt_ompl.planners"
DISPLAY_NAME = "display_name"

# Our planners, imported only when asked for (module, class).
_OURS: dict[str, tuple[str, str]] = {
    "ASDTRRT": ("asdtrrt_ompl.planners.asdtrrt", "ASDTRRT"),
    "BiTRRT": ("asdtrrt_ompl.planners.bitrrt", "BiTRRT"),
}

# OMPL parameter names whose setter is not simply "set" + CamelCase(name).
_SETTER_ALIASES: dict[str, str] = {
    "delay_collision_checking": "setDelayCC",
    "use_k_nearest": "setKNearest",
    "use_admissible_heuristic": "setAdmissibleCostToCome",
    "ordering_batch_size": "setBatchSize",
    "number_sampling_attempts": "setNumSamplingAttempts",
}
# Setters that take objects, not scalar parameters.
_NOT_PARAMS = {"setProjectionEvaluator", "setDefaultConnectionStrategy", "setNearestNeighbors",
               "setName", "setProblemDefinition"}


# -- discovery ----------------------------------------------------------------------------
def stock_planner_classes() -> dict[str, type]:
    """``ompl.geometric``'s planner classes by OMPL name."""
    out = {}
    for name in dir(og):
        obj = getattr(og, name)
        if isinstance(obj, type) and issubclass(obj, ob.Planner):
            out[name] = obj
    return out


def plugin_entry_points() -> dict[str, importlib.metadata.EntryPoint]:
    """Entry points of the ``asdtrrt_ompl.planners`` group, minus those shadowing built-ins."""
    builtin = set(stock_planner_classes()) | set(_OURS)
    out = {}
    for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        if ep.name in builtin:
            warnings.warn(f"planner plugin {ep.name!r} ({ep.value}) ignored: the name is "
                          "already a built-in planner", stacklevel=2)
            continue
        out[ep.name] = ep
    return out


def planner_names() -> list[str]:
    """Every planner name :func:`make_planner` knows, sorted."""
    return sorted(set(stock_planner_classes()) | set(_OURS) | set(plugin_entry_points()))


def _unknown(name: str) -> UnknownPlannerError:
    known = planner_names()
    return UnknownPlannerError(f"unknown planner {name!r}{did_you_mean(name, known)}; "
                               "known planners: " + ", ".join(known))


def _snake(camel: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", camel).lower()


def stock_params(cls: type) -> dict[str, str]:
    """OMPL parameter name -> setter name, for a stock planner class."""
    setters = {m for m in dir(cls) if m.startswith("set") and len(m) > 3
               and m not in _NOT_PARAMS and not hasattr(ob.Planner, m)}
    out = {key: setter for key, setter in _SETTER_ALIASES.items() if setter in setters}
    aliased = set(out.values())
    for setter in setters - aliased:
        out[_snake(setter[3:])] = setter
    return out


def _our_factory(name: str) -> type:
    module, attr = _OURS[name]
    try:
        return getattr(importlib.import_module(module), attr)
    except ModuleNotFoundError as exc:
        if exc.name != module:  # a missing dependency inside it is a real bug: say so
            raise
        raise PlannerUnavailableError(f"planner {name!r} is not available: module {module} "
                                      "does not exist") from None


def _resolve(name: str) -> tuple[str, Callable[..., ob.Planner]]:
    """Return (kind, factory) for a planner name; kind is 'stock', 'ours' or 'plugin'."""
    stock = stock_planner_classes()
    if name in stock:
        return "stock", stock[name]
    if name in _OURS:
        return "ours", _our_factory(name)
    ep = plugin_entry_points().get(name)
    if ep is None:
        raise _unknown(name)
    try:
        return "plugin", ep.load()
    except Exception as exc:  # noqa: BLE001 - any failure to import the plugin
        raise PlannerUnavailableError(f"planner plugin {name!r} ({ep.value}) failed to load: "
                                      f"{type(exc).__name__}: {exc}") from exc


def _keyword_params(factory: Callable) -> frozenset[str] | None:
    """Keyword names a Python factory accepts, or None when it takes ``**kwargs``.

    The suite's planners declare their parameters in a ``PARAMS`` table
    (:mod:`~asdtrrt_ompl.planners.params`): that table is the answer, plus ``seed``.
    """
    table = getattr(factory, "PARAMS", None)
    if isinstance(table, ParamTable):
        return frozenset(table.names()) | {"seed"}
    try:
        sig = inspect.signature(factory)
    except (TypeError, ValueError):
        return None
    params = list(sig.parameters.values())
    if any(p.kind is p.VAR_KEYWORD for p in params):
        return None
    # The first parameter is the SpaceInformation; "name" is set via display_name.
    names = [p.name for p in params[1:]
             if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    return frozenset(names) - {"name"}


def planner_table(name: str) -> ParamTable | None:
    """The declared parameter table of planner ``name`` (None for stock planners, plugins
    without one, or a planner whose code cannot be loaded)."""
    try:
        kind, factory = _resolve(name)
    except PlannerUnavailableError:
        return None
    table = getattr(factory, "PARAMS", None) if kind != "stock" else None
    return table if isinstance(table, ParamTable) else None


def planner_params(name: str) -> frozenset[str] | None:
    """Parameter names planner ``name`` accepts (besides ``display_name``).

    Returns None when they cannot be known without running the code (a plugin taking
    ``**kwargs``, or a planner whose code cannot be loaded).
    """
    try:
        kind, factory = _resolve(name)
    except PlannerUnavailableError:
        return None
    if kind == "stock":
        return frozenset(stock_params(factory))
    return _keyword_params(factory)


# -- making -------------------------------------------------------------------------------
def make_planner(name: str, si: ob.SpaceInformation, /, **params: Any) -> ob.Planner:
    """Make planner ``name`` for ``si`` with OMPL-named parameters.

    Parameters
    ----------
    name : str
        An OMPL planner name (``RRTConnect``, ``RRTstar``, …), ``ASDTRRT``, ``BiTRRT``, or a
        plugin's name; :func:`planner_names` lists them.
    si : ompl.base.SpaceInformation
        The space the planner works in.
    **params
        Planner parameters by OMPL name (``range=0.1``, ``goal_bias=0.05``, …);
        ``display_name="X"`` renames the planner.

    Returns
    -------
    ompl.base.Planner

    Raises
    ------
    UnknownPlannerError
        For an unknown name; the message lists the known ones.
    PlannerParamError
        For an unknown parameter (listing the planner's parameters) or a rejected value.
    PlannerUnavailableError
        When the planner's code cannot be loaded.
    """
    display = params.pop(DISPLAY_NAME, None)
    if display is not None and (not isinstance(display, str) or not display.strip()):
        raise PlannerParamError(f"{name}: {DISPLAY_NAME} must be a non-empty string, "
                                f"got {display!r}")
    kind, factory = _resolve(name)
    planner = _make_stock(name, factory, si, params) if kind == "stock" else \
        _make_python(name, factory, si, params)
    if not isinstance(planner, ob.Planner):
        raise PlannerUnavailableError(f"planner {name!r}: its factory returned "
                                      f"{type(planner).__name__}, not an ompl.base.Planner")
    if display is not None:
        planner.setName(display)
    return planner


def _unknown_param(name: str, key: str, known) -> PlannerParamError:
    listed = ", ".join(sorted(known)) or "none"
    return PlannerParamError(f"{name}: unknown parameter {key!r} (known: {listed}; "
                             f"and {DISPLAY_NAME})")


def _make_stock(name: str, cls: type, si, params: dict) -> ob.Planner:
    setters = stock_params(cls)
    for key in params:
        if key not in setters:
            raise _unknown_param(name, key, setters)
    planner = cls(si)
    for key, value in params.items():
        try:
            getattr(planner, setters[key])(value)
        except TypeError:
            raise PlannerParamError(f"{name}: parameter {key} = {value!r} has the wrong type "
                                    f"for {setters[key]}") from None
    return planner


def _make_python(name: str, factory: Callable, si, params: dict) -> ob.Planner:
    table = getattr(factory, "PARAMS", None)
    if isinstance(table, ParamTable):
        table.refuse_renamed(name, params)
    known = _keyword_params(factory)
    if known is not None:
        for key in params:
            if key not in known:
                raise _unknown_param(name, key, known)
    try:
        return factory(si, **params)
    except (TypeError, ValueError) as exc:
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        prefix = "" if message.startswith(name) else f"{name}: "
        raise PlannerParamError(prefix + message) from exc


def implementation_of(planner: ob.Planner) -> str:
    """Which code a planner object runs, for the benchmark record.

    Returns
    -------
    str
        ``"ompl.geometric (C++)"`` for a stock planner, ``"asdtrrt_ompl (Python)"`` for ours,
        ``"<top-level package> (Python)"`` for a Python plugin.
    """
    module = type(planner).__module__ or ""
    if module.startswith("ompl."):
        public = module.replace("._ompl", "").replace("ompl..", "ompl.")
        return f"{public} (C++)"
    return f"{module.split('.')[0]} (Python)"
