"""The paper's Table 3: the whole roadway task per planner.

``trials``    the trials, each planner with the same seeds, in supervised worker processes;
``table``     the trials in Table 3's layout, and why trials failed;
``followup``  the whole task as a follow-up of the main benchmark job (``task_runs.csv``).
"""
