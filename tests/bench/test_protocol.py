"""The one run protocol: the manifest's record of it, and a job's protocol resolved from the
command line, the problem's defaults and (``--resume``) the campaign's record."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from asdtrrt_ompl.bench.job_protocol import JobRequest, config_record, resolve
from asdtrrt_ompl.bench.spec import (
    ProtocolDefaults,
    RunProtocol,
    protocol_from_record,
    protocol_keys,
    protocol_record,
)
from asdtrrt_ompl.errors import UsageError
from asdtrrt_ompl.planners.configs import PlannerConfig

DEFAULTS = ProtocolDefaults(RunProtocol(runs=10, time_limit=20.0, max_iterations=5000, seed=0),
                            initial_step=10.0, quick_runs=2, quick_time_limit=5.0)
CONFIGS = [PlannerConfig("ASDTRRT", "ASDTRRT"), PlannerConfig("RRTConnect", "RRTConnect")]
PROBLEM = Path("map.yaml")


def test_the_manifest_record_round_trips_and_keeps_runs_per_part():
    protocol = RunProtocol(runs=4, time_limit=2.5, max_iterations=10, seed=7, simplify=True)
    record = protocol_record(protocol)
    assert record == {"time limit": 2.5, "max iterations": 10, "seed": 7,
                      "first solution": True, "simplify": True, "clearance": None}
    assert protocol_from_record(record, runs=4) == protocol
    assert set(protocol_keys()) == {"time limit", "max iterations", "seed"}


def test_an_older_record_resumes_with_the_defaults_of_fields_it_lacks():
    older = {"time limit": 2.5, "max iterations": 10, "seed": 7, "simplify": False}
    assert protocol_from_record(older, runs=1).first_solution is True
    with pytest.raises(KeyError, match="seed"):
        protocol_from_record({"time limit": 2.5, "max iterations": 10}, runs=1)


def test_a_new_job_takes_the_options_given_over_the_quick_preset():
    req = JobRequest(problem=PROBLEM, quick=True, protocol=(("seed", 3), ("simplify", True)))
    job = resolve(req, DEFAULTS, None, "sha", CONFIGS)
    assert job.protocol == RunProtocol(runs=2, time_limit=5.0, max_iterations=5000, seed=3,
                                       simplify=True)
    plain = resolve(JobRequest(problem=PROBLEM, protocol=(("runs", 4),)), DEFAULTS, None,
                    "sha", CONFIGS)
    assert plain.protocol == replace(DEFAULTS.protocol, runs=4)
    assert [c.display_name for c in plain.configs] == ["ASDTRRT", "RRTConnect"]


def _previous(**protocol) -> dict:
    recorded = replace(DEFAULTS.protocol, runs=3, seed=5, **protocol)
    return {"problem sha256": "sha", "planners": [config_record(c) for c in CONFIGS],
            **protocol_record(recorded), "equal time": False, "runs": [3],
            "next run": 3, "commands": ["first"]}


def test_a_resumed_job_keeps_the_campaign_protocol_and_adds_runs():
    job = resolve(JobRequest(problem=PROBLEM, resume=True, protocol=(("runs", 2),)),
                  DEFAULTS, _previous(), "sha", CONFIGS, "out")
    assert job.protocol == RunProtocol(runs=2, time_limit=20.0, max_iterations=5000, seed=5)
    assert (job.first_run, job.part, job.runs_done, job.total_runs) == (3, 1, (3,), 5)
    same = resolve(JobRequest(problem=PROBLEM, resume=True, protocol=(("seed", 5),)),
                   DEFAULTS, _previous(), "sha", CONFIGS, "out")
    assert same.protocol.runs == 3  # the first part's runs again


@pytest.mark.parametrize("req, previous, words", [
    (JobRequest(problem=PROBLEM, resume=True, protocol=(("seed", 6),)), _previous(),
     "the seed (6, not 5)"),
    (JobRequest(problem=PROBLEM, resume=True, protocol=(("time_limit", 2.0),)), _previous(),
     "the time limit (2 s, not 20 s)"),
    (JobRequest(problem=PROBLEM, resume=True, quick=True), _previous(),
     "the time limit (5 s, not 20 s)"),
    (JobRequest(problem=PROBLEM, resume=True, protocol=(("simplify", True),)), _previous(),
     "the OMPL simplification (on, not off)"),
    (JobRequest(problem=PROBLEM, resume=True), _previous(max_iterations=100),
     "the iteration cap (5000, not 100)"),
    (JobRequest(problem=PROBLEM, resume=True, protocol=(("clearance", 25.0),)), _previous(),
     "the safety clearance (25 mm, not the problem's)"),
    (JobRequest(problem=PROBLEM, resume=True, protocol=(("clearance", 0.0),)),
     _previous(clearance=50.0), "the safety clearance (0 mm, not 50 mm)"),
])
def test_a_resumed_job_refuses_a_changed_protocol(req, previous, words):
    with pytest.raises(UsageError, match=r"--resume: " + words.replace("(", r"\(")
                       .replace(")", r"\)") + " differs from the campaign in out"):
        resolve(req, DEFAULTS, previous, "sha", CONFIGS, "out")


def test_a_resumed_job_refuses_an_incomplete_record_or_another_problem():
    incomplete = _previous()
    del incomplete["seed"]
    with pytest.raises(UsageError, match="incomplete"):
        resolve(JobRequest(problem=PROBLEM, resume=True), DEFAULTS, incomplete, "sha",
                CONFIGS, "out")
    with pytest.raises(UsageError, match="the content of map.yaml differs"):
        resolve(JobRequest(problem=PROBLEM, resume=True), DEFAULTS, _previous(), "other",
                CONFIGS, "out")
