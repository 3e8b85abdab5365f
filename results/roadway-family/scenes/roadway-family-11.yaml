# Scene 11 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 5 of its stream (4 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-11
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2756, 1680, 1000]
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
pipe: {length: 4082, outer_diameter: 150, wall_thickness: 20, mass: 166}
scene:
  roadway: {length: 5641, width: 5622, height: 4702, wall_thickness: 200}
  vehicle:
    xyz: [2756, 480, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2756, -845, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2756, -370, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2756, -1320, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [556, -845, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [4956, -845, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 4082]
    xyz: [2756, -620, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1387, -2611, 2328]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3837, -2611, 2328]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [1130, -882, 4602]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [5340, -770, 4602]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [3512, 1896, 4602]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [389, -1234, 4602]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4705, 1299, 4602]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [1467, 1242, 4602]
  - name: installed_pipe_1
    type: cylinder
    size: [87, 5641]
    xyz: [2820, -2649, 1021]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [5641, 400, 100]
    xyz: [2820, -2611, 3267]
  - name: cable_tray_2
    type: box
    size: [5641, 400, 100]
    xyz: [2820, -2611, 3237]
  - name: ventilation_duct_1
    type: cylinder
    size: [447, 5641]
    xyz: [2820, -552, 4155]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1179, 577, 2047]
    xyz: [2150, -1837, 1023]
  - name: ventilation_fan_1
    type: box
    size: [1061, 1132, 1110]
    xyz: [2568, -2086, 3346]
  grasp_pipe:
    xyz: [2756, -970, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 5352
    seed: 100203922
    roughness: 17
    resolution: 50
    bulge:
      xyz: [5181, -2511, 3397]
      radius: 428
task:
  key_poses:
    home:
      tcp: [156, 980, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2756, -970, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2756, -970, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2912, -1711, 2558]
      rpy: [90, 0, 0]
    d:
      tcp: [2612, -2131, 2508]
      rpy: [90, 0, 0]
    e:
      tcp: [2612, -2531, 2458]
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
