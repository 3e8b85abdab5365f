"""The safety-clearance study (eq (21)): how each planner degrades as the clearance grows.

``study``   what the study runs (its defaults, the flags checked);
``run``     the campaigns, one per clearance, and the study's files;
``report``  its ``summary.md``;
``plots``   its ``clearance.png``.
"""
