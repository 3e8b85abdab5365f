# Pipeline: BiTRRT followed by OMPL's PathSimplifier (see rrtconnect_simplify.yaml).
planner: BiTRRT
name: BiTRRT+simplify
params: {}
postprocess: {method: simplify, budget: 1.0}
