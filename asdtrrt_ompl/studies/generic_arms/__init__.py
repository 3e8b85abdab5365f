"""The generic-arms benchmark: AS-DTRRT on published arms, as a new OMPL user runs it.

``run``     the campaign and the report (``benchmark/generic_arms.py``);
``report``  ``summary.md`` from the database: targets, per-group and per-run checks.
"""
