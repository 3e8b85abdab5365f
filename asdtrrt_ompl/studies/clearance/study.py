"""What the safety-clearance study runs: :class:`ClearanceStudy`, its defaults, its output
layout, and the study the flags of ``benchmark/clearance_study.py`` ask for, checked."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.outputs.safe_dir import Layout

#: The front end named in the output directory's manifest.
PROG = "benchmark/clearance_study.py"
#: The main planners and pipelines of the study (display names of the planner files).
MAIN_PLANNERS = ("ASDTRRT", "RRTConnect", "RRTConnect+simplify", "RRTConnect+cut",
                 "BiTRRT+simplify", "RRTstar")
#: The clearances [mm] studied unless others are asked for.
DEFAULT_CLEARANCES = (0.0, 25.0, 50.0, 100.0)
#: The files of the study (besides one directory per clearance).
FILES = ("command.txt", "summary.md", "summary.csv", "clearance.png")


def eps_dir(clearance_mm: float) -> str:
    """The directory of one clearance's campaign (``eps-50``)."""
    return f"eps-{clearance_mm:g}"


def layout(clearances: Sequence[float]) -> Layout:
    """Where the study writes."""
    return Layout(files=FILES, dirs=tuple(eps_dir(c) for c in clearances))


@dataclass(frozen=True)
class ClearanceStudy:
    """What the study runs: one campaign per clearance, every planner on the problem's
    experiments under one protocol and one seed (paired seeds across the clearances).

    Attributes
    ----------
    problem : Path
        A roadway problem file.
    clearances : tuple of float
        ε [mm], each a campaign.
    planners : tuple of str
        Display names of the planner files.
    experiments : tuple of str
        Experiment names (empty: every experiment of the problem).
    runs : int or None
        Runs per planner, experiment and ε (None: the problem's).
    time_limit : float or None
        Per run [s] (None: the problem's).
    seed : int
        The campaign seed (the same for every ε: paired seeds).
    jobs : int
        Shards at once.
    command : str
        The command line, for ``command.txt`` and the report.
    """

    problem: Path
    clearances: tuple[float, ...] = DEFAULT_CLEARANCES
    planners: tuple[str, ...] = MAIN_PLANNERS
    experiments: tuple[str, ...] = ("roadway-transport",)
    runs: int | None = None
    time_limit: float | None = None
    seed: int = 1
    jobs: int = 1
    command: str = ""


def parse_clearances(text: str) -> tuple[float, ...]:
    """``--clearance``'s comma-separated millimetres, sorted; UsageError for a value that
    is not a clearance (0 or more mm) or is listed twice."""
    values = []
    for part in (p.strip() for p in text.split(",")):
        try:
            value = float(part)
        except ValueError:
            raise UsageError(f"--clearance: expected comma-separated numbers of mm, got "
                             f"{part!r}") from None
        if not (math.isfinite(value) and value >= 0):
            raise UsageError(f"--clearance: {part} is not a clearance (0 or more mm)")
        values.append(value)
    if len(set(values)) != len(values):
        raise UsageError(f"--clearance lists a clearance twice: {text}")
    return tuple(sorted(values))


def study_from_flags(problem: str, clearance: str, planners: str, experiment: str,
                     runs: int | None, time_limit: float | None, seed: int, jobs: int,
                     command: str) -> ClearanceStudy:
    """The study the flags of ``benchmark/clearance_study.py`` ask for, every one checked
    (UsageError naming the flag): comma-separated ``clearance`` [mm], ``planners`` and
    ``experiment`` names (``all``: every experiment of the problem)."""
    if not Path(problem).is_file():
        raise UsageError(f"--problem {problem}: file not found")
    for flag, value, low in (("--runs", runs, 1), ("--jobs", jobs, 1), ("--seed", seed, 0)):
        if value is not None and value < low:
            raise UsageError(f"{flag} must be at least {low}, got {value}")
    if time_limit is not None and not (0 < time_limit < math.inf):
        raise UsageError(f"--time must be a positive finite number, got {time_limit}")
    clearances = parse_clearances(clearance)
    experiments = () if experiment == "all" else tuple(
        e.strip() for e in experiment.split(",") if e.strip())
    return ClearanceStudy(problem=Path(problem), clearances=clearances,
                          planners=tuple(p.strip() for p in planners.split(",") if p.strip()),
                          experiments=experiments, runs=runs, time_limit=time_limit,
                          seed=seed, jobs=jobs, command=command)


__all__ = ["DEFAULT_CLEARANCES", "FILES", "MAIN_PLANNERS", "PROG", "ClearanceStudy", "eps_dir",
           "layout", "parse_clearances", "study_from_flags"]
