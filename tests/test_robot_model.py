"""Loading arms from URDF files and example-robot-data names."""

from __future__ import annotations

import pytest

from afsmc_pin.exceptions import FrameNotFound, RobotLoadError
from afsmc_pin.robot import RobotModel


def test_paper_urdf_loads_with_table1_masses(two_link):
    assert two_link.nq == 2
    assert two_link.joint_names == ["joint1", "joint2"]
    masses = [inertia.mass for inertia in two_link.model.inertias][1:]
    assert masses == pytest.approx([15.61, 11.36], abs=1e-12)
    assert list(two_link.model.gravity.linear) == pytest.approx([0.0, 0.0, -9.81])


def test_example_robot_data_name_loads_a_fixed_base_arm():
    robot = RobotModel.from_example_robot_data("ur5")
    assert robot.nq == 6
    assert robot.source.example_robot_data == "ur5"
    assert robot.source.urdf_path is not None and robot.source.urdf_path.is_file()
    assert robot.frame_id("tool0") > 0


def test_unknown_example_robot_data_name_lists_known_names():
    with pytest.raises(RobotLoadError, match="no robot 'nonexistent'.*panda"):
        RobotModel.from_example_robot_data("nonexistent")


def test_floating_base_robot_is_refused():
    with pytest.raises(RobotLoadError, match="floating base"):
        RobotModel.from_example_robot_data("solo12")


def test_missing_urdf_file(tmp_path):
    with pytest.raises(RobotLoadError, match="does not exist"):
        RobotModel.from_urdf(tmp_path / "missing.urdf")


def test_unknown_frame_lists_frames(two_link):
    with pytest.raises(FrameNotFound, match="'hand' is not in the model.*tool"):
        two_link.frame_id("hand")


def test_a_name_shared_by_a_link_and_a_joint_means_the_link_or_is_chosen_by_type():
    from afsmc_pin.exceptions import AmbiguousFrame

    z1 = RobotModel.from_example_robot_data("z1")
    body = z1.frame_id("gripperStator")
    assert str(z1.model.frames[body].type) == "BODY"
    joint = z1.frame_id("gripperStator", "fixed_joint")
    assert joint != body and str(z1.model.frames[joint].type) == "FIXED_JOINT"
    with pytest.raises(AmbiguousFrame, match="of type 'op_frame' is not unique or absent"):
        z1.frame_id("gripperStator", "op_frame")


def test_the_duplicate_frame_config_error_is_one_line(capsys):
    from afsmc_pin.cli import main

    config = "configs/arms/example_robot_data/z1.yaml"
    args = ["inspect", config, "--set", "robot.frame={name: gripperStator, type: joint}"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.splitlines() == [
        "afsmc-pin: error: robot.frame: frame 'gripperStator' of type 'joint' is not unique "
        "or absent (types: fixed_joint, body)"
    ]
    assert (
        main(["inspect", config, "--set", "robot.frame={name: gripperStator, type: fixed_joint}"])
        == 0
    )
