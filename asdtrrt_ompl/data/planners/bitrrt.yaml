# BiTRRT with OMPL's defaults (range 0.035 x max extent, temp_change_factor 0.1,
# init_temperature 100, frontier_threshold 0.01 x max extent, frontier_node_ratio 0.1,
# cost_threshold inf).  ompl.geometric.BiTRRT when the wheel binds it, else the Python one
# in asdtrrt_ompl.planners.bitrrt; the benchmark records which one ran.
planner: BiTRRT
params: {}
