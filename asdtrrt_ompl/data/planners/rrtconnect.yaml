# Stock OMPL RRTConnect with OMPL's defaults (range: 0.2 x the space's maximum extent unless
# the benchmark sets it per problem).
planner: RRTConnect
params: {}
