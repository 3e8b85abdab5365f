"""The paper's studies, made with the benchmark machinery (:mod:`asdtrrt_ompl.bench`, through
its public names only): each runs campaigns or reads their databases and writes the
tables, findings and pictures the paper's claims are checked against.  One folder per study,
each with its run, report and plots; ``benchmark/<script>.py`` is the study's front end.

``adaptive_step``  does the adaptive step (eqs (10)-(12)) act?  Variants with paired seeds,
                   their table, ``findings.md``, ``steps.png`` and the paper's Fig 7
                   (``benchmark/adaptive_step.py``);
``trend``          the paper's Fig 9 from any benchmark database
                   (``benchmark/adaptive_step.py --trend``);
``plane2d``        Table 2 on the 2-D map: tables, targets, trees (``benchmark/plane2d.py``);
``whole_task``     Table 3: the whole roadway task per planner, a follow-up of the main job;
``family``         the roadway family: its report and whole task, follow-ups of the family
                   campaign (``benchmark/family_report.py``, ``benchmark/family_task.py``);
``generic``        AS-DTRRT in anyone's OMPL problem: random worlds, the 2-D map and the
                   approach (``benchmark/generic.py``);
``generic_arms``   AS-DTRRT on published arms (``benchmark/generic_arms.py``);
``clearance``      eq (21)'s safety clearance: how each planner degrades as it grows
                   (``benchmark/clearance_study.py``);
``scan_scale``     a roadway scan of 6 thousand to 30 million points: load, ``check``,
                   ``plan``, memory, replay size and clearance to the raw points against
                   targets fixed in advance (``benchmark/scan_scale.py``);
``campaign_dir``   a study's output directory while its campaigns run (open, roll back,
                   status);
``tables``         the one writer of a study's ``table.csv`` / ``table.md``, and the cells the
                   family tables share.
"""
