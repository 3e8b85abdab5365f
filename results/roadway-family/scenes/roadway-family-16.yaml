# Scene 16 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 10 of its stream (9 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-16
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3042, -2011, 1000]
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
pipe: {length: 3693, outer_diameter: 150, wall_thickness: 20, mass: 171}
scene:
  roadway: {length: 6387, width: 5954, height: 4889, wall_thickness: 200}
  vehicle:
    xyz: [3042, -811, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3042, 514, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3042, 39, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3042, 989, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [842, 514, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5242, 514, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3693]
    xyz: [3042, 289, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1842, 2777, 2030]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4058, 2777, 2030]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [2440, -1572, 4789]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [4073, -355, 4789]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [3495, -970, 4789]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [5062, -835, 4789]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [1758, -1483, 4789]
  - name: installed_pipe_1
    type: cylinder
    size: [103, 6387]
    xyz: [3193, 2799, 761]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [315, 6387]
    xyz: [3193, 308, 4474]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1077, 845, 1789]
    xyz: [1278, 1846, 894]
  - name: ventilation_fan_1
    type: box
    size: [959, 1147, 1129]
    xyz: [2956, 2049, 3524]
  - name: ventilation_fan_2
    type: box
    size: [1025, 1078, 1230]
    xyz: [4702, 1732, 3482]
  grasp_pipe:
    xyz: [3042, 639, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 7950
    seed: 141410417
    roughness: 19
    resolution: 50
    bulge:
      xyz: [644, 2677, 3432]
      radius: 360
task:
  key_poses:
    home:
      tcp: [442, -1311, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3042, 639, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3042, 639, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3250, 1877, 2260]
      rpy: [-90, 0, 0]
    d:
      tcp: [2950, 2297, 2210]
      rpy: [-90, 0, 0]
    e:
      tcp: [2950, 2697, 2160]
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
