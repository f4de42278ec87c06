"""Every fixed-base arm of example-robot-data loads by name, locks its gripper, finds its tool."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from example_robot_data.robots_loader import ROBOTS

from afsmc_pin.exceptions import RobotLoadError
from afsmc_pin.experiments.config import RobotConfig
from afsmc_pin.experiments.runs.build import load_robot
from afsmc_pin.robot import RobotModel, RobotState, TaskSpace
from afsmc_pin.robot.example_arms import EXAMPLE_ARMS
from afsmc_pin.robot.inertial_check import InertialWarning

FIXED_BASE = sorted(name for name, cls in ROBOTS.items() if not getattr(cls, "free_flyer", False))


def test_the_catalogue_covers_every_fixed_base_single_arm():
    # The fixed-base models that are not single arms: hands, humanoid torsos, mobile bases,
    # pendulums and a finger.
    others = {
        "alex_nub_hands", "alex_psyonic_hands", "alex_sake_hands", "allegro_left_hand",
        "allegro_right_hand", "asr_twodof", "baxter", "double_pendulum",
        "double_pendulum_continuous", "double_pendulum_simple", "finger_edu", "tiago",
        "tiago_dual", "tiago_no_hand", "tiago_pro",
    }  # fmt: skip
    assert set(EXAMPLE_ARMS) == set(FIXED_BASE) - others


#: Fixed-base models whose URDF no simulation can use as shipped (one-line load errors).
UNPHYSICAL = {
    "bravo7_gripper": "joint bravo_finger1_joint': the links this joint moves have a total mass "
    r"of 0.0 kg: must be > 0 \(else M\(q\) is singular; a massless gripper finger can be locked",
}
#: Fixed-base models loaded with a warning (robot.inertial_check: warn), refused by strict.
NOT_RIGID = {
    "alex_psyonic_hands": "LeftPsyonicAbilityBaseLink': principal moments",
    "allegro_left_hand": "link_11.0': principal moments",
    "allegro_right_hand": "link_3.0': principal moments",
}


@pytest.mark.parametrize("name", FIXED_BASE)
def test_every_fixed_base_robot_loads_by_name_or_says_what_is_unphysical(name):
    if name in UNPHYSICAL:
        for mode in ("warn", "repair", "strict"):
            with pytest.raises(RobotLoadError, match=UNPHYSICAL[name]) as error:
                RobotModel.from_example_robot_data(name, inertial_check=mode)
            assert "\n" not in str(error.value)
        return
    if name in NOT_RIGID:
        with pytest.warns(InertialWarning, match=NOT_RIGID[name]):
            robot = RobotModel.from_example_robot_data(name)
        with pytest.raises(RobotLoadError, match=NOT_RIGID[name]) as error:
            RobotModel.from_example_robot_data(name, inertial_check="strict")
        assert "\n" not in str(error.value)
    else:
        robot = RobotModel.from_example_robot_data(name)
    assert robot.nq == robot.model.nv and len(robot.joint_names) == robot.nq
    q = np.zeros(robot.nq)
    assert robot.configuration(q).shape == (robot.model.nq,)


@pytest.mark.parametrize("arm", EXAMPLE_ARMS.values(), ids=lambda arm: arm.name)
def test_every_arm_locks_its_gripper_and_finds_its_tool(arm):
    config = RobotConfig(
        example_robot_data=arm.name,
        locked_joints=arm.gripper,
        frame=arm.frame,
        task_axes=["x", "y", "z", "rx", "ry", "rz"],
    )
    robot = load_robot(config, Path("."))
    assert robot.nq == arm.joints
    assert not set(arm.gripper) & set(robot.joint_names)
    task = TaskSpace(robot, arm.frame, config.task_axes)
    state = RobotState(robot, task, np.zeros(robot.nq), np.zeros(robot.nq))
    assert state.J.shape == (6, arm.joints) and np.all(np.isfinite(state.M))


def test_a_floating_base_robot_is_refused_with_one_line():
    with pytest.raises(Exception, match="floating base; only fixed-base arms"):
        RobotModel.from_example_robot_data("solo12")
