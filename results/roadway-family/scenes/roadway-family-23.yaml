# Scene 23 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 1 of its stream (0 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-23
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2955, 1755, 1000]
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
pipe: {length: 3446, outer_diameter: 150, wall_thickness: 20, mass: 177}
scene:
  roadway: {length: 5705, width: 5617, height: 5084, wall_thickness: 200}
  vehicle:
    xyz: [2955, 555, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2955, -770, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2955, -295, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2955, -1245, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [755, -770, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5155, -770, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3446]
    xyz: [2955, -545, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1598, -2608, 2262]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3666, -2608, 2262]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [4049, 1277, 4984]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [2838, 1642, 4984]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [1585, 1876, 4984]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [1208, 38, 4984]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [5280, 1696, 4984]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [2013, 1097, 4984]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [473, -1695, 4984]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [5264, -448, 4984]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [1424, 2035, 4984]
  - name: installed_pipe_1
    type: cylinder
    size: [101, 5705]
    xyz: [2852, 2632, 3824]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [108, 5705]
    xyz: [2852, -2625, 1198]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [5705, 400, 100]
    xyz: [2852, 2608, 3434]
  - name: ventilation_duct_1
    type: cylinder
    size: [318, 5705]
    xyz: [2852, -628, 4666]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [897, 627, 2173]
    xyz: [4389, -1749, 1086]
  - name: ventilation_fan_1
    type: box
    size: [855, 1004, 1200]
    xyz: [1105, -1975, 3588]
  grasp_pipe:
    xyz: [2955, -895, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 5620
    seed: 1512585708
    roughness: 25
    resolution: 50
    bulge:
      xyz: [441, -2508, 3433]
      radius: 368
task:
  key_poses:
    home:
      tcp: [355, 1055, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2955, -895, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2955, -895, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2932, -1708, 2492]
      rpy: [90, 0, 0]
    d:
      tcp: [2632, -2128, 2442]
      rpy: [90, 0, 0]
    e:
      tcp: [2632, -2528, 2392]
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
