# Scene 22 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 3 of its stream (2 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-22
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2938, -1976, 1000]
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
pipe: {length: 3555, outer_diameter: 150, wall_thickness: 20, mass: 184}
scene:
  roadway: {length: 5877, width: 6090, height: 5187, wall_thickness: 200}
  vehicle:
    xyz: [2938, -776, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2938, 549, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2938, 74, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2938, 1024, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [738, 549, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5138, 549, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3555]
    xyz: [2938, 324, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1995, 2845, 1925]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4129, 2845, 1925]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [4272, 1491, 5087]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [3522, 1994, 5087]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [4926, -1152, 5087]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [1489, 1036, 5087]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4285, -2178, 5087]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [4724, -849, 5087]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [1642, 581, 5087]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [5379, 2061, 5087]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [4762, 1911, 5087]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [3306, -1889, 5087]
  - name: installed_pipe_1
    type: cylinder
    size: [84, 5877]
    xyz: [2938, -2886, 3386]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [432, 5877]
    xyz: [2938, -308, 4655]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1124, 832, 1897]
    xyz: [3850, 1746, 948]
  - name: drill_mast_2
    type: box
    size: [1171, 772, 1854]
    xyz: [4734, 1674, 927]
  - name: ventilation_fan_1
    type: box
    size: [988, 1020, 1153]
    xyz: [3705, 1969, 3678]
  grasp_pipe:
    xyz: [2938, 674, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 4436
    seed: 1549638341
    roughness: 24
    resolution: 50
    bulge:
      xyz: [779, 2745, 3065]
      radius: 406
task:
  key_poses:
    home:
      tcp: [338, -1276, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2938, 674, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2938, 674, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3362, 1945, 2155]
      rpy: [-90, 0, 0]
    d:
      tcp: [3062, 2365, 2105]
      rpy: [-90, 0, 0]
    e:
      tcp: [3062, 2765, 2055]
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
