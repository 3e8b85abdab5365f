"""The generic benchmark: AS-DTRRT in anyone's OMPL problem.

``run``     the campaigns and the report (``benchmark/generic.py``);
``report``  ``summary.md`` from the database: targets, the guidance comparison, every world.
"""
