# AS-DTRRT without its corner cutting: the raw dual-tree path, for the raw-path comparison.
planner: ASDTRRT
name: ASDTRRT-raw
params:
  cut_corners: false
