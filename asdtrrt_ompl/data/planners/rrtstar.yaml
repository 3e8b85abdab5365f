# Stock OMPL RRT* (ompl.geometric.RRTstar) with OMPL's defaults.  For the first-solution
# protocol the benchmark sets the objective's cost threshold, not a planner parameter.
planner: RRTstar
params: {}
