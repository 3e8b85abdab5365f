# Scene 14 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 5 of its stream (4 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-14
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3094, -1756, 1000]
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
pipe: {length: 3507, outer_diameter: 150, wall_thickness: 20, mass: 186}
scene:
  roadway: {length: 6362, width: 5812, height: 4875, wall_thickness: 200}
  vehicle:
    xyz: [3094, -556, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3094, 769, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3094, 294, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3094, 1244, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [894, 769, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5294, 769, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3507]
    xyz: [3094, 544, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1574, 2706, 2280]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3678, 2706, 2280]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [3084, -1388, 4775]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [3219, 898, 4775]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [1237, 1448, 4775]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [1321, 171, 4775]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4480, -506, 4775]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [3099, 1272, 4775]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [2536, -111, 4775]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [1488, 83, 4775]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [6049, 1353, 4775]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [1906, 1113, 4775]
  - name: roof_bolt_11
    type: cylinder
    size: [20, 200]
    xyz: [2830, 466, 4775]
  - name: installed_pipe_1
    type: cylinder
    size: [56, 6362]
    xyz: [3181, 2775, 2936]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [310, 6362]
    xyz: [3181, 214, 4465]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [833, 839, 1895]
    xyz: [3940, 1840, 947]
  - name: drill_mast_2
    type: box
    size: [967, 735, 1815]
    xyz: [1553, 1784, 907]
  - name: ventilation_fan_1
    type: box
    size: [965, 1153, 1243]
    xyz: [616, 2020, 3569]
  grasp_pipe:
    xyz: [3094, 894, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 6903
    seed: 1918594636
    roughness: 11
    resolution: 50
    bulge:
      xyz: [4836, 2606, 1847]
      radius: 357
task:
  key_poses:
    home:
      tcp: [494, -1056, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3094, 894, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3094, 894, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2926, 1806, 2510]
      rpy: [-90, 0, 0]
    d:
      tcp: [2626, 2226, 2460]
      rpy: [-90, 0, 0]
    e:
      tcp: [2626, 2626, 2410]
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
