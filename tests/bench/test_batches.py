"""Runs batched per ``benchmark()`` call: one description of the space per batch, and still
one fresh planner, one record and one failure domain per run."""

from __future__ import annotations

import ompl.util as ou
from bench_boxes import RAISE_SEED, SEED, SETUP_RAISE_SEED, source, spec

import asdtrrt_ompl.bench.batch_run as batch_run
import asdtrrt_ompl.bench.runner as runner
from asdtrrt_ompl.bench.spec import RunProtocol, ShardTask
from asdtrrt_ompl.bench.supervisor import shard_items
from asdtrrt_ompl.planners.configs import PlannerConfig

CRASH, EXACT = 7, 6


def _task(planners, runs=3) -> ShardTask:
    protocol = RunProtocol(runs=runs, time_limit=1.0, max_iterations=2000, seed=SEED)
    configs = tuple(spec(p) if isinstance(p, str) else p for p in planners)
    return ShardTask(source=source(), experiment="boxes", planners=configs,
                     protocol=protocol, first_run=0, run_count=runs)


def _run(task, should_stop=lambda: False):
    starts, records = [], []
    runner.run_items(task, shard_items(task), 1, should_stop,
                     on_start=lambda run, index: starts.append((run, index)),
                     on_record=lambda record, header: records.append((record, header)))
    return starts, records


def test_batches_group_one_run_index_by_objective_mode_and_limit():
    task = _task(["RRTConnect", "RRTstar", "ViaPoint", PlannerConfig("AORRTC", "AORRTC")])
    groups = runner.batches(task, shard_items(task))
    # Per run index: the planners without an objective, then the optimizing ones (to their
    # first solution); never two run indices in one batch.
    assert groups[:2] == [[(0, 0), (0, 2)], [(0, 1), (0, 3)]]
    assert len(groups) == 6 and all(len({run for run, _ in g}) == 1 for g in groups)
    assert sorted(item for g in groups for item in g) == sorted(shard_items(task))


def test_a_batch_describes_the_space_once_and_records_every_run(monkeypatch):
    made = []

    class CountingBenchmark(batch_run.ot.Benchmark):
        def __init__(self, *args):
            super().__init__(*args)
            made.append(self)

    monkeypatch.setattr(batch_run.ot, "Benchmark", CountingBenchmark)
    task = _task(["ViaPoint", "RRTConnect"])
    starts, records = _run(task)
    assert len(made) == 3                    # one benchmark() per run index, not per run
    assert [(r.run, r.planner) for r, _ in records] == shard_items(task)
    assert all(int(r.props["status ENUM"]) == EXACT for r, _ in records)
    assert records[0][1] is not None and all(h is None for _, h in records[1:])
    assert len({r.props["seed INTEGER"] for r, _ in records if r.planner == 0}) == 3


def test_an_exception_out_of_benchmark_costs_its_run_only():
    handler = ou.getOutputHandler()
    assert handler is not None
    task = _task(["Raising", "RRTConnect"])
    _, records = _run(task)
    by_key = {(r.run, r.planner): r for r, _ in records}
    assert sorted(by_key) == shard_items(task)
    crashed = by_key[(1, 0)]
    assert crashed.props["seed INTEGER"] == str(RAISE_SEED)
    assert int(crashed.props["status ENUM"]) == CRASH
    assert "a bug in the planner's validity checker" in crashed.props["crash message VARCHAR"]
    # The run after it in the same batch, and the later batches, ran as usual.
    assert all(int(r.props["status ENUM"]) == EXACT for k, r in by_key.items() if k != (1, 0))
    assert ou.getOutputHandler() is handler  # OMPL's messages are back on, to the same place


def test_an_exception_in_a_planners_setup_costs_its_run_only():
    # OMPL sets every planner of a batch up before the first run: the batch is then run
    # one run at a time, and only the run whose setup raises is lost.
    task = _task(["ViaPoint", "SetupRaising", "RRTConnect"])
    _, records = _run(task)
    by_key = {(r.run, r.planner): r for r, _ in records}
    assert sorted(by_key) == shard_items(task)
    crashed = by_key[(1, 1)]
    assert crashed.props["seed INTEGER"] == str(SETUP_RAISE_SEED)
    assert int(crashed.props["status ENUM"]) == CRASH
    assert "a bug in the planner's setup" in crashed.props["crash message VARCHAR"]
    assert all(int(r.props["status ENUM"]) == EXACT for k, r in by_key.items() if k != (1, 1))


def test_a_stop_request_ends_a_batch_before_its_next_run():
    handler = ou.getOutputHandler()
    assert handler is not None
    task = _task(["ViaPoint", "RRTConnect", "BiTRRT"])
    seen = []

    def should_stop():
        return len(seen) >= 2

    starts, records = [], []
    runner.run_items(task, shard_items(task), 1, should_stop,
                     on_start=lambda run, index: starts.append((run, index)),
                     on_record=lambda record, header: (records.append(record),
                                                       seen.append(record)))
    assert [(r.run, r.planner) for r in records] == [(0, 0), (0, 1)]
    assert ou.getOutputHandler() is handler
