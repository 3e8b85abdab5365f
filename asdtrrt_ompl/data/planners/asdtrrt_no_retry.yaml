# Ablation: AS-DTRRT without the shrink-and-retry of a blocked step (§3.1.2); APF guidance
# and the adaptive step stay on.  Its own name in the database.
planner: ASDTRRT
name: ASDTRRT-noRetry
params:
  shrink_retry: false
