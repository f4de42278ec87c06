"""Joint angles ↔ Pinocchio configurations: continuous joints (cos θ, sin θ) in one place."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.run import simulate_experiment
from afsmc_pin.robot import RobotModel, RobotState, TaskSpace

KINOVA = PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "kinova.yaml"


@pytest.fixture(scope="module")
def kinova():
    return RobotModel.from_example_robot_data("kinova")


def test_continuous_joints_become_cos_sin_and_back(kinova):
    assert (kinova.model.nq, kinova.nq) == (9, 6)
    q = np.array([2.5, 1.0, 2.0, -3.0, 3.0, 7.0])
    configuration = kinova.configuration(q)
    np.testing.assert_allclose(configuration[:2], [np.cos(2.5), np.sin(2.5)], rtol=1e-15)
    np.testing.assert_allclose(configuration[2:4], [1.0, 2.0], rtol=1e-15)
    # Angles come back wrapped into (−π, π] for continuous joints only.
    back = kinova.angles(configuration)
    np.testing.assert_allclose(back, [2.5, 1.0, 2.0, -3.0, 3.0, 7.0 - 2 * np.pi], atol=1e-12)
    assert np.isinf(kinova.lower_position_limit[[0, 3, 5]]).all()


def test_angle_integration_is_pinocchio_integrate(kinova):
    """θ + h θ̇ in angles is pin.integrate on the configuration (the circle's exponential map)."""
    rng = np.random.default_rng(3)
    q, v = rng.uniform(-3, 3, 6), rng.uniform(-2, 2, 6)
    expected = pin.integrate(kinova.model, kinova.configuration(q), 0.1 * v)
    np.testing.assert_allclose(kinova.configuration(q + 0.1 * v), expected, atol=1e-12)


def test_a_one_coordinate_arm_passes_its_angles_through_without_a_copy():
    robot = RobotModel.from_example_robot_data("ur5")
    q = np.linspace(-1, 1, 6)
    assert robot.configuration(q) is q


def test_kinematics_of_a_continuous_arm_match_pinocchio(kinova):
    q = np.array([0.3, 2.0, 1.5, -0.7, 2.2, 0.4])
    task = TaskSpace(kinova, "j2s6s200_end_effector", ["x", "y", "z"])
    state = RobotState(kinova, task, q, np.zeros(6))
    data = kinova.model.createData()
    pin.framesForwardKinematics(kinova.model, data, kinova.configuration(q))
    np.testing.assert_allclose(state.position_world, data.oMf[task.frame_id].translation)
    assert state.M.shape == (6, 6)


def test_a_continuous_joint_arm_runs_with_derived_gains_and_logs_angles():
    """Kinova (3 continuous joints, n = 6): no gains given, 2 s, the force is held."""
    config, base = load_config(KINOVA, ["simulation.duration=2.0", "references.position=null"])
    result = simulate_experiment(build_experiment(config, base))
    assert result.status == "completed"
    q = result.arrays["q"]
    assert q.shape == (len(result.arrays["t"]), 6)  # angles, not Pinocchio's 9 coordinates
    np.testing.assert_allclose(q[0], config.initial.q, rtol=1e-12)
    force = result.arrays["F"][:, 0]
    assert abs(force[-1] - 10.0) < 0.5, force[-1]
