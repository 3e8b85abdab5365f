# Scene 19 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 1 of its stream (0 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-19
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3001, 1975, 1000]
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
pipe: {length: 4007, outer_diameter: 150, wall_thickness: 20, mass: 199}
scene:
  roadway: {length: 6223, width: 5844, height: 4951, wall_thickness: 200}
  vehicle:
    xyz: [3001, 775, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3001, -550, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3001, -75, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3001, -1025, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [801, -550, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5201, -550, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 4007]
    xyz: [3001, -325, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1921, -2722, 2186]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4325, -2722, 2186]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [3949, -1675, 4851]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [1177, -1809, 4851]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [1057, -1058, 4851]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [1464, -1331, 4851]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4285, -2276, 4851]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [2803, 2287, 4851]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [4838, 1578, 4851]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [5257, -1745, 4851]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [4325, 2055, 4851]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [3593, -1821, 4851]
  - name: roof_bolt_11
    type: cylinder
    size: [20, 200]
    xyz: [3846, 657, 4851]
  - name: roof_bolt_12
    type: cylinder
    size: [20, 200]
    xyz: [4594, 46, 4851]
  - name: installed_pipe_1
    type: cylinder
    size: [56, 6223]
    xyz: [3111, 2791, 3307]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [64, 6223]
    xyz: [3111, -2783, 693]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [95, 6223]
    xyz: [3111, 2752, 1571]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [6223, 400, 100]
    xyz: [3111, -2722, 3013]
  - name: ventilation_duct_1
    type: cylinder
    size: [367, 6223]
    xyz: [3111, 142, 4484]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [993, 783, 1654]
    xyz: [1121, -1923, 827]
  - name: ventilation_fan_1
    type: box
    size: [1162, 999, 1054]
    xyz: [1157, -2004, 3524]
  grasp_pipe:
    xyz: [3001, -675, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 4134
    seed: 1127375808
    roughness: 15
    resolution: 50
    bulge:
      xyz: [680, -2622, 3190]
      radius: 340
task:
  key_poses:
    home:
      tcp: [401, 1275, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3001, -675, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3001, -675, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3423, -1822, 2416]
      rpy: [90, 0, 0]
    d:
      tcp: [3123, -2242, 2366]
      rpy: [90, 0, 0]
    e:
      tcp: [3123, -2642, 2316]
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
