"""The paper's Fig 9 from any benchmark database.

``chart``  one experiment's trend chart: time, path and successes across the planners;
``run``    every experiment's chart into an output directory
           (``benchmark/adaptive_step.py --trend``).
"""
