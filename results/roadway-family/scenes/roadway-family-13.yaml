# Scene 13 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 11 of its stream (10 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-13
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2983, 1996, 1000]
    rpy: [0, 0, 0]
  dh:
  - {alpha: 0, a: 0, d: 659, theta: 0, type: revolute}
  - {alpha: 90, a: 200, d: 0, theta: 0, type: revolute}
  - {alpha: 90, a: 25, d: 0, theta: 0, type: prismatic}
  - {alpha: 0, a: 0, d: 0, theta: 0, type: revolute}
  - {alpha: -90, a: 0, d: 0, theta: 0, type: revolute}
  - {alpha: -90, a: 0, d: 35, theta: 0, type: revolute}
  joints:
  - {name: j1, lower: -180, upper: 180, max_velocity: 20, max_acceleration: 20}
  - {name: j2, lower: 45, upper: 140, max_velocity: 20, max_acceleration: 20}
  - {name: j3, lower: 2400, upper: 4300, max_velocity: 250, max_acceleration: 250}
  - {name: j4, lower: -180, upper: 180, max_velocity: 20, max_acceleration: 20}
  - {name: j5, lower: 60, upper: 300, max_velocity: 20, max_acceleration: 20}
  - {name: j6, lower: -180, upper: 180, max_velocity: 20, max_acceleration: 20}
  geometry:
    column_radius: 250
    outer_boom_radius: 140
    outer_boom_length: 2200
    inner_boom_radius: 110
    inner_boom_length: 2250
    inner_boom_gap: 150
    wrist_radius: 150
    gripper_size: [400, 200, 215]
    tcp_offset: 300
  payload_capacity: 800
pipe: {length: 3672, outer_diameter: 150, wall_thickness: 20, mass: 200}
scene:
  roadway: {length: 5724, width: 6020, height: 4984, wall_thickness: 200}
  vehicle:
    xyz: [2983, 796, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2983, -529, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2983, -54, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2983, -1004, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [783, -529, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5183, -529, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3672]
    xyz: [2983, -304, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1479, -2810, 2210]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3683, -2810, 2210]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [3777, 700, 4884]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [5094, -1533, 4884]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [1109, 698, 4884]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [5049, -788, 4884]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [2891, 750, 4884]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [4595, 1813, 4884]
  - name: installed_pipe_1
    type: cylinder
    size: [96, 5724]
    xyz: [2862, -2839, 1826]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [423, 5724]
    xyz: [2862, 1120, 4461]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1137, 860, 1869]
    xyz: [2140, -1693, 934]
  - name: ventilation_fan_1
    type: box
    size: [1013, 1122, 1345]
    xyz: [1191, -1765, 3554]
  grasp_pipe:
    xyz: [2983, -654, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 5097
    seed: 139971513
    roughness: 10
    resolution: 50
    bulge:
      xyz: [5113, -2710, 1930]
      radius: 596
task:
  key_poses:
    home:
      tcp: [383, 1296, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2983, -654, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2983, -654, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2881, -1910, 2440]
      rpy: [90, 0, 0]
    d:
      tcp: [2581, -2330, 2390]
      rpy: [90, 0, 0]
    e:
      tcp: [2581, -2730, 2340]
      rpy: [90, 0, 0]
  carry_axis: [1, 0, 0]
  contacts:
    lift_support: [bin_floor, vehicle]
    place_support: [bracket_arm_1, bracket_arm_2]
safety: {clearance: 50, self_clearance: 10, pipe_swing_deg: 0.5}
benchmark:
  runs: 3
  time_limit: 10
  initial_step: 100
  max_iterations: 10000
  task_trials: 5
  quick: {runs: 1, time_limit: 10}
