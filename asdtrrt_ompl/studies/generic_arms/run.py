"""The generic-arms benchmark from start to finish: AS-DTRRT on published arms, as a new
OMPL user runs it (``benchmark/generic_arms.py`` is its front end).

Arms of ``example-robot-data`` in a few scenes, each with its queries and checker variants
(:mod:`asdtrrt_ompl.task.generic_arms`); writes ``summary.md`` (:mod:`.report`),
``benchmark.db``, ``logs/`` and ``command.txt``.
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
from asdtrrt_ompl.errors import CommandError, UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout, OutputDir
from asdtrrt_ompl.planners.configs import default_planner_dir, load_planner_configs
from asdtrrt_ompl.studies.campaign_dir import (
    campaign_outputs,
    first_solution_campaign,
    report_campaign,
)
from asdtrrt_ompl.studies.generic_arms.report import summary_markdown
from asdtrrt_ompl.task import arm_models
from asdtrrt_ompl.task.arm_checker import AUDIT_FACTOR, CHECKERS, RESOLUTION
from asdtrrt_ompl.task.arm_scenes import SCENES
from asdtrrt_ompl.task.generic_arms import campaign_argument, load_arms, parse_names

PROG = "generic_arms.py"
LAYOUT_FILES = ("summary.md", "benchmark.db", "command.txt")
LOADER = "asdtrrt_ompl.task.generic_arms:load_arms"


@dataclass(frozen=True)
class ArmsRequest:
    """What the generic-arms benchmark runs (the flags of ``benchmark/generic_arms.py``):
    comma-separated ``arms``, ``scenes``, ``checkers`` and ``planners``; ``queries`` per arm
    and scene; ``out``, ``force`` and the ``command`` that ``command.txt`` records."""

    seed: int
    runs: int
    time_limit: float
    jobs: int
    arms: str
    scenes: str
    queries: int
    checkers: str
    planners: str
    out: Path
    force: bool
    command: str


def _setup(req: ArmsRequest):
    """``(experiment source, experiment names, planners)``, every input checked."""
    arms = parse_names(req.arms, list(arm_models.CATALOGUE), "--arms")
    scenes = parse_names(req.scenes, list(SCENES), "--scenes")
    checkers = parse_names(req.checkers, list(CHECKERS), "--checkers")
    planners = tuple(select_planners(load_planner_configs(default_planner_dir()),
                                     req.planners))
    share = arm_models.robot_data_share()
    if share is None:
        raise UsageError("example-robot-data (the UR5 and Panda files) is not installed; "
                         f"install the extra: {arm_models.INSTALL_HINT}")
    specs = [arm_models.catalogue_arm(a, share) for a in arms]
    try:
        argument = campaign_argument(specs, scenes, checkers, req.seed, req.queries)
    except (ValueError, RuntimeError) as exc:
        raise CommandError(f"cannot make the queries: {str(exc).splitlines()[0]}") from exc
    experiments = load_arms(argument)[1]
    check_experiments(experiments)  # a query that cannot be set up: before any file
    return (ExperimentSource(LOADER, argument), tuple(e.name for e in experiments),
            planners)


def run_arms(req: ArmsRequest, stop) -> int:
    """Run the benchmark of ``req`` and write its report; the exit status (0, 1 when no run
    finished, 128 + N after a stop by ``stop``, a :class:`~asdtrrt_ompl.bench.StopSignal`)."""
    outputs = OutputDir(req.out, PROG, Layout(files=LAYOUT_FILES, dirs=("logs",)),
                        "force" if req.force else "new",
                        hint="give a new or empty directory, or --force to replace this "
                        "script's earlier outputs there").check()
    quiet_ompl()
    source, names, planners = _setup(req)
    with campaign_outputs(outputs, stop, PROG, req.command, req.out):
        return _campaign(req, source, names, planners, outputs, stop)


def _campaign(req: ArmsRequest, source, names, planners, outputs, stop) -> int:
    result = first_solution_campaign(outputs, stop, (source, names, planners), req.runs,
                                     req.time_limit, req.seed, req.jobs)
    note = (f"{req.runs} runs per planner and query, {req.time_limit:g} s limit per run, "
            f"{req.jobs} worker process(es) on this machine; arms {req.arms}, scenes "
            f"{req.scenes}, {req.queries} queries per arm and scene, checkers "
            f"{req.checkers}; query and campaign seed {req.seed} (every run's seed derived "
            "from it); every planner with its defaults, to its first solution; OMPL's "
            f"discrete motion validator at validity resolution {RESOLUTION:g} of the extent; "
            f"every returned path audited at 1/{AUDIT_FACTOR} of the validator's longest "
            "valid segment. RRTConnect+simplify is RRTConnect followed by OMPL's "
            "PathSimplifier.simplify(path, 1 s) inside the timed solve. Ratios are of medians.")
    return report_campaign(outputs, result.log_files, stop, PROG, req.command, note,
                           summary_markdown)


__all__ = ["ArmsRequest", "run_arms"]
