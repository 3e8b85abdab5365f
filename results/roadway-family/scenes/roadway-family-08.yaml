# Scene 8 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 3 of its stream (2 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-08
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2853, -1935, 1000]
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
pipe: {length: 3410, outer_diameter: 150, wall_thickness: 20, mass: 143}
scene:
  roadway: {length: 5698, width: 5891, height: 5200, wall_thickness: 200}
  vehicle:
    xyz: [2853, -735, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2853, 590, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2853, 115, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2853, 1065, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [653, 590, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5053, 590, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3410]
    xyz: [2853, 365, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1168, 2745, 2237]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3214, 2745, 2237]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [5197, -998, 5100]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [5129, 1984, 5100]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [2831, -1304, 5100]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [4911, 182, 5100]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [2923, -526, 5100]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [4641, 2331, 5100]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [1069, 1697, 5100]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [2057, 2185, 5100]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [2875, -2200, 5100]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [2993, -1514, 5100]
  - name: roof_bolt_11
    type: cylinder
    size: [20, 200]
    xyz: [4640, 88, 5100]
  - name: roof_bolt_12
    type: cylinder
    size: [20, 200]
    xyz: [1276, -1738, 5100]
  - name: installed_pipe_1
    type: cylinder
    size: [116, 5698]
    xyz: [2849, 2754, 712]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [69, 5698]
    xyz: [2849, -2801, 1266]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [67, 5698]
    xyz: [2849, -2803, 2788]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [5698, 400, 100]
    xyz: [2849, 2745, 3611]
  - name: ventilation_duct_1
    type: cylinder
    size: [301, 5698]
    xyz: [2849, -185, 4799]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [811, 574, 1916]
    xyz: [1532, 1804, 958]
  - name: ventilation_fan_1
    type: box
    size: [1104, 925, 1314]
    xyz: [1689, 2072, 3627]
  - name: ventilation_fan_2
    type: box
    size: [812, 958, 1036]
    xyz: [3691, 1808, 3682]
  grasp_pipe:
    xyz: [2853, 715, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 5566
    seed: 272087292
    roughness: 15
    resolution: 50
    bulge:
      xyz: [4436, 2645, 3236]
      radius: 440
task:
  key_poses:
    home:
      tcp: [253, -1235, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2853, 715, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2853, 715, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2491, 1845, 2467]
      rpy: [-90, 0, 0]
    d:
      tcp: [2191, 2265, 2417]
      rpy: [-90, 0, 0]
    e:
      tcp: [2191, 2665, 2367]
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
