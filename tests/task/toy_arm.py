"""A small hand-written arm with primitive collision geometry, for the generic-arms tests
that must run without example-robot-data (CI): four revolute joints (yaw, then three
pitches) and a locked prismatic finger; reach 0.7 m from the shoulder, which stands 0.3 m
above the base."""

from __future__ import annotations

from pathlib import Path

from asdtrrt_ompl.task.arm_models import ArmSpec

TOY_URDF = """<?xml version="1.0"?>
<robot name="toy_arm">
  <link name="base">
    <collision><origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry></collision>
  </link>
  <link name="turret">
    <collision><origin xyz="0 0 0.1"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="base"/><child link="turret"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="10" velocity="1"/>
  </joint>
  <link name="upper">
    <collision><origin xyz="0.15 0 0"/>
      <geometry><box size="0.3 0.05 0.05"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="turret"/><child link="upper"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="1"/>
  </joint>
  <link name="fore">
    <collision><origin xyz="0.15 0 0"/>
      <geometry><box size="0.3 0.04 0.04"/></geometry></collision>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <link name="hand">
    <collision><origin xyz="0.04 0 0"/>
      <geometry><box size="0.08 0.06 0.03"/></geometry></collision>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="fore"/><child link="hand"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="1"/>
  </joint>
  <link name="tcp"/>
  <joint name="tcp_mount" type="fixed">
    <parent link="hand"/><child link="tcp"/><origin xyz="0.1 0 0"/>
  </joint>
  <link name="finger">
    <collision><origin xyz="0.02 0 0"/>
      <geometry><box size="0.04 0.01 0.01"/></geometry></collision>
  </link>
  <joint name="finger_slide" type="prismatic">
    <parent link="hand"/><child link="finger"/><origin xyz="0.08 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0.0" upper="0.02" effort="10" velocity="1"/>
  </joint>
</robot>
"""

#: Disables one pair that adjacency would keep (base/hand) and none of the adjacent ones.
TOY_SRDF = """<?xml version="1.0"?>
<robot name="toy_arm">
  <disable_collisions link1="base" link2="hand" reason="Never"/>
</robot>
"""


def toy_spec(folder: Path, srdf: bool = False) -> ArmSpec:
    """The toy arm's spec, its files written into ``folder`` (the finger locked at 0)."""
    urdf = Path(folder) / "toy_arm.urdf"
    urdf.write_text(TOY_URDF)
    srdf_path = None
    if srdf:
        srdf_path = Path(folder) / "toy_arm.srdf"
        srdf_path.write_text(TOY_SRDF)
    return ArmSpec("toy", str(urdf), None if srdf_path is None else str(srdf_path), (),
                   (("finger_slide", 0.0),), "tcp", 0.7, "toy arm, 4 joints")
