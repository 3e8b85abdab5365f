# Scene 12 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 3 of its stream (2 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-12
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2798, 1918, 1000]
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
pipe: {length: 3578, outer_diameter: 150, wall_thickness: 20, mass: 190}
scene:
  roadway: {length: 5686, width: 5966, height: 5017, wall_thickness: 200}
  vehicle:
    xyz: [2798, 718, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2798, -607, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2798, -132, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2798, -1082, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [598, -607, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [4998, -607, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3578]
    xyz: [2798, -382, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1608, -2783, 2270]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3756, -2783, 2270]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [4248, -680, 4917]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [530, 420, 4917]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [1998, 1553, 4917]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [3259, 1901, 4917]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [3116, -2149, 4917]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [490, 184, 4917]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [1706, 784, 4917]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [2988, -883, 4917]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [1242, 2306, 4917]
  - name: installed_pipe_1
    type: cylinder
    size: [58, 5686]
    xyz: [2843, 2850, 1690]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [83, 5686]
    xyz: [2843, 2825, 3003]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [66, 5686]
    xyz: [2843, 2842, 2870]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [5686, 400, 100]
    xyz: [2843, 2783, 3522]
  - name: cable_tray_2
    type: box
    size: [5686, 400, 100]
    xyz: [2843, 2783, 3647]
  - name: ventilation_duct_1
    type: cylinder
    size: [418, 5686]
    xyz: [2843, 998, 4499]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1005, 651, 1778]
    xyz: [2485, -1687, 889]
  - name: drill_mast_2
    type: box
    size: [1033, 719, 1762]
    xyz: [703, -1929, 881]
  - name: ventilation_fan_1
    type: box
    size: [868, 1033, 1392]
    xyz: [4272, -1966, 3574]
  - name: ventilation_fan_2
    type: box
    size: [1027, 1190, 1102]
    xyz: [3678, -2074, 3564]
  grasp_pipe:
    xyz: [2798, -732, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 4026
    seed: 1165098651
    roughness: 20
    resolution: 50
    bulge:
      xyz: [386, -2683, 1556]
      radius: 407
task:
  key_poses:
    home:
      tcp: [198, 1218, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2798, -732, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2798, -732, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2982, -1883, 2500]
      rpy: [90, 0, 0]
    d:
      tcp: [2682, -2303, 2450]
      rpy: [90, 0, 0]
    e:
      tcp: [2682, -2703, 2400]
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
