# A family of roadways around the paper's scene (problems/roadway.yaml): every scene is the
# base problem perturbed within the ranges below, drawn from the seed, and written as an
# ordinary roadway problem file (`python -m asdtrrt_ompl family problems/roadway-family.yaml
# --out DIR`; `check`, `plan` and `view` take any of them).  Units: mm, kg per metre, points.
# Each range is [low, high]; a range left out takes its default (docs/roadway-family.md lists them all,
# with why each is realistic).  `python benchmark/run.py problems/roadway-family.yaml` runs
# the family benchmark.
name: roadway-family

family:
  base: roadway.yaml
  seed: 1
  count: 24
  max_redraws: 50
  # A draw whose corridor opening (lowest hanging bottom minus highest standing top between
  # the vehicle and the bracket wall) is below this is redrawn: the pipe (150 mm) could not pass.
  min_gap: 550
  ranges:
    roadway: {width: [5600, 6200], height: [4400, 5200], length: [5600, 6400]}
    vehicle: {wall_gap: [200, 450], x_offset: [-200, 200]}
    bracket: {height: [1850, 2350], x_offset: [-700, 300], sides: ["+y", "-y"]}
    pipe: {length: [3200, 4200], linear_mass: [40, 55]}
    roof_bolts: {count: [4, 12]}
    installed_pipes: {count: [1, 3], radius: [50, 125]}
    cable_trays: {count: [0, 2]}
    ducts: {count: [1, 1], radius: [300, 450]}
    drill_masts: {count: [1, 2], height: [1600, 2300], width: [800, 1200], depth: [500, 900]}
    fans: {count: [1, 2], drop: [600, 1000], size: [800, 1200], height: [1000, 1400]}
    cloud: {count: [4000, 8000], roughness: [10, 25], bulge_radius: [300, 600]}

# Every scene's benchmark section; the family benchmark runs each scene's transport and
# approach query.  quick: the first `scenes` scenes.  The 10 s limit is 10-50 x the median
# solve time of every planner on these queries; a run that fails costs at most that.
benchmark:
  runs: 3
  time_limit: 10
  quick: {scenes: 4, runs: 1, time_limit: 10}
  # The packaged planners and pipelines without AS-DTRRT's ablations (ASDTRRT-noAPF,
  # -fixedStep, -noRetry, -eager, DTRRT) and without BiTRRT+simplify, which the
  # single-scene benchmark keeps: measured on 3 scenes x 3 runs, BiTRRT+simplify alone
  # took 28 % of the campaign (about 11 s per transport run), and the family's 24 scenes
  # x 2 queries x 3 runs must fit in 25 minutes on 2 cores.  --planners adds them back.
  planners: [ASDTRRT, ASDTRRT-raw, RRTConnect, RRTConnect+cut, RRTConnect+simplify, BiTRRT,
             RRTstar, AORRTC]
  # Whole-task trials per planner and scene after the campaign (paper Table 3's measure):
  # 0, so the default run stays within 25 minutes on 2 cores; the whole task over the 24
  # scenes takes about 5 more minutes (RRT* alone plans for about 13 s a trial).  Run it
  # on the finished campaign with `python benchmark/family_task.py results/roadway-family
  # --out DIR`, or set 1 here to have this run do it.
  task_trials: 0
