# Scene 5 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 1 of its stream (0 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-05
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3004, 1912, 1000]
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
pipe: {length: 3634, outer_diameter: 150, wall_thickness: 20, mass: 152}
scene:
  roadway: {length: 5976, width: 5764, height: 4626, wall_thickness: 200}
  vehicle:
    xyz: [3004, 712, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3004, -613, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3004, -138, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3004, -1088, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [804, -613, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5204, -613, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3634]
    xyz: [3004, -388, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1774, -2682, 2229]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3954, -2682, 2229]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [4294, -1237, 4526]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [3087, -1131, 4526]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [1380, -1204, 4526]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [5486, -994, 4526]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [5135, 2075, 4526]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [3594, -2014, 4526]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [3267, -139, 4526]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [2770, 1038, 4526]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [3378, -1232, 4526]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [4138, -1837, 4526]
  - name: roof_bolt_11
    type: cylinder
    size: [20, 200]
    xyz: [1328, -2135, 4526]
  - name: installed_pipe_1
    type: cylinder
    size: [115, 5976]
    xyz: [2988, 2692, 780]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [125, 5976]
    xyz: [2988, -2682, 3094]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [102, 5976]
    xyz: [2988, -2705, 1653]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [5976, 400, 100]
    xyz: [2988, -2682, 3276]
  - name: ventilation_duct_1
    type: cylinder
    size: [340, 5976]
    xyz: [2988, 1406, 4186]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1071, 771, 2088]
    xyz: [1917, -1661, 1044]
  - name: drill_mast_2
    type: box
    size: [1032, 859, 1866]
    xyz: [4225, -1779, 933]
  - name: ventilation_fan_1
    type: box
    size: [917, 1188, 1177]
    xyz: [2622, -1890, 3431]
  grasp_pipe:
    xyz: [3004, -738, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 7615
    seed: 18981247
    roughness: 12
    resolution: 50
    bulge:
      xyz: [5082, -2582, 3086]
      radius: 301
task:
  key_poses:
    home:
      tcp: [404, 1212, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3004, -738, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3004, -738, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3164, -1782, 2459]
      rpy: [90, 0, 0]
    d:
      tcp: [2864, -2202, 2409]
      rpy: [90, 0, 0]
    e:
      tcp: [2864, -2602, 2359]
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
