"""The paper's Table 2 on the 2-D map (``problems/plane2d.yaml``).

``run``     the campaign and its equal-time phase, then the report (``benchmark/plane2d.py``);
``report``  ``table.md`` / ``table.csv``, ``targets.md`` and ``trees.png`` from the database.
"""
