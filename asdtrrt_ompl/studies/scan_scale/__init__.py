"""The scan-scale study: a roadway scan of 6 thousand to 30 million points, checked and
planned, its costs measured against targets fixed in advance (``benchmark/scan_scale.py``).

``study``          what the study runs (its defaults, its targets, the flags checked);
``scans``          synthetic scans of the roadway with clutter, written in chunks;
``children``       each command run in its own process, its wall time and peak RSS;
``probe``          the measuring children: the load, the least clearance to the raw points;
``raw_clearance``  exact distances from the arm's and the pipe's bodies to raw points;
``report``         ``scan_scale.csv``'s columns, ``summary.md`` and the targets' verdicts;
``run``            every size, then the study's files.
"""
