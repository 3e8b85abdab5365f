"""The equal-time protocol: optimizing peers get AS-DTRRT's median time.

A first-solution phase gives AS-DTRRT's median planning time per experiment (over its
successful runs); a second phase runs the peers for their whole time limit (no cost
threshold), the optimizing ones limited to that median, so path quality is compared at equal
time.  ``benchmark/run.py --equal-time`` runs both phases (:func:`run_equal_time`);
``benchmark/plane2d.py`` adds the second phase for RRT* ("RRT* given the same time",
:func:`equal_time_phase`) to its first-solution campaign of every planner.  Run indices and
seeds are those of the first phase, so phase 2's runs pair with phase 1's.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable
from dataclasses import replace
from pathlib import Path

from asdtrrt_ompl.bench.campaign import Campaign, CampaignResult, StopSignal, run_campaign
from asdtrrt_ompl.bench.database import read_runs
from asdtrrt_ompl.bench.summary import ASDTRRT, successful
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.planners.configs import PlannerConfig


def _stderr(message: str) -> None:
    print(message, file=sys.stderr)


def median_times(db: str | Path, experiments: Iterable[str], reference: str = ASDTRRT
                 ) -> dict[str, float]:
    """``reference``'s median time per experiment over its successful runs (experiments
    where it never succeeded are left out)."""
    df = read_runs(db)
    df = df[successful(df) & (df["planner"] == reference)]
    out = {}
    for experiment in experiments:
        times = df.loc[df["experiment"] == experiment, "time"]
        if not times.empty:
            out[experiment] = float(times.median())
    return out


def equal_time_phase(base: Campaign, first: CampaignResult, peers: tuple[PlannerConfig, ...],
                     stop: StopSignal, show_progress: bool = True, reference: str = ASDTRRT,
                     log_prefix: str = "peers-", warn: Callable[[str], None] = _stderr,
                     outputs=None) -> CampaignResult:
    """Run ``peers`` for full time after ``first``; optimizing ones get ``reference``'s
    median time of ``first`` per experiment, the others (and every peer where ``reference``
    never succeeded) ``base.protocol.time_limit``.

    Returns both phases together: log files, results, failures; ``database`` is phase 2's
    (:func:`~asdtrrt_ompl.bench.database.build_database` of ``log_files`` has both).
    """
    medians = median_times(first.database, base.experiments, reference)
    limits = []
    for experiment in base.experiments:
        if experiment not in medians:
            warn(f"{reference} never succeeded on {experiment}: peers keep "
                 f"{base.protocol.time_limit:g} s")
            continue
        limits += [(experiment, p.display_name, medians[experiment]) for p in peers
                   if p.optimizing]
    full_time = replace(base.protocol, first_solution=False)
    second = run_campaign(replace(base, planners=peers, protocol=full_time,
                                  time_limits=tuple(limits), log_prefix=log_prefix),
                          show_progress=show_progress, stop=stop, outputs=outputs)
    return CampaignResult(second.database, first.log_files + second.log_files,
                          first.results + second.results, stop.flag.is_set(),
                          first.failures + second.failures, first.errors + second.errors)


def run_equal_time(base: Campaign, stop: StopSignal, show_progress: bool = True,
                   reference: str = ASDTRRT, warn: Callable[[str], None] = _stderr,
                   outputs=None) -> CampaignResult:
    """Phase 1: ``reference`` to its first solution; phase 2: every other planner of
    ``base`` (:func:`equal_time_phase`).

    Raises
    ------
    UsageError
        If ``base`` has no planner named ``reference``.
    """
    ours = tuple(p for p in base.planners if p.display_name == reference)
    if not ours:
        raise UsageError(f"--equal-time needs the planner {reference} in --planners")
    peers = tuple(p for p in base.planners if p.display_name != reference)
    first = run_campaign(replace(base, planners=ours,
                                 log_prefix=f"{base.log_prefix}{reference.lower()}-"),
                         show_progress=show_progress, stop=stop, outputs=outputs)
    if first.database is None or stop.flag.is_set() or not peers:
        return first
    return equal_time_phase(base, first, peers, stop, show_progress, reference,
                            log_prefix=f"{base.log_prefix}peers-", warn=warn, outputs=outputs)
