"""The fixed-base arms example-robot-data ships, with their tool frame and gripper joints.

A catalogue, not a requirement: any URDF loads. It names, for each arm, the frame a tool
sits at and the joints of its gripper (locked when the arm presses with its tool), so that
tests and ``configs/arms/example_robot_data/`` cover every arm the package has.
"""

from __future__ import annotations

from typing import NamedTuple


class ExampleArm(NamedTuple):
    """One arm of example-robot-data.

    Attributes
    ----------
    name : the example-robot-data name.
    frame : the tool frame.
    gripper : joints of the gripper and their locked positions [rad or m].
    joints : the number of joints once the gripper is locked.
    """

    name: str
    frame: str
    gripper: dict[str, float]
    joints: int


_PANDA_FINGERS = {"panda_finger_joint1": 0.02, "panda_finger_joint2": 0.02}

#: Every fixed-base arm of example-robot-data (5.0), by name.
EXAMPLE_ARMS: dict[str, ExampleArm] = {
    arm.name: arm
    for arm in (
        ExampleArm(
            "bravo7_gripper",
            "grasping_poing",
            {"bravo_finger1_joint": 0.0, "bravo_finger2_joint": 0.0},
            6,
        ),
        ExampleArm("bravo7_no_ee", "contact_point", {}, 6),
        ExampleArm("kinova", "j2s6s200_end_effector", {}, 6),
        ExampleArm("panda", "panda_hand_tcp", _PANDA_FINGERS, 7),
        ExampleArm("panda_collision", "panda_hand_tcp", _PANDA_FINGERS, 7),
        ExampleArm("talos_arm", "gripper_left_base_link", {"gripper_left_joint": 0.0}, 6),
        ExampleArm("ur3", "tool0", {}, 6),
        ExampleArm("ur3_gripper", "tool0", {}, 6),
        ExampleArm("ur3_limited", "tool0", {}, 6),
        ExampleArm("ur5", "tool0", {}, 6),
        ExampleArm("ur5_gripper", "tool0", {}, 6),
        ExampleArm("ur5_limited", "tool0", {}, 6),
        ExampleArm("ur10", "tool0", {}, 6),
        ExampleArm("ur10_limited", "tool0", {}, 6),
        ExampleArm("xarm7", "link_eef", {}, 7),
        ExampleArm("z1", "gripperStator", {"jointGripper": 0.0}, 6),
    )
}
