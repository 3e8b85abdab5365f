# Scene 17 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 1 of its stream (0 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-17
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2866, -1725, 1000]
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
pipe: {length: 3988, outer_diameter: 150, wall_thickness: 20, mass: 172}
scene:
  roadway: {length: 5719, width: 5603, height: 4809, wall_thickness: 200}
  vehicle:
    xyz: [2866, -525, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2866, 800, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2866, 325, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2866, 1275, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [666, 800, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5066, 800, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3988]
    xyz: [2866, 575, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1912, 2601, 1943]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4306, 2601, 1943]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [902, 171, 4709]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [1465, 383, 4709]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [3621, 1490, 4709]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [2029, 278, 4709]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4179, -742, 4709]
  - name: installed_pipe_1
    type: cylinder
    size: [84, 5719]
    xyz: [2859, 2642, 2900]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [5719, 400, 100]
    xyz: [2859, -2601, 2862]
  - name: cable_tray_2
    type: box
    size: [5719, 400, 100]
    xyz: [2859, 2601, 4107]
  - name: ventilation_duct_1
    type: cylinder
    size: [433, 5719]
    xyz: [2859, -1153, 4276]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [872, 502, 1699]
    xyz: [5150, 1781, 849]
  - name: ventilation_fan_1
    type: box
    size: [978, 1174, 1088]
    xyz: [2716, 2062, 3593]
  grasp_pipe:
    xyz: [2866, 925, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 6991
    seed: 2046764623
    roughness: 16
    resolution: 50
    bulge:
      xyz: [639, 2501, 3115]
      radius: 376
task:
  key_poses:
    home:
      tcp: [266, -1025, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2866, 925, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2866, 925, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3409, 1701, 2173]
      rpy: [-90, 0, 0]
    d:
      tcp: [3109, 2121, 2123]
      rpy: [-90, 0, 0]
    e:
      tcp: [3109, 2521, 2073]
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
