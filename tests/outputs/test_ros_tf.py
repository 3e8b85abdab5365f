"""The link transforms of the bag from a URDF's text (asdtrrt_ompl.outputs.ros_tf)."""

from __future__ import annotations

import numpy as np
import pytest

from asdtrrt_ompl.outputs.ros_tf import moving_tf, static_tf, urdf_joints

#: A root that is not ``world``, a revolute joint about z with an offset origin, a prismatic
#: joint along a non-unit axis, a fixed tool frame, and an undriven joint.
URDF = """<robot name="t">
  <link name="base"/><link name="a"/><link name="b"/><link name="tool"/><link name="c"/>
  <joint name="r" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="p" type="prismatic"><parent link="a"/><child link="b"/>
    <axis xyz="0 2 0"/></joint>
  <joint name="f" type="fixed"><parent link="b"/><child link="tool"/>
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="idle" type="continuous"><parent link="base"/><child link="c"/></joint>
</robot>"""


def _xyz_quat(t):
    return ([t.transform.translation.x, t.transform.translation.y, t.transform.translation.z],
            [t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
             t.transform.rotation.w])


def test_static_transforms_are_the_fixed_joints_and_world_to_the_root():
    msg = static_tf(7, urdf_joints(URDF))
    pairs = [(t.header.frame_id, t.child_frame_id) for t in msg.transforms]
    assert pairs == [("world", "base"), ("b", "tool")]
    assert _xyz_quat(msg.transforms[0]) == ([0, 0, 0], [0, 0, 0, 1])
    xyz, quat = _xyz_quat(msg.transforms[1])
    assert xyz == [0, 0, 0.5]
    np.testing.assert_allclose(quat, [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-15)
    assert {t.header.stamp.nanosec for t in msg.transforms} == {7}


def test_moving_transforms_turn_and_slide_along_the_axes():
    msg = moving_tf(0, urdf_joints(URDF), ["r", "p"], [np.pi / 2, 0.3])
    by_child = {t.child_frame_id: _xyz_quat(t) for t in msg.transforms}
    assert set(by_child) == {"a", "b", "c"}
    xyz, quat = by_child["a"]                      # origin first, then the turn about z
    np.testing.assert_allclose(xyz, [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(quat, [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-15)
    xyz, quat = by_child["b"]                      # the axis is normalised
    np.testing.assert_allclose(xyz, [0, 0.3, 0], atol=1e-15)
    assert quat == [0, 0, 0, 1]
    assert by_child["c"] == ([0, 0, 0], [0, 0, 0, 1])   # not driven: at 0


def test_a_urdf_with_two_roots_is_refused():
    two = URDF.replace('<parent link="base"/><child link="c"/>',
                       '<parent link="elsewhere"/><child link="c"/>')
    with pytest.raises(ValueError, match="no single tree"):
        static_tf(0, urdf_joints(two))
