# Scene 18 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 5 of its stream (4 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-18
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2947, -1880, 1000]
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
pipe: {length: 3819, outer_diameter: 150, wall_thickness: 20, mass: 174}
scene:
  roadway: {length: 6267, width: 5915, height: 4723, wall_thickness: 200}
  vehicle:
    xyz: [2947, -680, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2947, 645, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2947, 170, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2947, 1120, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [747, 645, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5147, 645, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3819]
    xyz: [2947, 420, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1541, 2757, 1909]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3833, 2757, 1909]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [502, -1649, 4623]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [2943, -844, 4623]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [5719, -1577, 4623]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [5462, 1093, 4623]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [3629, -379, 4623]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [3498, 140, 4623]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [4562, -644, 4623]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [1863, 1853, 4623]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [1496, -634, 4623]
  - name: installed_pipe_1
    type: cylinder
    size: [51, 6267]
    xyz: [3133, 2831, 1551]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [113, 6267]
    xyz: [3133, -2769, 1710]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [391, 6267]
    xyz: [3133, -561, 4232]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [917, 601, 1828]
    xyz: [4284, 2031, 914]
  - name: ventilation_fan_1
    type: box
    size: [1026, 1007, 1004]
    xyz: [3043, 1986, 3224]
  grasp_pipe:
    xyz: [2947, 770, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 4893
    seed: 1366397713
    roughness: 24
    resolution: 50
    bulge:
      xyz: [304, 2657, 3270]
      radius: 374
task:
  key_poses:
    home:
      tcp: [347, -1180, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2947, 770, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2947, 770, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2987, 1857, 2139]
      rpy: [-90, 0, 0]
    d:
      tcp: [2687, 2277, 2089]
      rpy: [-90, 0, 0]
    e:
      tcp: [2687, 2677, 2039]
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
