"""Files for the controller and for people: the trajectory CSV and the pictures.

Modules:

* ``trajectory_csv`` — the 100 ms trajectory table (columns, write, read, atomic write);
* ``plots`` — joint curves (Fig 17) and the end-effector path (Fig 20);
* ``plan_outputs`` — what the ``plan`` command writes: trajectory.csv, summary.json, pictures;
* ``summary`` — summary.json: what it holds, written, and read in any version;
* ``task_plots`` — the arm with the pipe in the roadway at the key poses (Figs 15-16);
* ``workspace_plot`` — the Monte Carlo workspace as CSV and a four-panel picture (Fig 5);
* ``safe_dir`` — output directories that never lose a user's file, with their marker
  (``manifest``), their lock (``dir_lock``), staging then renaming into place (``staging``)
  and scratch directories for ``--quick`` runs (``scratch``).
"""
