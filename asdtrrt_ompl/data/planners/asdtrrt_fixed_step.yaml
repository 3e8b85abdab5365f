# Ablation: AS-DTRRT with a fixed step S0 instead of the adaptive step of eqs 10-12; APF
# guidance stays on.  Its own name in the database.
planner: ASDTRRT
name: ASDTRRT-fixedStep
params:
  adaptive_step: false
