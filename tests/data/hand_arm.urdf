<?xml version="1.0"?>
<!-- A hand-written six-joint pipe arm for the tests (not made by asdtrrt export): other
     link lengths than the paper's and other joint axes (pitch about y, telescope along x,
     a roll-pitch-yaw wrist about x, y, z).  SI units.  Root link = the scene's world. -->
<robot name="hand_arm">
  <link name="world"/>
  <link name="base"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="base"/>
    <origin xyz="2.9 -2.0 1.0" rpy="0 0 0"/>
  </joint>

  <link name="turret">
    <collision><origin xyz="0 0 -0.345"/><geometry><cylinder radius="0.2" length="0.68"/></geometry></collision>
  </link>
  <joint name="slew" type="revolute">
    <parent link="base"/><child link="turret"/>
    <origin xyz="0 0 0.7"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" velocity="0.35" effort="1000"/>
  </joint>

  <link name="outer_boom">
    <collision><origin xyz="1.0 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.14" length="2.0"/></geometry></collision>
  </link>
  <joint name="luff" type="revolute">
    <parent link="turret"/><child link="outer_boom"/>
    <origin xyz="0.35 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.9" upper="0.9" velocity="0.35" effort="1000"/>
  </joint>

  <link name="inner_boom">
    <collision><origin xyz="-1.1 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.11" length="1.9"/></geometry></collision>
    <collision><geometry><sphere radius="0.15"/></geometry></collision>
  </link>
  <joint name="telescope" type="prismatic">
    <parent link="outer_boom"/><child link="inner_boom"/>
    <origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="2.2" upper="4.4" velocity="0.25" effort="1000"/>
  </joint>

  <link name="wrist_roll"/>
  <joint name="roll" type="revolute">
    <parent link="inner_boom"/><child link="wrist_roll"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" velocity="0.35" effort="100"/>
  </joint>
  <link name="wrist_pitch"/>
  <joint name="pitch" type="revolute">
    <parent link="wrist_roll"/><child link="wrist_pitch"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.1" upper="2.1" velocity="0.35" effort="100"/>
  </joint>
  <link name="flange"/>
  <joint name="yaw" type="revolute">
    <parent link="wrist_pitch"/><child link="flange"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" velocity="0.35" effort="100"/>
  </joint>

  <!-- The gripper hangs from the flange: approach (its z) opposite to the flange's z. -->
  <link name="gripper">
    <collision><origin xyz="0 0 0.14"/><geometry><box size="0.4 0.2 0.2"/></geometry></collision>
  </link>
  <joint name="gripper_mount" type="fixed">
    <parent link="flange"/><child link="gripper"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="tcp"/>
  <joint name="tcp_mount" type="fixed">
    <parent link="gripper"/><child link="tcp"/>
    <origin xyz="0 0 0.36"/>
  </joint>
</robot>
