"""Orientation task axes: rotation-vector coordinates, SO(3)-log error, angular Jacobian rows."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from afsmc_pin.exceptions import ConfigError, FrameNotFound
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.robot import RobotModel, RobotState, TaskSpace
from afsmc_pin.robot.task_space import task_error

Q0 = np.array([0.0, -1.571, 1.571, 0.0, 1.571, 0.0])
POSE_AXES = ["x", "y", "z", "rx", "ry", "rz"]


@pytest.fixture(scope="module")
def ur5() -> RobotModel:
    return RobotModel.from_example_robot_data("ur5")


def rotation(robot: RobotModel, q: np.ndarray) -> np.ndarray:
    frame = robot.frame_id("tool0")
    pin.framesForwardKinematics(robot.model, robot.data, q)
    return np.array(robot.data.oMf[frame].rotation)


def test_orientation_coordinates_are_the_log_relative_to_the_initial_orientation(ur5):
    task = TaskSpace.at_configuration(ur5, "tool0", POSE_AXES, Q0)
    np.testing.assert_allclose(RobotState(ur5, task, Q0, np.zeros(6)).x[3:], 0.0, atol=1e-12)
    q = Q0 + np.array([0.2, -0.1, 0.3, 0.4, -0.2, 0.5])
    x = RobotState(ur5, task, q, np.zeros(6)).x
    expected = pin.log3(rotation(ur5, q) @ rotation(ur5, Q0).T)
    np.testing.assert_allclose(x[3:], expected, atol=1e-12)


def test_angular_rows_of_j_give_the_world_angular_velocity(ur5):
    task = TaskSpace.at_configuration(ur5, "tool0", ["rx", "ry", "rz", "z"], Q0)
    rng = np.random.default_rng(3)
    q, v = Q0 + rng.normal(0.0, 0.3, 6), rng.normal(0.0, 1.0, 6)
    state = RobotState(ur5, task, q, v)
    step = 1e-6
    # R(q + h v) R(q)ᵀ = exp3(h ω) for a world angular velocity ω.
    omega = pin.log3(rotation(ur5, q + step * v) @ rotation(ur5, q).T) / step
    np.testing.assert_allclose(state.J[:3] @ v, omega, atol=1e-5)
    np.testing.assert_allclose(state.xdot[:3], omega, atol=1e-5)
    assert task.rows.tolist() == [3, 4, 5, 2]


def test_full_orientation_error_is_the_so3_log_of_r_rd_transpose():
    rng = np.random.default_rng(4)
    for _ in range(20):
        phi, phi_desired = rng.normal(0.0, 1.2, 3), rng.normal(0.0, 1.2, 3)
        x = np.r_[0.1, 0.2, 0.3, phi]
        x_desired = np.r_[0.0, 0.2, 0.5, phi_desired]
        error = task_error(POSE_AXES, x, x_desired)
        np.testing.assert_allclose(error[:3], [0.1, 0.0, -0.2], atol=1e-12)
        # The rotation error takes R_d onto R in the world frame, and is at most π.
        np.testing.assert_allclose(
            pin.exp3(error[3:]) @ pin.exp3(phi_desired), pin.exp3(phi), atol=1e-9
        )
        assert np.linalg.norm(error[3:]) <= np.pi + 1e-9
    # Near ±π the plain difference φ − φ_d would be ≈ 2π; the log takes the short way.
    half_turn = np.r_[0.0, 0.0, 0.0, 0.0, 0.0, 3.1]
    minus_half_turn = np.r_[0.0, 0.0, 0.0, 0.0, 0.0, -3.1]
    error = task_error(POSE_AXES, half_turn, minus_half_turn)
    np.testing.assert_allclose(error[3:], [0.0, 0.0, 6.2 - 2 * np.pi], atol=1e-9)


def test_error_works_on_a_whole_log_and_on_orientation_subsets():
    rng = np.random.default_rng(5)
    x, x_desired = rng.normal(0.0, 0.5, (7, 6)), rng.normal(0.0, 0.5, (7, 6))
    rows = task_error(POSE_AXES, x, x_desired)
    for i in range(7):
        np.testing.assert_allclose(rows[i], task_error(POSE_AXES, x[i], x_desired[i]))
    # With a subset the other components are unknown: the selected differences are used.
    subset = task_error(["x", "ry"], x[0, :2], x_desired[0, :2])
    np.testing.assert_allclose(subset, x[0, :2] - x_desired[0, :2])


@pytest.mark.parametrize(
    ("axes", "message"),
    [
        (["x", "roll"], r"'roll' is not a task axis \(allowed: x, y, z, rx, ry, rz\)"),
        (["x", "x"], r"axes \[.x., .x.\] repeat an axis"),
        ([], "at least one task axis"),
    ],
)
def test_bad_task_axes_are_config_errors(ur5, axes, message):
    with pytest.raises(ConfigError, match="robot.task_axes: " + message):
        TaskSpace(ur5, "tool0", axes)


def test_more_axes_than_joints_is_an_error():
    planar3 = RobotModel.from_urdf(PROJECT_ROOT / "urdf" / "planar3.urdf")
    with pytest.raises(ConfigError, match="4 task axes exceed the robot's 3 joints"):
        TaskSpace(planar3, "tool", ["x", "z", "ry", "y"])


def test_unknown_frame_lists_the_frames(ur5):
    with pytest.raises(
        FrameNotFound,
        match=r"frame 'tool9' is not in the model \(did you mean tool0\? frames: .*tool0",
    ):
        TaskSpace(ur5, "tool9", ["x"])
