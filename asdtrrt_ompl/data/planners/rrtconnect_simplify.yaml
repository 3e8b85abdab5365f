# Pipeline: stock RRTConnect followed by OMPL's PathSimplifier, as SimpleSetup.simplifySolution
# runs it (at least one pass, more while the budget lasts).  Timed as one planner: the
# simplifier's real elapsed time is inside the run's time (it can overrun its budget).
planner: RRTConnect
name: RRTConnect+simplify
params: {}
postprocess: {method: simplify, budget: 1.0}
