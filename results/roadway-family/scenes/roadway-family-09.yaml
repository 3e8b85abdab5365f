# Scene 9 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 6 of its stream (5 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-09
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3290, 1830, 1000]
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
pipe: {length: 3585, outer_diameter: 150, wall_thickness: 20, mass: 162}
scene:
  roadway: {length: 6385, width: 5799, height: 5007, wall_thickness: 200}
  vehicle:
    xyz: [3290, 630, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3290, -695, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3290, -220, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3290, -1170, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [1090, -695, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5490, -695, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3585]
    xyz: [3290, -470, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1932, -2699, 2165]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4084, -2699, 2165]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [2216, -283, 4907]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [2959, 1854, 4907]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [5539, 681, 4907]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [2648, 1204, 4907]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [1402, 245, 4907]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [5042, 885, 4907]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [3914, -504, 4907]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [4199, 1551, 4907]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [2995, -1602, 4907]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [2664, -1863, 4907]
  - name: roof_bolt_11
    type: cylinder
    size: [20, 200]
    xyz: [4771, -1582, 4907]
  - name: roof_bolt_12
    type: cylinder
    size: [20, 200]
    xyz: [5878, -437, 4907]
  - name: installed_pipe_1
    type: cylinder
    size: [110, 6385]
    xyz: [3192, 2714, 2137]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [67, 6385]
    xyz: [3192, 2757, 2294]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [77, 6385]
    xyz: [3192, -2747, 2842]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [339, 6385]
    xyz: [3192, 414, 4568]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1048, 549, 1968]
    xyz: [5308, -2019, 984]
  - name: ventilation_fan_1
    type: box
    size: [837, 841, 1126]
    xyz: [941, -2152, 3489]
  - name: ventilation_fan_2
    type: box
    size: [1167, 1070, 1226]
    xyz: [1198, -1988, 3460]
  grasp_pipe:
    xyz: [3290, -820, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 4894
    seed: 1615775932
    roughness: 17
    resolution: 50
    bulge:
      xyz: [5345, -2599, 2811]
      radius: 445
task:
  key_poses:
    home:
      tcp: [690, 1130, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3290, -820, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3290, -820, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3308, -1799, 2395]
      rpy: [90, 0, 0]
    d:
      tcp: [3008, -2219, 2345]
      rpy: [90, 0, 0]
    e:
      tcp: [3008, -2619, 2295]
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
