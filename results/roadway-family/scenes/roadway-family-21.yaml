# Scene 21 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 1 of its stream (0 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-21
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3147, -1795, 1000]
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
pipe: {length: 3897, outer_diameter: 150, wall_thickness: 20, mass: 191}
scene:
  roadway: {length: 6382, width: 5854, height: 4929, wall_thickness: 200}
  vehicle:
    xyz: [3147, -595, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3147, 730, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3147, 255, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3147, 1205, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [947, 730, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5347, 730, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3897]
    xyz: [3147, 505, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1354, 2727, 2315]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3692, 2727, 2315]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [3465, -2015, 4829]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [2842, -2176, 4829]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [2306, -1340, 4829]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [5703, -2325, 4829]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [6037, 1752, 4829]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [301, 688, 4829]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [5838, 274, 4829]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [3376, -842, 4829]
  - name: installed_pipe_1
    type: cylinder
    size: [66, 6382]
    xyz: [3191, 2786, 3894]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [115, 6382]
    xyz: [3191, -2737, 1914]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [6382, 400, 100]
    xyz: [3191, -2727, 3522]
  - name: ventilation_duct_1
    type: cylinder
    size: [335, 6382]
    xyz: [3191, 357, 4494]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [894, 699, 2187]
    xyz: [1454, 1977, 1093]
  - name: drill_mast_2
    type: box
    size: [1075, 611, 2238]
    xyz: [4146, 1759, 1119]
  - name: ventilation_fan_1
    type: box
    size: [1181, 870, 1072]
    xyz: [1643, 1999, 3670]
  grasp_pipe:
    xyz: [3147, 855, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 5608
    seed: 28936500
    roughness: 12
    resolution: 50
    bulge:
      xyz: [5000, 2627, 2011]
      radius: 429
task:
  key_poses:
    home:
      tcp: [547, -1095, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3147, 855, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3147, 855, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2823, 1827, 2545]
      rpy: [-90, 0, 0]
    d:
      tcp: [2523, 2247, 2495]
      rpy: [-90, 0, 0]
    e:
      tcp: [2523, 2647, 2445]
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
