"""The generic benchmark from start to finish: AS-DTRRT in anyone's OMPL problem
(``benchmark/generic.py`` is its front end).

Worlds: random 2-D circle worlds and random 4-D and 7-D box worlds
(:mod:`asdtrrt_ompl.task.generic_worlds`, drawn from the seed), plus the project's 2-D map
and the arm's approach query with their experiments' own parameters.  The random worlds add
``ASDTRRT-noGuidance`` (no environment, the same seeds as AS-DTRRT run by run) to show what
the automatic guidance does.  Writes ``summary.md`` (:mod:`.report`), ``benchmark.db``,
``logs/`` and ``command.txt``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from asdtrrt_ompl.bench import (
    ExperimentSource,
    check_experiments,
    quiet_ompl,
    select_planners,
)
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
from asdtrrt_ompl.planners.configs import (
    PlannerConfig,
    default_planner_dir,
    load_planner_configs,
)
from asdtrrt_ompl.studies.campaign_dir import (
    campaign_outputs,
    first_solution_campaign,
    report_campaign,
)
from asdtrrt_ompl.studies.generic.report import UNGUIDED, summary_markdown
from asdtrrt_ompl.task.generic_worlds import load_generic, loader_argument, parse_world_counts

PROG = "generic.py"
PEERS = ("ASDTRRT", "RRTConnect", "RRTConnect+simplify", "BiTRRT+simplify", "RRTstar")
LAYOUT_FILES = ("summary.md", "benchmark.db", "command.txt")
LOADER = "asdtrrt_ompl.task.generic_worlds:load_generic"


@dataclass(frozen=True)
class GenericRequest:
    """What the generic benchmark runs (the flags of ``benchmark/generic.py``).

    ``out`` is the output directory; ``force`` replaces this study's earlier outputs there;
    ``plane2d`` and ``roadway`` are the problem files of the project's own queries (None
    leaves one out); ``command`` is what ``command.txt`` records.
    """

    seed: int
    runs: int
    time_limit: float
    jobs: int
    worlds: str
    plane2d: str | None
    roadway: str | None
    out: Path
    force: bool
    command: str


def _parts(req: GenericRequest, worlds) -> list[tuple]:
    """``(experiment source, experiment names, planners)`` of each campaign to run: the
    random worlds with the unguided twin, the project's own queries without it."""
    peers = tuple(select_planners(load_planner_configs(default_planner_dir()), PEERS))
    # paired with AS-DTRRT run by run: the same seeds, so the rows differ by the guidance
    unguided = PlannerConfig(UNGUIDED, "ASDTRRT", (("auto_environment", False),),
                             source="benchmark/generic.py", seed_group="ASDTRRT")
    own = loader_argument(req.seed, {}, plane2d=req.plane2d, roadway=req.roadway)
    parts = []
    for argument, planners in ((loader_argument(req.seed, worlds) if worlds else None,
                                (*peers[:1], unguided, *peers[1:])), (own, peers)):
        experiments = load_generic(argument)[1] if argument else []
        if experiments:
            check_experiments(experiments)  # a query that cannot be set up: before any file
            parts.append((ExperimentSource(LOADER, argument),
                          tuple(e.name for e in experiments), planners))
    return parts


def run_generic(req: GenericRequest, stop) -> int:
    """Run the benchmark of ``req`` and write its report; the exit status (0, 1 when no run
    finished, 128 + N after a stop by ``stop``, a :class:`~asdtrrt_ompl.bench.StopSignal`)."""
    worlds = parse_world_counts(req.worlds)
    if not worlds and req.plane2d is None and req.roadway is None:
        raise UsageError("nothing to run: no worlds, --no-plane2d and --no-approach")
    outputs = OutputDir(req.out, PROG, Layout(files=LAYOUT_FILES, dirs=("logs",)),
                        "force" if req.force else "new",
                        hint="give a new or empty directory, or --force to replace this "
                        "script's earlier outputs there").check()
    quiet_ompl()
    parts = _parts(req, worlds)
    with campaign_outputs(outputs, stop, PROG, req.command, req.out):
        return _campaigns(req, parts, outputs, stop)


def _campaigns(req: GenericRequest, parts, outputs, stop) -> int:
    logs = []
    for part in parts:
        if stop.flag.is_set():
            break
        logs += first_solution_campaign(outputs, stop, part, req.runs, req.time_limit,
                                        req.seed, req.jobs).log_files
    note = (f"{req.runs} runs per planner and world, {req.time_limit:g} s limit per run, "
            f"{req.jobs} worker process(es) on this machine; campaign and world seed "
            f"{req.seed} (every run's seed derived from it); every planner to its first "
            "solution; random worlds with every planner's defaults (OMPL's discrete motion "
            "validator, a Python checker whose clearance() is a signed distance), the 2-D map "
            "and the approach with their experiments' parameters. Ratios are of medians.")
    return report_campaign(outputs, logs, stop, PROG, req.command, note, summary_markdown)


__all__ = ["GenericRequest", "run_generic"]
