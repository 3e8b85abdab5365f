"""The benchmark machinery behind ``asdtrrt bench`` (``benchmark/run.py``) and
``benchmark/plane2d.py``.

``spec``            frozen campaign parts: protocol, experiment source, shard; planner selection;
``experiments``     problem file → protocol and experiments (roadway or 2-D map);
``runner``          runs through ``ompl.tools.Benchmark``, a fresh planner per run (in a worker
                    process); counting motion checks, progress samples; replaying one run;
``worker``          the worker process: runs its share of a shard, streams the records back;
``supervisor``      one shard in worker processes: a crash or an overrun costs one run; the log;
``records``         what a run records beyond OMPL's columns: settings, lost runs;
``logfile``         plain records → an OMPL log, through OMPL's own writer;
``campaign``        shards over worker processes / Dask, stop on signals, database at the end;
``job``             a campaign as the command runs it: checks, output directory, resume, report;
``equal_time``      the equal-time phase: optimizing peers get AS-DTRRT's median time;
``database``        OMPL logs → ``benchmark.db`` (OMPL's reader) and back into pandas;
``summary``         summary tables, the whole-task table and the targets check;
``whole_task``      the whole roadway task per planner (paper Table 3);
``report``          ``summary.md`` of a campaign, with the whole-task section;
``plots``           plots from any OMPL benchmark database;
``plane2d_report``  the paper's Table 2 report: tables, targets and the trees picture;
``progress``        the progress line.
"""
