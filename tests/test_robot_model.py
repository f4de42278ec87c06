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
