"""A run recorded by the supervisor or the worker rather than by OMPL (a native crash, an
overrun killed by the watchdog, a planner's exception, a failed setup) carries the same
settings as a finished run of its planner: one ``plannerConfigs`` row per planner.

Each campaign has two runs in two shards, so the lost run (run 1) is alone in its shard's
log: nothing there but its own record can give its settings.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest
from bench_boxes import SEED, source, spec

from asdtrrt_ompl.bench.campaign import Campaign, run_campaign
from asdtrrt_ompl.bench.spec import RunProtocol
from asdtrrt_ompl.bench.supervisor import Watchdog

CRASH, TIMEOUT = 7, 4


def _rows(db: Path, planner: str) -> tuple[list[tuple[int, int, int]], dict[int, str]]:
    with sqlite3.connect(db) as conn:
        runs = conn.execute("SELECT r.run, r.status, r.plannerid FROM runs r JOIN "
                            "plannerConfigs p ON r.plannerid = p.id WHERE p.name = ? "
                            "ORDER BY r.run", (f"geometric_{planner}",)).fetchall()
        configs = dict(conn.execute("SELECT id, settings FROM plannerConfigs WHERE name = ?",
                                    (f"geometric_{planner}",)).fetchall())
    return runs, configs


@pytest.mark.parametrize("planner, status", [("Segfault", CRASH), ("Sleepy", TIMEOUT),
                                             ("Raising", CRASH), ("SetupRaising", CRASH)])
@pytest.mark.slow
def test_a_lost_run_carries_the_settings_of_a_finished_one(tmp_path, planner, status):
    protocol = RunProtocol(runs=2, time_limit=0.5, max_iterations=2000, seed=SEED)
    campaign = Campaign(source=source(""), experiments=("boxes",), planners=(spec(planner),),
                        protocol=protocol, out_dir=str(tmp_path), jobs=2,
                        watchdog=Watchdog(factor=1.0, extra=1.0))
    result = run_campaign(campaign, show_progress=False)
    assert not result.failures, result.failures
    runs, configs = _rows(result.database, planner)
    assert [(run, st) for run, st, _ in runs] == [(0, 6), (1, status)]
    assert len(configs) == 1, configs  # the lost run's settings are the finished run's
    settings = next(iter(configs.values()))
    for key in ("implementation = ", "first solution stop = ", "version ompl = ",
                "time limit = 0.5"):
        assert key in settings, settings
