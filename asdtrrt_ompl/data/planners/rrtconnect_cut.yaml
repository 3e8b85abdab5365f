# Pipeline: stock RRTConnect followed by AS-DTRRT's corner cutting as a post-processor
# (asdtrrt_ompl.shorten, lazy certification where the validator offers a pre-check).
planner: RRTConnect
name: RRTConnect+cut
params: {}
postprocess: {method: cut, budget: 1.0}
