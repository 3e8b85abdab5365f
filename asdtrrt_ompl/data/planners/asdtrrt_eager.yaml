# Ablation: AS-DTRRT without lazy certification: every motion of the search and of the
# corner cutting gets the validator's full check (the swept certificate on the arm).
planner: ASDTRRT
name: ASDTRRT-eager
params:
  lazy: false
