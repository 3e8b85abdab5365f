# Scene 3 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 1 of its stream (0 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-03
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [3110, -1740, 1000]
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
pipe: {length: 3751, outer_diameter: 150, wall_thickness: 20, mass: 164}
scene:
  roadway: {length: 6046, width: 5709, height: 4491, wall_thickness: 200}
  vehicle:
    xyz: [3110, -540, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [3110, 785, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [3110, 310, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [3110, 1260, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [910, 785, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5310, 785, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3751]
    xyz: [3110, 560, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [2198, 2654, 1954]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [4450, 2654, 1954]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [4995, 792, 4391]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [5319, -1746, 4391]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [2970, 2091, 4391]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [3175, 690, 4391]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [4176, -2014, 4391]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [5298, 1394, 4391]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [5211, 1662, 4391]
  - name: roof_bolt_8
    type: cylinder
    size: [20, 200]
    xyz: [2155, 256, 4391]
  - name: roof_bolt_9
    type: cylinder
    size: [20, 200]
    xyz: [1604, 478, 4391]
  - name: roof_bolt_10
    type: cylinder
    size: [20, 200]
    xyz: [481, 1249, 4391]
  - name: installed_pipe_1
    type: cylinder
    size: [91, 6046]
    xyz: [3023, -2688, 851]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [53, 6046]
    xyz: [3023, 2726, 2607]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [6046, 400, 100]
    xyz: [3023, -2654, 3032]
  - name: ventilation_duct_1
    type: cylinder
    size: [370, 6046]
    xyz: [3023, 831, 4021]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [890, 819, 1816]
    xyz: [834, 1832, 908]
  - name: drill_mast_2
    type: box
    size: [1139, 658, 1812]
    xyz: [854, 1815, 906]
  - name: ventilation_fan_1
    type: box
    size: [832, 958, 1155]
    xyz: [2499, 1964, 3309]
  grasp_pipe:
    xyz: [3110, 910, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 6181
    seed: 1647283319
    roughness: 12
    resolution: 50
    bulge:
      xyz: [5788, 2554, 2783]
      radius: 489
task:
  key_poses:
    home:
      tcp: [510, -1040, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [3110, 910, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [3110, 910, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [3624, 1754, 2184]
      rpy: [-90, 0, 0]
    d:
      tcp: [3324, 2174, 2134]
      rpy: [-90, 0, 0]
    e:
      tcp: [3324, 2574, 2084]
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
