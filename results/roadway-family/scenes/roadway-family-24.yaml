# Scene 24 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 5 of its stream (4 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-24
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2950, -1962, 1000]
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
pipe: {length: 3460, outer_diameter: 150, wall_thickness: 20, mass: 143}
scene:
  roadway: {length: 5836, width: 6080, height: 5074, wall_thickness: 200}
  vehicle:
    xyz: [2950, -762, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2950, 563, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2950, 88, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2950, 1038, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [750, 563, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5150, 563, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3460]
    xyz: [2950, 338, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1945, 2840, 2025]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4021, 2840, 2025]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [812, -981, 4974]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [4770, 2252, 4974]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [4431, 647, 4974]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [3791, -2101, 4974]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4341, -786, 4974]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [3151, -237, 4974]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [2907, 1243, 4974]
  - name: installed_pipe_1
    type: cylinder
    size: [79, 5836]
    xyz: [2918, -2886, 1459]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [111, 5836]
    xyz: [2918, -2854, 1918]
    rpy: [0, 90, 0]
  - name: ventilation_duct_1
    type: cylinder
    size: [375, 5836]
    xyz: [2918, -870, 4599]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [973, 738, 1626]
    xyz: [4894, 1924, 813]
  - name: drill_mast_2
    type: box
    size: [1087, 708, 2035]
    xyz: [3970, 1846, 1017]
  - name: ventilation_fan_1
    type: box
    size: [1095, 901, 1333]
    xyz: [3056, 2195, 3642]
  grasp_pipe:
    xyz: [2950, 688, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 6756
    seed: 471048912
    roughness: 21
    resolution: 50
    bulge:
      xyz: [5166, 2740, 1501]
      radius: 353
task:
  key_poses:
    home:
      tcp: [350, -1262, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2950, 688, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2950, 688, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3283, 1940, 2255]
      rpy: [-90, 0, 0]
    d:
      tcp: [2983, 2360, 2205]
      rpy: [-90, 0, 0]
    e:
      tcp: [2983, 2760, 2155]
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
