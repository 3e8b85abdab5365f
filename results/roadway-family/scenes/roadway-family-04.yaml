# Scene 4 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 2 of its stream (1 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-04
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2890, -1696, 1000]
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
pipe: {length: 3299, outer_diameter: 150, wall_thickness: 20, mass: 144}
scene:
  roadway: {length: 5723, width: 5677, height: 5079, wall_thickness: 200}
  vehicle:
    xyz: [2890, -496, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2890, 829, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2890, 354, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2890, 1304, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [690, 829, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5090, 829, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3299]
    xyz: [2890, 604, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [2175, 2638, 2014]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4155, 2638, 2014]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [587, 2227, 4979]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [1172, 645, 4979]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [315, 1389, 4979]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [2096, 270, 4979]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4713, 727, 4979]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [4765, 139, 4979]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [3849, 2081, 4979]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [4364, -851, 4979]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [4798, 1291, 4979]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [2618, 1179, 4979]
  - name: roof_bolt_11
    type: cylinder
    size: [20, 200]
    xyz: [5200, -661, 4979]
  - name: installed_pipe_1
    type: cylinder
    size: [86, 5723]
    xyz: [2861, -2677, 2555]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [321, 5723]
    xyz: [2861, -555, 4658]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [893, 886, 1807]
    xyz: [2946, 1897, 903]
  - name: drill_mast_2
    type: box
    size: [843, 812, 1750]
    xyz: [3372, 1860, 875]
  - name: ventilation_fan_1
    type: box
    size: [875, 892, 1132]
    xyz: [3640, 1999, 3752]
  - name: ventilation_fan_2
    type: box
    size: [1158, 943, 1288]
    xyz: [3866, 2065, 3736]
  grasp_pipe:
    xyz: [2890, 954, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 5612
    seed: 561038934
    roughness: 16
    resolution: 50
    bulge:
      xyz: [5451, 2538, 3455]
      radius: 537
task:
  key_poses:
    home:
      tcp: [290, -996, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2890, 954, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2890, 954, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3465, 1738, 2244]
      rpy: [-90, 0, 0]
    d:
      tcp: [3165, 2158, 2194]
      rpy: [-90, 0, 0]
    e:
      tcp: [3165, 2558, 2144]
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
