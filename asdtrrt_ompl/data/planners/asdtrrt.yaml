# AS-DTRRT (paper §3.1) with its defaults: APF guidance and adaptive step both on.
# The benchmark sets the initial step per problem (the paper: 10 mm in 2-D, 100 mm on the arm).
planner: ASDTRRT
name: ASDTRRT
params: {}
