"""Run benchmark runs through ``ompl.tools.Benchmark``, one fresh planner per run.

This is what a worker process (:mod:`asdtrrt_ompl.bench.worker`) executes; the supervising
process (:mod:`asdtrrt_ompl.bench.supervisor`) writes the log.  Per run:

* a **fresh planner** is made from its :class:`~asdtrrt_ompl.planners.configs.PlannerConfig`
  (reusing one and calling ``clear()`` between runs crashes AORRTC in ompl 2.0.1, see
  ``docs/ompl-2.0.1-notes.md``); the runs of one run index that share an objective mode
  and a time limit go through one ``Benchmark`` (one planner each, ``runCount=1``), since
  ``benchmark()`` first describes the space at the cost of a thousand validity checks and
  a few dozen long motions (:mod:`~asdtrrt_ompl.bench.batch_run`).  A stop request is
  honoured before every run, and an exception escaping ``benchmark()`` (a Python validity
  checker raising inside a stock planner) costs only the run in progress (a CRASH);
* our planners get a seed derived from (campaign seed, experiment, planner, run), so a run
  repeats on its own whatever the sharding (:func:`replay_run`); the planner is named by
  its setup's seed group where it has one, so a group's setups draw the same seed per run;
* a thin counting wrapper around a Python motion validator counts ``checkMotion`` calls and
  valid answers while the planner solves (OMPL's own counters stay at zero for Python
  validators, so its ``valid segment fraction`` would read 0): the run records
  ``validator motion checks``, ``validator valid motions`` and the correct
  ``valid segment fraction``;
* every planner gets dense progress rows of the validator's counts
  (:mod:`asdtrrt_ompl.bench.run_progress_rows`), every planner the same; a stock optimizing
  planner running to its time limit keeps OMPL's own progress too (sampled every
  ``timeBetweenUpdates``: 1/20000 of the limit, within 1 ms .. 0.5 s), both thinned to at
  most 80 rows spread over the run; ``progress interval REAL`` is our rows' mean spacing;
* what OMPL cannot record for Python planners is added to the recorded run before it is
  sent (see ``docs/ompl-2.0.1-notes.md``): counters (a pipeline's include ``post time``),
  the seeds, the innermost planner's graph size, the experiment's path metrics and its
  per-run metrics (``Experiment.run_started`` is called in the pre-run event,
  ``Experiment.run_metrics`` when the record is made); and the settings of
  :func:`~asdtrrt_ompl.bench.records.planner_settings`.
"""

from __future__ import annotations

from collections.abc import Callable

import ompl.base as ob
import ompl.geometric as og

from asdtrrt_ompl.bench.batch_run import Batch, Setup, run_batch
from asdtrrt_ompl.bench.counting import CountingMotionValidator, install_counter
from asdtrrt_ompl.bench.logfile import LogHeader
from asdtrrt_ompl.bench.records import RunRecord
from asdtrrt_ompl.bench.run_setup import (
    make_planner_for,
    objective_mode,
    objective_setup,
    planner_pair,
    run_seed,
)
from asdtrrt_ompl.bench.spec import RunProtocol, ShardTask
from asdtrrt_ompl.planners.configs import PlannerConfig, load_reference
from asdtrrt_ompl.planners.first_solution import (
    FirstSolution,
)


def experiment_named(task: ShardTask):
    """Rebuild ``task``'s experiment from its source (workers cannot receive closures), under
    the protocol's clearance where it sets one."""
    options = {} if task.protocol.clearance is None else {"clearance": task.protocol.clearance}
    _, experiments = load_reference(task.source.loader)(task.source.argument, **options)
    by_name = {e.name: e for e in experiments}
    if task.experiment not in by_name:
        raise ValueError(f"experiment {task.experiment!r} not in {sorted(by_name)}")
    return by_name[task.experiment]


def replay_run(experiment, config: PlannerConfig, protocol: RunProtocol, run: int
               ) -> tuple[ob.Planner, og.SimpleSetup, ob.PlannerStatus]:
    """Run run ``run`` of a campaign under ``protocol`` again, in this process and outside
    OMPL's Benchmark.

    The planner is made, configured and seeded as the benchmark makes it, so a seeded
    planner (ours) repeats its run exactly when the run ended on its own (a solution, the
    iteration cap) rather than at the time limit; stock planners draw from OMPL's global
    RNG and do not repeat.  The caller can then read what the database cannot hold, such as
    AS-DTRRT's trees.

    Returns
    -------
    (planner, setup, status)
        ``planner`` is the configured planner (not a first-solution wrapper).
    """
    mode = objective_mode(config, protocol.first_solution)
    ss = objective_setup(experiment, mode)
    seed = run_seed(protocol.seed, experiment.name, config.seed_name, run)
    planner, _ = planner_pair(config, experiment, ss, mode, protocol.max_iterations, seed)
    ss.setPlanner(planner)
    status = ss.solve(protocol.time_limit)
    return (planner.inner if isinstance(planner, FirstSolution) else planner), ss, status


# -- a worker's share of a shard ----------------------------------------------------------
def batches(task: ShardTask, items: list[tuple[int, int]]) -> list[Batch]:
    """``items`` in batches of one ``benchmark()`` call each (:func:`run_batch`): the items
    of one run index that share an objective mode and a time limit, in their order, the
    batches in the order of their first item.  A stop therefore leaves every planner within
    one run of the others, as run-by-run order does."""
    out: list[Batch] = []
    open_: dict[tuple, Batch] = {}
    last_run = None
    for run, index in items:
        if run != last_run:
            open_, last_run = {}, run
        config = task.planners[index]
        key = (objective_mode(config, task.protocol.first_solution),
               task.limit_for(config.display_name))
        if key not in open_:
            open_[key] = []
            out.append(open_[key])
        open_[key].append((run, index))
    return out


def run_items(task: ShardTask, items: list[tuple[int, int]], global_seed: int,
              should_stop: Callable[[], bool],
              on_start: Callable[[int, int], None],
              on_record: Callable[[RunRecord, LogHeader | None], None],
              on_made: Callable[[int | None], None] = lambda seed: None,
              on_settings: Callable[[int, dict[str, str]], None] = lambda index, common: None
              ) -> None:
    """Run ``items`` (``(run, planner index)`` pairs) of ``task`` in this process, in
    batches (:func:`batches`, :func:`run_batch`).

    ``should_stop`` is polled before every run; ``on_start(run, index)`` and
    ``on_made(seed)`` are called as a run starts (``on_settings(planner index, settings)``
    first: the settings its record will carry), ``on_record(record, header)`` once it is
    recorded (``header`` with the first record only).
    """
    experiment = experiment_named(task)
    setups: dict[str, Setup] = {}
    sent_header = [False]

    def record(rec: RunRecord, header: LogHeader | None) -> None:
        on_record(rec, None if sent_header[0] else header)
        sent_header[0] = sent_header[0] or header is not None

    for batch in batches(task, items):
        mode = objective_mode(task.planners[batch[0][1]], task.protocol.first_solution)
        if mode not in setups:
            ss = objective_setup(experiment, mode)
            setups[mode] = Setup(ss, install_counter(ss))
        queue = [batch]
        while queue:
            if should_stop():
                return
            queue[:0] = run_batch(task, experiment, setups[mode], queue.pop(0), global_seed,
                                  should_stop, on_start, record, on_made, on_settings)


__all__ = ["CountingMotionValidator", "batches", "experiment_named", "install_counter",
           "make_planner_for", "replay_run", "run_batch", "run_items", "run_seed"]
