# Scene 7 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 5 of its stream (4 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-07
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2970, -1899, 1000]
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
pipe: {length: 4093, outer_diameter: 150, wall_thickness: 20, mass: 182}
scene:
  roadway: {length: 6147, width: 6061, height: 5059, wall_thickness: 200}
  vehicle:
    xyz: [2970, -699, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2970, 626, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2970, 151, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2970, 1101, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [770, 626, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5170, 626, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 4093]
    xyz: [2970, 401, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1639, 2830, 2044]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4095, 2830, 2044]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [790, -761, 4959]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [600, -185, 4959]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [3222, 527, 4959]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [2964, 1610, 4959]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4336, 981, 4959]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [5689, 2093, 4959]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [3078, 1893, 4959]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [2706, 1432, 4959]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [4952, -635, 4959]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [4375, -1275, 4959]
  - name: installed_pipe_1
    type: cylinder
    size: [97, 6147]
    xyz: [3073, 2858, 3433]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [6147, 400, 100]
    xyz: [3073, -2830, 4338]
  - name: cable_tray_2
    type: box
    size: [6147, 400, 100]
    xyz: [3073, 2830, 3673]
  - name: ventilation_duct_1
    type: cylinder
    size: [428, 6147]
    xyz: [3073, 1449, 4531]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [811, 723, 1903]
    xyz: [3528, 1706, 951]
  - name: ventilation_fan_1
    type: box
    size: [869, 842, 1153]
    xyz: [5318, 1976, 3571]
  - name: ventilation_fan_2
    type: box
    size: [1190, 820, 1249]
    xyz: [1603, 1818, 3602]
  grasp_pipe:
    xyz: [2970, 751, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 5455
    seed: 2085257342
    roughness: 13
    resolution: 50
    bulge:
      xyz: [5382, 2730, 3047]
      radius: 369
task:
  key_poses:
    home:
      tcp: [370, -1199, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2970, 751, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2970, 751, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3167, 1930, 2274]
      rpy: [-90, 0, 0]
    d:
      tcp: [2867, 2350, 2224]
      rpy: [-90, 0, 0]
    e:
      tcp: [2867, 2750, 2174]
      rpy: [-90, 0, 0]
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
