"""The benchmark runs every planner at the campaign's clearance and records it."""

from __future__ import annotations

import pytest

from asdtrrt_ompl.bench.runner import experiment_named
from asdtrrt_ompl.bench.spec import ExperimentSource, RunProtocol, ShardTask
from asdtrrt_ompl.errors import UsageError


def _task(path, clearance):
    protocol = RunProtocol(runs=1, time_limit=1.0, max_iterations=10, seed=0,
                           clearance=clearance)
    return ShardTask(source=ExperimentSource(argument=str(path)), experiment="roadway-transport",
                     planners=(), protocol=protocol, first_run=0, run_count=1)


def test_a_worker_rebuilds_the_experiments_at_the_campaigns_clearance(roadway_path):
    default = experiment_named(_task(roadway_path, None))
    assert default.settings["safety clearance mm"] == "50"
    assert default.settings["pipe swing allowance mm"] == "17.466"
    wider = experiment_named(_task(roadway_path, 25.0))
    assert wider.settings == {**default.settings, "safety clearance mm": "25"}


def test_a_clearance_for_a_2d_map_is_refused(plane2d_path):
    from asdtrrt_ompl.bench import load_experiments

    with pytest.raises(UsageError, match="--clearance applies to roadway problems"):
        load_experiments(plane2d_path, 10.0)
