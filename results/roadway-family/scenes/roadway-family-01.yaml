# Scene 1 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 7 of its stream (6 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-01
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2820, 1812, 1000]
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
pipe: {length: 3377, outer_diameter: 150, wall_thickness: 20, mass: 179}
scene:
  roadway: {length: 5887, width: 5694, height: 4947, wall_thickness: 200}
  vehicle:
    xyz: [2820, 612, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2820, -713, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2820, -238, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2820, -1188, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [620, -713, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5020, -713, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3377]
    xyz: [2820, -488, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1858, -2647, 2049]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3884, -2647, 2049]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [4988, 2069, 4847]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [1387, 1626, 4847]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [5106, -1288, 4847]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [351, 585, 4847]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [5394, 1206, 4847]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [4690, -1253, 4847]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [5142, 2160, 4847]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [3003, 834, 4847]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [4643, -2082, 4847]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [4104, 673, 4847]
  - name: roof_bolt_11
    type: cylinder
    size: [20, 200]
    xyz: [3102, -481, 4847]
  - name: roof_bolt_12
    type: cylinder
    size: [20, 200]
    xyz: [4509, -367, 4847]
  - name: installed_pipe_1
    type: cylinder
    size: [70, 5887]
    xyz: [2943, 2702, 3350]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [96, 5887]
    xyz: [2943, -2676, 1703]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [79, 5887]
    xyz: [2943, -2693, 2728]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [5887, 400, 100]
    xyz: [2943, -2647, 3256]
  - name: ventilation_duct_1
    type: cylinder
    size: [368, 5887]
    xyz: [2943, -354, 4479]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [931, 814, 1918]
    xyz: [4310, -1822, 959]
  - name: ventilation_fan_1
    type: box
    size: [1136, 801, 1221]
    xyz: [2898, -1798, 3581]
  - name: ventilation_fan_2
    type: box
    size: [1097, 1014, 1021]
    xyz: [3120, -1976, 3510]
  grasp_pipe:
    xyz: [2820, -838, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 7146
    seed: 1900217074
    roughness: 11
    resolution: 50
    bulge:
      xyz: [5089, -2547, 2496]
      radius: 430
task:
  key_poses:
    home:
      tcp: [220, 1112, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2820, -838, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2820, -838, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3171, -1747, 2279]
      rpy: [90, 0, 0]
    d:
      tcp: [2871, -2167, 2229]
      rpy: [90, 0, 0]
    e:
      tcp: [2871, -2567, 2179]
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
