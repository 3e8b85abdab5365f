# Scene 20 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 22 of its stream (21 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-20
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3260, -1751, 1000]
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
pipe: {length: 3683, outer_diameter: 150, wall_thickness: 20, mass: 194}
scene:
  roadway: {length: 6305, width: 5638, height: 4768, wall_thickness: 200}
  vehicle:
    xyz: [3260, -551, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3260, 774, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3260, 299, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3260, 1249, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [1060, 774, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5460, 774, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3683]
    xyz: [3260, 549, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [2326, 2619, 1959]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4536, 2619, 1959]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [5756, -1674, 4668]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [3598, -2199, 4668]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [401, -2162, 4668]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [4472, 2183, 4668]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [2987, 80, 4668]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [4384, 123, 4668]
  - name: installed_pipe_1
    type: cylinder
    size: [117, 6305]
    xyz: [3152, -2627, 3288]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [6305, 400, 100]
    xyz: [3152, 2619, 2809]
  - name: cable_tray_2
    type: box
    size: [6305, 400, 100]
    xyz: [3152, 2619, 4011]
  - name: ventilation_duct_1
    type: cylinder
    size: [377, 6305]
    xyz: [3152, -407, 4291]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1079, 582, 1995]
    xyz: [4397, 1841, 997]
  - name: ventilation_fan_1
    type: box
    size: [992, 999, 1284]
    xyz: [4324, 2014, 3327]
  - name: ventilation_fan_2
    type: box
    size: [972, 958, 1239]
    xyz: [1998, 1930, 3340]
  grasp_pipe:
    xyz: [3260, 899, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 7610
    seed: 617559831
    roughness: 13
    resolution: 50
    bulge:
      xyz: [5755, 2519, 3449]
      radius: 383
task:
  key_poses:
    home:
      tcp: [660, -1051, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3260, 899, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3260, 899, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3731, 1719, 2189]
      rpy: [-90, 0, 0]
    d:
      tcp: [3431, 2139, 2139]
      rpy: [-90, 0, 0]
    e:
      tcp: [3431, 2539, 2089]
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
