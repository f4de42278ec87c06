"""Locking joints of a URDF: the reduced arm has the same kinematics at the locked positions."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.robot import RobotModel
from afsmc_pin.robot.locked_joints import lock_joints, locked_positions

PLANAR3 = PROJECT_ROOT / "urdf" / "planar3.urdf"


def test_locked_revolute_joint_keeps_the_tool_where_the_full_arm_puts_it():
    full = RobotModel.from_urdf(PLANAR3)
    reduced = RobotModel.from_urdf_string(lock_joints(full.urdf_xml, {"joint3": 0.5}))
    assert reduced.joint_names == ["joint1", "joint2"]
    q = np.array([0.3, -0.7])
    tool_full = full.frame_position(np.r_[q, 0.5], full.frame_id("tool"))
    tool_reduced = reduced.frame_position(q, reduced.frame_id("tool"))
    np.testing.assert_allclose(tool_reduced, tool_full, atol=1e-12)


def test_panda_fingers_locked_open_leave_seven_joints_and_the_same_tcp():
    full = RobotModel.from_example_robot_data("panda")
    locked = {"panda_finger_joint1": 0.03, "panda_finger_joint2": 0.03}
    reduced = RobotModel.from_urdf_string(lock_joints(full.urdf_xml, locked))
    assert reduced.nq == 7 and "panda_finger_joint1" not in reduced.joint_names
    q = np.array([0.1, -0.5, 0.2, -2.0, 0.1, 1.5, 0.7])
    for frame in ("panda_hand_tcp", "panda_leftfinger"):
        np.testing.assert_allclose(
            reduced.frame_position(q, reduced.frame_id(frame)),
            full.frame_position(np.r_[q, 0.03, 0.03], full.frame_id(frame)),
            atol=1e-12,
        )


def test_a_list_locks_at_zero_and_bad_joints_are_config_errors():
    assert locked_positions(["a", "b"]) == {"a": 0.0, "b": 0.0}
    xml = PLANAR3.read_text()
    with pytest.raises(ConfigError, match=r"robot.locked_joints: 'tool_joint' is not a movable"):
        lock_joints(xml, {"tool_joint": 0.0})
    with pytest.raises(
        ConfigError, match=r"joint2 = 4.0 is outside its limits \[-3.1416, 3.1416\]"
    ):
        lock_joints(xml, {"joint2": 4.0})
    # Locking them all leaves no robot to control: say so, not "q has 3 entries, 0 needed".
    with pytest.raises(ConfigError, match=r"locks every movable joint \(joint1, joint2, joint3\)"):
        lock_joints(xml, {"joint1": 0.0, "joint2": 0.0, "joint3": 0.0})


def test_transmission_blocks_are_not_joints():
    """UR5's URDF names each joint again inside <transmission>: those are not joints."""
    from afsmc_pin.robot import RobotModel

    ur5 = RobotModel.from_example_robot_data("ur5")
    assert "<transmission" in ur5.urdf_xml
    xml = lock_joints(ur5.urdf_xml, {"wrist_3_joint": 0.3})
    locked = RobotModel.from_urdf_string(xml, ur5.source)
    assert locked.joint_names == ur5.joint_names[:-1]
    with pytest.raises(
        ConfigError,
        match="'bogus' is not a movable joint of the URDF "
        r"\(joints: shoulder_pan_joint, shoulder_lift_joint",
    ):
        lock_joints(ur5.urdf_xml, {"bogus": 0.0})
