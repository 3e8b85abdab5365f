"""The adaptive-step study: does AS-DTRRT's adaptive step (paper eqs (10)-(12)) act?

``variants``  the study's variants (paired seeds) and their table rows;
``run``       the study from start to finish (``benchmark/adaptive_step.py``);
``findings``  its ``findings.md``, computed from the database;
``plots``     its ``steps.png`` and ``fig7_trees.png`` (the paper's Fig 7).
"""
