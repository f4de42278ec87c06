"""Joint friction and armature of a robot model: the URDF's, a config's, and M with armature."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.robot import RobotModel, RobotState, TaskSpace
from afsmc_pin.robot.joint_friction import apply_joint_dynamics

ROOT = Path(__file__).resolve().parents[1]
TWO_LINK = ROOT / "urdf" / "two_link_planar.urdf"


def two_link() -> RobotModel:
    return RobotModel.from_urdf(TWO_LINK)


def test_urdf_dynamics_are_read():
    """The xArm 7's URDF declares damping and friction: viscous b and F_c = F_s."""
    robot = RobotModel.from_example_robot_data("xarm7")
    np.testing.assert_array_equal(robot.joint_friction.coulomb, np.ones(7))
    np.testing.assert_array_equal(robot.joint_friction.static, np.ones(7))
    np.testing.assert_array_equal(robot.joint_friction.viscous, [10, 10, 5, 5, 5, 2, 2])
    np.testing.assert_array_equal(robot.armature, np.zeros(7))
    assert robot.joint_friction.dry and robot.joint_friction.has_viscous
    assert not two_link().joint_friction.dry


def test_values_for_every_joint_a_list_or_by_name():
    robot = two_link()
    apply_joint_dynamics(robot, coulomb=1.0, viscous=[0.1, 0.2], armature={"joint2": 0.05})
    friction = robot.joint_friction
    np.testing.assert_array_equal(friction.coulomb, [1.0, 1.0])
    np.testing.assert_array_equal(friction.static, [1.0, 1.0])  # default: the Coulomb level
    np.testing.assert_array_equal(friction.viscous, [0.1, 0.2])
    np.testing.assert_array_equal(robot.armature, [0.0, 0.05])
    np.testing.assert_array_equal(robot.model.friction, [1.0, 1.0])
    np.testing.assert_array_equal(robot.model.damping, [0.1, 0.2])
    apply_joint_dynamics(robot, static={"joint1": 1.5})
    np.testing.assert_array_equal(robot.joint_friction.static, [1.5, 1.0])
    # a new Coulomb level moves the static one where it was equal to the old Coulomb one
    apply_joint_dynamics(robot, coulomb=1.2)
    np.testing.assert_array_equal(robot.joint_friction.static, [1.5, 1.2])
    with pytest.raises(AttributeError):
        robot.joint_friction.coulomb = np.zeros(2)  # type: ignore[misc]  # frozen
    with pytest.raises(ValueError, match="read-only"):
        robot.joint_friction.coulomb[0] = 3.0


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"coulomb": -1.0}, "robot.friction.coulomb: must be finite and >= 0"),
        ({"coulomb": [1.0]}, "robot.friction.coulomb: has 1 values, 2 needed"),
        ({"viscous": {"elbow": 1.0}}, "robot.friction.viscous: joints ['elbow'] are not joints"),
        ({"coulomb": 1.0, "static": 0.5}, "robot.friction.static: joint 'joint1' breaks away"),
        ({"armature": "a"}, "robot.armature: must be a number"),
    ],
)
def test_bad_values_are_one_line_errors(values, message):
    with pytest.raises(ConfigError) as error:
        apply_joint_dynamics(two_link(), **values)
    assert str(error.value).startswith(message)


def test_armature_adds_to_the_diagonal_of_M_in_crba_rnea_and_aba():
    """Pinocchio's model.armature enters M (crba), the inverse dynamics and ABA."""
    robot = RobotModel.from_example_robot_data("ur5")
    q = np.array([0.3, -1.0, 1.2, -0.4, 0.8, 0.2])
    v = np.array([0.1, -0.2, 0.3, 0.1, -0.1, 0.2])
    task = TaskSpace.at_configuration(robot, "tool0", ["x", "y", "z"], q)
    M0 = RobotState(robot, task, q, v).M
    armature = np.array([0.1, 0.2, 0.3, 0.05, 0.05, 0.01])
    apply_joint_dynamics(robot, armature=armature)
    state = RobotState(robot, task, q, v)
    np.testing.assert_allclose(np.triu(state.M - M0), np.diag(armature), atol=1e-12)
    a = np.array([0.5, -0.3, 0.2, 1.0, -1.0, 0.4])
    tau = pin.rnea(robot.model, robot.data, q, v, a)
    np.testing.assert_allclose(pin.aba(robot.model, robot.data, q, v, tau), a, atol=1e-10)
    M = np.triu(state.M) + np.triu(state.M, 1).T
    np.testing.assert_allclose(tau, M @ a + state.C @ v + state.G, atol=1e-10)


def test_config_sets_the_plant_not_the_controller(tmp_path):
    """robot.friction/armature reach the plant's model; estimates.robot.* the controller's."""
    overrides = [
        "robot.friction.coulomb=1.0",
        "robot.friction.viscous=0.1",
        "robot.armature=0.1",
        "simulation.duration=0.01",
    ]
    config, base = load_config(ROOT / "configs" / "paper" / "nominal.yaml", overrides)
    experiment = build_experiment(config, base)
    np.testing.assert_array_equal(experiment.robot.joint_friction.coulomb, [1.0, 1.0])
    np.testing.assert_array_equal(experiment.robot.armature, [0.1, 0.1])
    assert experiment.plant.robot is experiment.robot
    estimate = experiment.estimated_robot
    assert not estimate.joint_friction.dry and not estimate.joint_friction.has_viscous
    np.testing.assert_array_equal(estimate.armature, [0.0, 0.0])
    config, base = load_config(
        ROOT / "configs" / "paper" / "nominal.yaml",
        [*overrides, "estimates.robot.armature=0.2", "estimates.robot.friction.coulomb=[0.5, 0.7]"],
    )
    estimate = build_experiment(config, base).estimated_robot
    np.testing.assert_array_equal(estimate.armature, [0.2, 0.2])
    np.testing.assert_array_equal(estimate.joint_friction.coulomb, [0.5, 0.7])
    with pytest.raises(ConfigError, match=r"^estimates\.robot\.friction\.static: joint 'joint1'"):
        config, base = load_config(
            ROOT / "configs" / "paper" / "nominal.yaml",
            ["estimates.robot.friction.coulomb=1", "estimates.robot.friction.static=0.5"],
        )
        build_experiment(config, base)
