# Scene 2 of the roadway family 'roadway-family' (roadway-family.yaml, seed 1): draw 2 of its stream (1 refused).
# Written by `python -m asdtrrt_ompl family`; change the family file, not this one.
name: roadway-family-02
robot:
  name: pipe_installer_6dof
  mount:
    xyz: [2954, 2033, 1000]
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
pipe: {length: 3572, outer_diameter: 150, wall_thickness: 20, mass: 177}
scene:
  roadway: {length: 5719, width: 5949, height: 4421, wall_thickness: 200}
  vehicle:
    xyz: [2954, 833, 500]
    size: [5200, 3800, 1000]
  obstacles:
  - name: bin_floor
    type: box
    size: [4400, 950, 50]
    xyz: [2954, -492, 1025]
  - name: bin_side_near
    type: box
    size: [4400, 50, 250]
    xyz: [2954, -17, 1125]
  - name: bin_side_far
    type: box
    size: [4400, 50, 300]
    xyz: [2954, -967, 1150]
  - name: bin_end_rear
    type: box
    size: [50, 950, 300]
    xyz: [754, -492, 1150]
  - name: bin_end_front
    type: box
    size: [50, 950, 300]
    xyz: [5154, -492, 1150]
  - name: bin_pipe_next
    type: cylinder
    size: [75, 3572]
    xyz: [2954, -267, 1130]
    rpy: [0, 90, 0]
  - name: bracket_arm_1
    type: box
    size: [100, 400, 100]
    xyz: [1545, -2774, 2077]
  - name: bracket_arm_2
    type: box
    size: [100, 400, 100]
    xyz: [3689, -2774, 2077]
  - name: roof_bolt_1
    type: cylinder
    size: [20, 200]
    xyz: [1949, -557, 4321]
  - name: roof_bolt_2
    type: cylinder
    size: [20, 200]
    xyz: [2868, 2007, 4321]
  - name: roof_bolt_3
    type: cylinder
    size: [20, 200]
    xyz: [4302, 1966, 4321]
  - name: roof_bolt_4
    type: cylinder
    size: [20, 200]
    xyz: [975, -2151, 4321]
  - name: roof_bolt_5
    type: cylinder
    size: [20, 200]
    xyz: [717, 284, 4321]
  - name: roof_bolt_6
    type: cylinder
    size: [20, 200]
    xyz: [4265, 1944, 4321]
  - name: roof_bolt_7
    type: cylinder
    size: [20, 200]
    xyz: [5142, -2287, 4321]
  - name: installed_pipe_1
    type: cylinder
    size: [55, 5719]
    xyz: [2859, -2844, 3189]
    rpy: [0, 90, 0]
  - name: installed_pipe_2
    type: cylinder
    size: [124, 5719]
    xyz: [2859, -2775, 2801]
    rpy: [0, 90, 0]
  - name: installed_pipe_3
    type: cylinder
    size: [93, 5719]
    xyz: [2859, -2806, 2770]
    rpy: [0, 90, 0]
  - name: cable_tray_1
    type: box
    size: [5719, 400, 100]
    xyz: [2859, 2774, 3215]
  - name: cable_tray_2
    type: box
    size: [5719, 400, 100]
    xyz: [2859, -2774, 3108]
  - name: ventilation_duct_1
    type: cylinder
    size: [373, 5719]
    xyz: [2859, -619, 3948]
    rpy: [0, 90, 0]
  - name: drill_mast_1
    type: box
    size: [1198, 840, 1640]
    xyz: [2470, -1778, 820]
  - name: drill_mast_2
    type: box
    size: [1130, 522, 1612]
    xyz: [1481, -1791, 806]
  - name: ventilation_fan_1
    type: box
    size: [973, 967, 1248]
    xyz: [2297, -1965, 3166]
  grasp_pipe:
    xyz: [2954, -617, 1130]
    rpy: [0, 90, 0]
  point_cloud:
    count: 6038
    seed: 2079577977
    roughness: 21
    resolution: 50
    bulge:
      xyz: [337, -2674, 3079]
      radius: 394
task:
  key_poses:
    home:
      tcp: [354, 1333, 2000]
      rpy: [180, 0, 0]
    a1:
      tcp: [2954, -617, 1725]
      rpy: [180, 0, 0]
    c1:
      tcp: [2954, -617, 1130]
      rpy: [180, 0, 0]
    f:
      tcp: [2917, -1874, 2307]
      rpy: [90, 0, 0]
    d:
      tcp: [2617, -2294, 2257]
      rpy: [90, 0, 0]
    e:
      tcp: [2617, -2694, 2207]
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
