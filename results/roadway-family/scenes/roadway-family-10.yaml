# Scene 10 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 7 of its stream (6 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-10
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3017, -1969, 1000]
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
pipe: {length: 3561, outer_diameter: 150, wall_thickness: 20, mass: 164}
scene:
  roadway: {length: 6341, width: 6149, height: 5048, wall_thickness: 200}
  vehicle:
    xyz: [3017, -769, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3017, 556, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3017, 81, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3017, 1031, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [817, 556, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5217, 556, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3561]
    xyz: [3017, 331, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [2204, 2874, 1963]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4342, 2874, 1963]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [4080, -281, 4948]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [4362, 743, 4948]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [5275, 1935, 4948]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [1146, 1045, 4948]
  - name: installed_pipe_1
    type: cylinder
    size: [115, 6341]
    xyz: [3170, 2884, 3586]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [82, 6341]
    xyz: [3170, 2917, 1631]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [55, 6341]
    xyz: [3170, -2944, 3814]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [6341, 400, 100]
    xyz: [3170, 2874, 3112]
  - name: ventilation_duct_1
    type: cylinder
    size: [338, 6341]
    xyz: [3170, -914, 4610]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [939, 865, 1926]
    xyz: [1716, 1925, 963]
  - name: drill_mast_2
    type: box
    size: [1035, 848, 1606]
    xyz: [3314, 1900, 803]
  - name: ventilation_fan_1
    type: box
    size: [1177, 1121, 1111]
    xyz: [2946, 2046, 3691]
  grasp_pipe:
    xyz: [3017, 681, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 6800
    seed: 1236960235
    roughness: 16
    resolution: 50
    bulge:
      xyz: [5627, 2774, 1705]
      radius: 474
task:
  key_poses:
    home:
      tcp: [417, -1269, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3017, 681, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3017, 681, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3573, 1974, 2193]
      rpy: [-90, 0, 0]
    d:
      tcp: [3273, 2394, 2143]
      rpy: [-90, 0, 0]
    e:
      tcp: [3273, 2794, 2093]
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
