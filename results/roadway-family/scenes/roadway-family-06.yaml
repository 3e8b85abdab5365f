# Scene 6 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 8 of its stream (7 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-06
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2924, 1739, 1000]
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
pipe: {length: 4175, outer_diameter: 150, wall_thickness: 20, mass: 170}
scene:
  roadway: {length: 5788, width: 5724, height: 5109, wall_thickness: 200}
  vehicle:
    xyz: [2924, 539, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2924, -786, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2924, -311, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2924, -1261, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [724, -786, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5124, -786, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 4175]
    xyz: [2924, -561, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1744, -2662, 2292]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4250, -2662, 2292]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [1089, 2045, 5009]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [1369, 1403, 5009]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [5394, 1401, 5009]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [2837, 1161, 5009]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [3705, 903, 5009]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [4167, 1342, 5009]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [3151, -2213, 5009]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [3621, -502, 5009]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [2075, 399, 5009]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [1201, -245, 5009]
  - name: installed_pipe_1
    type: cylinder
    size: [87, 5788]
    xyz: [2894, -2700, 1411]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [93, 5788]
    xyz: [2894, 2694, 1849]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [408, 5788]
    xyz: [2894, -1102, 4601]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [837, 659, 1996]
    xyz: [2095, -1800, 998]
  - name: drill_mast_2
    type: box
    size: [1146, 544, 2138]
    xyz: [4758, -1808, 1069]
  - name: ventilation_fan_1
    type: box
    size: [1083, 1135, 1085]
    xyz: [3352, -2028, 3767]
  grasp_pipe:
    xyz: [2924, -911, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 7288
    seed: 346735621
    roughness: 15
    resolution: 50
    bulge:
      xyz: [495, -2562, 2781]
      radius: 315
task:
  key_poses:
    home:
      tcp: [324, 1039, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2924, -911, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2924, -911, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3297, -1762, 2522]
      rpy: [90, 0, 0]
    d:
      tcp: [2997, -2182, 2472]
      rpy: [90, 0, 0]
    e:
      tcp: [2997, -2582, 2422]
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
