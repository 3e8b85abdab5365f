"""asdtrrt-ompl: AS-DTRRT and friends as OMPL planners, for a pipe-carrying mining arm.

The task API (:mod:`asdtrrt_ompl.api`)::

    from asdtrrt_ompl import load_problem, plan_task, export_scene, replay

and the planners (``ASDTRRT``, ``BiTRRT``, ``make_planner``, ``PostProcessed``, ``shorten``).
The public names are imported lazily so that ``import asdtrrt_ompl`` stays cheap and a
module's import cost is paid only by who uses it.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

_PUBLIC = {
    "ASDTRRT": "asdtrrt_ompl.planners.asdtrrt",
    "BiTRRT": "asdtrrt_ompl.planners.bitrrt",
    "make_planner": "asdtrrt_ompl.planners.registry",
    "planner_names": "asdtrrt_ompl.planners.registry",
    "implementation_of": "asdtrrt_ompl.planners.registry",
    "load_planner_configs": "asdtrrt_ompl.planners.configs",
    "PlannerConfig": "asdtrrt_ompl.planners.configs",
    "PostProcessed": "asdtrrt_ompl.planners.pipeline",
    "shorten": "asdtrrt_ompl.planners.cuts",
    "load_problem": "asdtrrt_ompl.problem.roadway",
    "plan_task": "asdtrrt_ompl.api",
    "replay": "asdtrrt_ompl.api",
    "export_scene": "asdtrrt_ompl.api",
    "PlanResult": "asdtrrt_ompl.api",
    "Replay": "asdtrrt_ompl.api",
    "ProblemError": "asdtrrt_ompl.errors",
    "AsdtrrtError": "asdtrrt_ompl.errors",
}

__all__ = sorted(_PUBLIC)


def __getattr__(name: str):
    module = _PUBLIC.get(name)
    if module is None:
        raise AttributeError(f"module 'asdtrrt_ompl' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
