"""The benchmark machinery behind ``benchmark/run.py`` and ``benchmark/plane2d.py``.

``spec``            frozen campaign parts: protocol, experiment source, shard; planner selection;
``experiments``     problem file → protocol and experiments (roadway or 2-D map);
``runner``          one shard through ``ompl.tools.Benchmark``, run by run; replaying one run;
``campaign``        sharding over processes / Dask, stop on signals, database at the end;
``equal_time``      the equal-time phase: optimizing peers get AS-DTRRT's median time;
``database``        OMPL logs → ``benchmark.db`` (OMPL's reader) and back into pandas;
``summary``         summary tables, the whole-task table and the targets check;
``whole_task``      the whole roadway task per planner (paper Table 3);
``report``          ``summary.md`` of a ``run.py`` campaign, with the whole-task section;
``plots``           plots from any OMPL benchmark database;
``plane2d_report``  the paper's Table 2 report: tables, targets and the trees picture;
``progress``        the progress line.
"""
