# Ablation: AS-DTRRT with a fixed step S0 instead of the adaptive step of eqs (10)-(12) (the
# shrink-retry of §3.1.2 and APF guidance stay on).  Its own name in the database.
planner: ASDTRRT
name: ASDTRRT-fixedStep
params:
  adaptive_step: false
