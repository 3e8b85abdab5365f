# Scene 15 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 3 of its stream (2 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-15
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3048, -1778, 1000]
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
pipe: {length: 4114, outer_diameter: 150, wall_thickness: 20, mass: 209}
scene:
  roadway: {length: 6093, width: 5728, height: 4780, wall_thickness: 200}
  vehicle:
    xyz: [3048, -578, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3048, 747, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3048, 272, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3048, 1222, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [848, 747, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5248, 747, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 4114]
    xyz: [3048, 522, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1844, 2664, 2085]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4312, 2664, 2085]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [4810, 1515, 4680]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [3306, -1130, 4680]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [4268, 672, 4680]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [4646, 1697, 4680]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [5459, -1997, 4680]
  - name: installed_pipe_1
    type: cylinder
    size: [54, 6093]
    xyz: [3046, 2735, 2739]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [119, 6093]
    xyz: [3046, -2670, 2030]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [113, 6093]
    xyz: [3046, 2676, 1384]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [6093, 400, 100]
    xyz: [3046, 2664, 3354]
  - name: ventilation_duct_1
    type: cylinder
    size: [369, 6093]
    xyz: [3046, 410, 4311]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [984, 700, 1731]
    xyz: [3604, 1886, 865]
  - name: drill_mast_2
    type: box
    size: [1015, 818, 1799]
    xyz: [856, 1849, 899]
  - name: ventilation_fan_1
    type: box
    size: [1180, 1126, 1209]
    xyz: [1873, 1998, 3551]
  grasp_pipe:
    xyz: [3048, 872, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 4454
    seed: 423209265
    roughness: 11
    resolution: 50
    bulge:
      xyz: [5658, 2564, 3025]
      radius: 423
task:
  key_poses:
    home:
      tcp: [448, -1078, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3048, 872, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3048, 872, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3378, 1764, 2315]
      rpy: [-90, 0, 0]
    d:
      tcp: [3078, 2184, 2265]
      rpy: [-90, 0, 0]
    e:
      tcp: [3078, 2584, 2215]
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
