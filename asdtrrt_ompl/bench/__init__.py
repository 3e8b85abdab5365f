"""The benchmark machinery behind ``asdtrrt bench`` (``benchmark/run.py``): campaigns of runs
through ``ompl.tools.Benchmark`` in worker processes, their logs, database and report.

``spec``            frozen campaign parts: the run protocol, experiment source, shard; planner
                    selection;
``problem_file``    problem file → protocol defaults and experiments (roadway or 2-D map);
``run_setup``       a run's planner and setup (objective mode, seed, first-solution wrapper);
``counting``        counting a Python motion validator's checks during a run;
``runner``          a worker's share of a shard in batches (in a worker process); replaying
                    one run;
``batch_run``       one ``ompl.tools.Benchmark`` call over a batch, a fresh planner per run,
                    and each run's record;
``worker``          the worker process: runs its share of a shard, streams the records back;
``supervisor``      one shard in worker processes: a crash or an overrun costs one run; the log;
``records``         what a run records beyond OMPL's columns: settings, lost runs;
``logfile``         plain records → an OMPL log, through OMPL's own writer;
``campaign``        shards over worker processes / Dask, stop on signals, database at the end;
``equal_time``      the equal-time phase: optimizing peers get AS-DTRRT's median time;
``job``             a campaign as the command runs it: checks, output directory, then the report;
``job_protocol``    the job's request and protocol: a resumed campaign's, the runs a stop left;
``follow_up``       work the layer above adds after the campaign (the roadway's whole task);
``job_report``      a job's database, ``summary.csv``, ``summary.md``, plots and exit status;
``database``        OMPL logs → ``benchmark.db`` (OMPL's reader) and back into pandas;
``summary``         summary tables;
``targets``         the targets: what they say, their check, their verdict lines;
``report``          ``summary.md`` of a campaign;
``plots``           plots from any OMPL benchmark database;
``status_line``     the progress line on stderr (runs done, time left);
``run_progress_rows``
                    a run's progress rows for Planner Arena, sampled from the validator.

The names below are the package's public surface: the layer above (the paper's studies,
:mod:`asdtrrt_ompl.studies`, and the scripts in ``benchmark/``) imports them from here, never
from the modules.  They are loaded on first use, so a worker process that imports one module
does not pay for the others (pandas, matplotlib).
"""

from __future__ import annotations

import importlib

#: Module -> the public names it defines.
_EXPORTS = {
    "spec": ("ExperimentSource", "ProtocolDefaults", "RunProtocol", "ShardTask",
             "protocol_from_record", "select_planners"),
    "problem_file": ("load_experiments", "problem_kind"),
    "runner": ("replay_run", "run_seed"),
    "supervisor": ("Isolated", "run_isolated"),
    "campaign": ("Campaign", "CampaignResult", "StopSignal", "quiet_ompl", "run_campaign"),
    "equal_time": ("equal_time_phase", "median_times", "run_equal_time"),
    "job": ("SCENES", "check_experiments", "local_workers", "run_job"),
    "job_protocol": ("Job", "JobRequest"),
    "follow_up": ("FinishedJob", "FollowUp"),
    "job_report": ("write_csv",),
    "database": ("build_database", "read_runs"),
    "summary": ("ASDTRRT", "is_pipeline", "markdown_table", "planner_summary", "plus_minus",
                "successful"),
    "plots": ("make_plots", "read_database"),
    "targets": ("Target", "Verdict", "check_targets", "ratio"),
}
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = sorted(_MODULE_OF)


def __getattr__(name: str):
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value
