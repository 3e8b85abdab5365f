"""The paper's studies, made with the benchmark machinery (:mod:`asdtrrt_ompl.bench`, through
its public names only): each runs campaigns or reads their databases and writes the
tables, findings and pictures the paper's claims are checked against.

``adaptive_study``    the adaptive-step study's variants (paired seeds), table rows;
``adaptive_run``      the study from start to finish (``benchmark/adaptive_step.py``);
``adaptive_findings`` its ``findings.md``, computed from the database;
``adaptive_plots``    its ``steps.png`` and ``fig7_trees.png`` (the paper's Fig 7);
``trend_plot``        the paper's Fig 9 from any benchmark database;
``plane2d_report``    Table 2 on the 2-D map: tables, targets, trees (``benchmark/plane2d.py``);
``whole_task``        Table 3: the whole roadway task per planner, a follow-up of the main job;
``clearance_study``   eq (21)'s safety clearance: how each planner degrades as it grows;
``tables``            the one writer of a study's ``table.csv`` / ``table.md``.
"""
