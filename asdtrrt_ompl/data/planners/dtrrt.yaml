# The paper's D-RRT baseline: AS-DTRRT with APF guidance, the adaptive step and the
# shrink-retry all off, i.e. a plain dual-tree RRT with greedy connect (and the same corner
# cutting as AS-DTRRT, so the row isolates what the search adds).
planner: ASDTRRT
name: DTRRT
params:
  apf: false
  adaptive_step: false
  shrink_retry: false
