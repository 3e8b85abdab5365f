# The paper's roadway task (Liu, Hu, Xie 2026, §2.4, §4.1-4.2, Table 1, Fig 15-19).
#
# Units in this file: millimetres, degrees, seconds, kilograms (as the paper writes them);
# the loader converts to SI (m, rad) at the edge.
#
# World frame: x along the roadway axis (0 .. 5800), y across it (-3000 .. 3000, the
# placement bracket is on the +y wall), z up from the floor (0 .. 4800).
name: roadway

robot:
  name: pipe_installer_6dof
  # Base frame {0} sits on the slewing bearing on the vehicle deck.  Chosen (not in the
  # paper): near the -y side of the deck, so the grasp in the bin needs d3 ≈ 2.46 m and the
  # placement on the +y wall d3 ≈ 4.25 m, both inside the stroke below.
  mount: {xyz: [2900, -2000, 1000], rpy: [0, 0, 0]}
  # Modified (Craig) DH, paper Table 1: alpha_{i-1} [deg], a_{i-1} [mm], d_i [mm],
  # theta_i [deg].  For a revolute joint theta is the offset added to the joint value, for
  # the prismatic joint 3 d is the offset added to the joint value (here 0: q3 = d3).
  # a1 = 200 mm is our choice (the paper gives no value): the shoulder pin ahead of the
  # slewing axis.  theta3 = 0 is fixed because joint 3 is prismatic.
  dh:
    - {alpha: 0,   a: 0,   d: 659, theta: 0, type: revolute}
    - {alpha: 90,  a: 200, d: 0,   theta: 0, type: revolute}
    - {alpha: 90,  a: 25,  d: 0,   theta: 0, type: prismatic}
    - {alpha: 0,   a: 0,   d: 0,   theta: 0, type: revolute}
    - {alpha: -90, a: 0,   d: 0,   theta: 0, type: revolute}
    - {alpha: -90, a: 0,   d: 35,  theta: 0, type: revolute}
  # Joint limits: our choices.  Velocity/acceleration are the paper's §4.2 values (no load).
  # j2 = 0 points the big arm straight down, 90 deg horizontal; below ~46 deg the boom
  # (>= 2.4 m) would reach the deck, so the range starts at 45.  j3 is the telescopic
  # stroke d3 [mm]; the paper's d3 = 3833 mm lies inside it.  With Table 1's frames
  # j5 = 180 deg is the straight wrist (j5 = 0 folds the gripper back along the boom), so
  # its range is +-120 deg about straight.
  joints:
    - {name: j1, lower: -180, upper: 180,  max_velocity: 20,  max_acceleration: 20}
    - {name: j2, lower: 45,   upper: 140,  max_velocity: 20,  max_acceleration: 20}
    - {name: j3, lower: 2400, upper: 4300, max_velocity: 250, max_acceleration: 250}
    - {name: j4, lower: -180, upper: 180,  max_velocity: 20,  max_acceleration: 20}
    - {name: j5, lower: 60,   upper: 300,  max_velocity: 20,  max_acceleration: 20}
    - {name: j6, lower: -180, upper: 180,  max_velocity: 20,  max_acceleration: 20}
  # Collision bodies [mm] (our choices).  The big arm is a one-stage telescope: the outer
  # boom is fixed to link 2 from the shoulder, the inner boom to link 3 and ends short of
  # the wrist centre (the wrist sphere covers the rest); they overlap >= 250 mm at full
  # stroke, so the boom is covered from shoulder to wrist at every d3.
  geometry:
    column_radius: 250          # link 1, the slewing column from the deck to frame {1}
    outer_boom_radius: 140
    outer_boom_length: 2200
    inner_boom_radius: 110
    inner_boom_length: 2250
    inner_boom_gap: 150         # from the inner boom's end to the wrist centre
    wrist_radius: 150           # sphere at the wrist centre (joints 4-6 axes meet there)
    gripper_size: [400, 200, 215]   # box from the flange (frame {6}) along z6; x6 = pipe axis
    tcp_offset: 300             # clamp centre (= pipe centre when grasped) along z6
  # m_max of eq (22): our choice (rated payload of the heavy-duty arm).
  payload_capacity: 800         # kg

pipe:
  length: 4000
  outer_diameter: 150
  wall_thickness: 20
  mass: 200                     # kg

scene:
  roadway: {length: 5800, width: 6000, height: 4800, wall_thickness: 200}
  # Vehicle body 5200 x 3800 (paper §4.2), deck at 1000 mm.
  vehicle: {xyz: [2900, -800, 500], size: [5200, 3800, 1000]}
  # type: box (size = full extents), cylinder / capsule (size = [radius, length along local
  # z]), sphere (size = [radius]).  rpy in degrees (fixed axes x, y, z).
  obstacles:
    # The pipe bin on the deck: floor, two side walls, two end walls.  The near side, which
    # the boom reaches over to grasp, is 250 mm high (300 mm would come within 76 mm of the
    # outer boom at the grasp, so no clearance above 75 mm could be kept).
    - {name: bin_floor,     type: box, size: [4400, 950, 50],  xyz: [2900, 525, 1025]}
    - {name: bin_side_near, type: box, size: [4400, 50, 250],  xyz: [2900, 50, 1125]}
    - {name: bin_side_far,  type: box, size: [4400, 50, 300],  xyz: [2900, 1000, 1150]}
    - {name: bin_end_rear,  type: box, size: [50, 950, 300],   xyz: [700, 525, 1150]}
    - {name: bin_end_front, type: box, size: [50, 950, 300],   xyz: [5100, 525, 1150]}
    # The next pipe in the bin, beside the one to be grasped.
    - {name: bin_pipe_next, type: cylinder, size: [75, 4000], xyz: [2900, 300, 1130], rpy: [0, 90, 0]}
    # The placement bracket on the +y wall: two arms the pipe is laid on.
    - {name: bracket_arm_1, type: box, size: [100, 400, 100], xyz: [1200, 2800, 2070]}
    - {name: bracket_arm_2, type: box, size: [100, 400, 100], xyz: [3600, 2800, 2070]}
    # Clutter of a mine roadway.
    - {name: installed_pipe_near, type: cylinder, size: [75, 5800],  xyz: [2900, 2850, 1200], rpy: [0, 90, 0]}
    - {name: installed_pipe_far,  type: cylinder, size: [100, 5800], xyz: [2900, -2850, 3500], rpy: [0, 90, 0]}
    - {name: cable_tray,          type: box, size: [5800, 400, 100], xyz: [2900, 2800, 3300]}
    - {name: ventilation_duct,    type: cylinder, size: [400, 5800], xyz: [2900, 800, 4300], rpy: [0, 90, 0]}
    # Between the vehicle and the +y wall: a roof-bolting rig's drill mast standing on the
    # floor near the rear and a hanging ventilation fan near the front.  The carried pipe
    # (4 m, along x) overlaps both in x, so it must pass above the mast and below the fan:
    # the straight motion from a2 to d is blocked and the transport needs real planning.
    - {name: drill_mast,      type: box, size: [1000, 700, 2000], xyz: [1000, 1650, 1000]}
    - {name: ventilation_fan, type: box, size: [1000, 1000, 1200], xyz: [4500, 1700, 3400]}
    - {name: roof_bolt_1, type: cylinder, size: [20, 200], xyz: [600, -1800, 4700]}
    - {name: roof_bolt_2, type: cylinder, size: [20, 200], xyz: [600, 1800, 4700]}
    - {name: roof_bolt_3, type: cylinder, size: [20, 200], xyz: [1900, -1800, 4700]}
    - {name: roof_bolt_4, type: cylinder, size: [20, 200], xyz: [1900, 1800, 4700]}
    - {name: roof_bolt_5, type: cylinder, size: [20, 200], xyz: [3200, -1800, 4700]}
    - {name: roof_bolt_6, type: cylinder, size: [20, 200], xyz: [3200, 1800, 4700]}
    - {name: roof_bolt_7, type: cylinder, size: [20, 200], xyz: [4500, -1800, 4700]}
    - {name: roof_bolt_8, type: cylinder, size: [20, 200], xyz: [4500, 1800, 4700]}
  # The pipe to be grasped, lying in the bin on sleepers 5 mm above the bin floor (an
  # obstacle until it is attached at c1).
  grasp_pipe: {xyz: [2900, 650, 1130], rpy: [0, 90, 0]}
  # A LiDAR-like scan: rough roadway walls and roof plus a rock bulge on the +y wall,
  # generated from the seed (or give `file:` with a .npy, .csv or .ply of points in mm).
  point_cloud:
    count: 6000
    seed: 7
    roughness: 15               # mm, standard deviation of the surface noise
    resolution: 50              # mm, OcTree leaf size
    bulge: {xyz: [5350, 2700, 2300], radius: 450}

# Key poses of Fig 19 as gripper (TCP) poses: tcp = clamp centre [mm], rpy [deg] of the TCP
# frame (x = pipe axis, z = approach).  rpy [180, 0, 0]: gripper down, pipe along the
# roadway; rpy [-90, 0, 0]: gripper facing the +y wall (flipped).  A pose may instead give
# `joints: [j1..j6]` (deg, mm).
task:
  key_poses:
    home: {tcp: [300, -1300, 2000], rpy: [180, 0, 0]}
    a1:   {tcp: [2900, 650, 1725],  rpy: [180, 0, 0]}
    c1:   {tcp: [2900, 650, 1130],  rpy: [180, 0, 0]}
    f:    {tcp: [2700, 1900, 2300], rpy: [-90, 0, 0]}
    d:    {tcp: [2400, 2320, 2250], rpy: [-90, 0, 0]}
    e:    {tcp: [2400, 2720, 2200], rpy: [-90, 0, 0]}
  # The pipe stays horizontal and along this world axis while carried.
  carry_axis: [1, 0, 0]
  # Contact is part of the task, and only that is exempt from the clearance below: the held
  # pipe leaves the lift support on the straight lift line c2 -> a2 and is laid on the place
  # support on the straight place line d -> e (and the gripper meets the pipe it grasps on
  # the grasp line a1 -> c1).  Every other pair keeps its clearance at all times.  The pipe
  # lies 5 mm above the bin floor and 55 mm above the deck under it, so both are its
  # support (names of scene.obstacles, or `vehicle`).
  contacts:
    lift_support: [bin_floor, vehicle]
    place_support: [bracket_arm_1, bracket_arm_2]

# Safety (eq (21)'s clearance), in mm and degrees; 0 everywhere is the paper's setting
# (contact-freedom only).  `plan`, `check` and benchmark/run.py take --clearance MM.
safety:
  # From the arm, the gripper and the carried pipe to every obstacle, the roadway shell,
  # the vehicle and the point cloud: the scan's noise (15 mm) three times over, plus
  # tracking error of a heavy hydraulic arm.
  clearance: 50
  # Between arm links, and between the arm and the pipe (in the bin before the grasp, held
  # after it): the joints place the links to a few mm; on the grasp and lift lines the
  # gripper passes 14 mm from the outer boom's end, so more cannot be asked of this arm.
  self_clearance: 10
  # The pipe may turn this far in the clamp: every point at distance r from the clamp
  # centre then moves by at most 2 r sin(angle/2), 17.5 mm at the pipe's ends, which is
  # added to every required distance of the held pipe.
  pipe_swing_deg: 0.5

# Benchmark protocol (paper §4.2): 10 runs, 200 s, 100 mm initial step, 10000 iterations.
benchmark:
  runs: 10
  time_limit: 200
  initial_step: 100
  max_iterations: 10000
  # Whole-task trials per planner after the campaign (paper Table 3 layout; default: one
  # per run).  Five keep the main job within 8 minutes on 2 cores: a trial plans, cuts,
  # retimes (TOPP-RA and quintic) and re-checks every segment, about 3 s per planner
  # (RRT* about 15 s).
  task_trials: 5
  quick: {runs: 2, time_limit: 20}
