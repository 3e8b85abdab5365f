# Stock OMPL AORRTC (asymptotically optimal RRT-Connect), an extra recent bidirectional peer,
# with OMPL's defaults.
planner: AORRTC
params: {}
