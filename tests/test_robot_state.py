"""Pinocchio's M, C, G, J, J̇q̇ on the paper's arm against the corrected eq. (55)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import L1, L2, closed_form_dynamics

from afsmc_pin.robot import RobotState

RNG = np.random.default_rng(7)
STATES = [(RNG.uniform(-np.pi, np.pi, 2), RNG.uniform(-3, 3, 2)) for _ in range(10)]


@pytest.mark.parametrize(("q", "v"), STATES)
def test_dynamics_match_corrected_closed_form(two_link, two_link_task, q, v):
    state = RobotState(two_link, two_link_task, q, v)
    M, C, G = closed_form_dynamics(q, v)
    np.testing.assert_allclose(state.M, M, rtol=0, atol=1e-9)
    np.testing.assert_allclose(state.C, C, rtol=0, atol=1e-9)
    np.testing.assert_allclose(state.G, G, rtol=0, atol=1e-9)


@pytest.mark.parametrize(("q", "v"), STATES)
def test_kinematics_match_closed_form(two_link, two_link_task, q, v):
    state = RobotState(two_link, two_link_task, q, v)
    q1, q12 = q[0], q[0] + q[1]
    x = np.array([L1 * np.cos(q1) + L2 * np.cos(q12), L1 * np.sin(q1) + L2 * np.sin(q12)])
    J = np.array(
        [
            [-L1 * np.sin(q1) - L2 * np.sin(q12), -L2 * np.sin(q12)],
            [L1 * np.cos(q1) + L2 * np.cos(q12), L2 * np.cos(q12)],
        ]
    )
    w1, w12 = v[0], v[0] + v[1]
    jdot_v = np.array(
        [
            -L1 * np.cos(q1) * w1**2 - L2 * np.cos(q12) * w12**2,
            -L1 * np.sin(q1) * w1**2 - L2 * np.sin(q12) * w12**2,
        ]
    )
    np.testing.assert_allclose(state.x, x, atol=1e-12)
    np.testing.assert_allclose(state.J, J, atol=1e-12)
    np.testing.assert_allclose(state.xdot, J @ v, atol=1e-12)
    np.testing.assert_allclose(state.Jdot_v, jdot_v, atol=1e-9)


@pytest.mark.parametrize(("q", "v"), STATES)
def test_mdot_minus_2c_is_skew_symmetric(two_link, two_link_task, q, v):
    eps = 1e-6
    M_plus = RobotState(two_link, two_link_task, q + eps * v, v).M
    M_minus = RobotState(two_link, two_link_task, q - eps * v, v).M
    M_dot = (M_plus - M_minus) / (2 * eps)
    N = M_dot - 2 * RobotState(two_link, two_link_task, q, v).C
    np.testing.assert_allclose(N + N.T, 0.0, atol=1e-6)


def test_jdot_v_matches_finite_difference_of_j(two_link, two_link_task):
    q, v = STATES[0]
    eps = 1e-6
    J_plus = RobotState(two_link, two_link_task, q + eps * v, v).J
    J_minus = RobotState(two_link, two_link_task, q - eps * v, v).J
    jdot_v = (J_plus - J_minus) / (2 * eps) @ v
    np.testing.assert_allclose(RobotState(two_link, two_link_task, q, v).Jdot_v, jdot_v, atol=1e-6)


def test_state_arrays_are_copies_refilled_by_update(two_link, two_link_task):
    q = np.array([0.1, 0.2])
    state = RobotState(two_link, two_link_task, q, np.zeros(2))
    q[0] = 5.0
    assert state.q[0] == 0.1
    J = state.J
    state.update(np.array([0.3, -0.4]), np.ones(2))
    assert J is state.J  # the same buffer, refilled in place
    np.testing.assert_array_equal(state.q, [0.3, -0.4])
    np.testing.assert_allclose(state.xdot, state.J @ np.ones(2), atol=1e-15)
    # M is computed lazily from the state's own q, even after the shared data moved on.
    other = RobotState(two_link, two_link_task, np.array([1.0, -1.0]), np.ones(2))
    assert other.M.shape == (2, 2)
    np.testing.assert_allclose(state.M, closed_form_dynamics(state.q, state.v)[0], atol=1e-9)


@pytest.mark.parametrize("arm", ["panda_table_circle", "planar3_wall"])
def test_jacobian_rate_kernel_is_pinocchios_and_prefetched_terms_are_the_lazy_ones(arm):
    import pinocchio as pin

    from afsmc_pin.experiments import load_config
    from afsmc_pin.experiments.config import PROJECT_ROOT
    from afsmc_pin.experiments.runs.build import build_experiment

    config, base_dir = load_config(PROJECT_ROOT / "configs" / "arms" / f"{arm}.yaml", [])
    experiment = build_experiment(config, base_dir)
    robot, task = experiment.estimated_robot, experiment.estimated_task
    rng = np.random.default_rng(11)
    q = experiment.q0 + 0.2 * rng.standard_normal(robot.nq)
    v = rng.standard_normal(robot.nq)
    state = RobotState(robot, task, q, v)
    model, data = robot.model, robot.model.createData()
    pin.computeJointJacobiansTimeVariation(model, data, state.configuration, v)
    expected = pin.getFrameJacobianTimeVariation(
        model, data, task.frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    assert np.abs(expected).max() > 0.1  # not a trivially zero rate
    np.testing.assert_allclose(state.jacobian_rate_world_aligned, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(state.Jdot, expected[task.rows], rtol=0, atol=1e-12)
    # With the terms prefetched, one update fills Pinocchio's arrays that the kernels read.
    lazy = {"M": state.M.copy(), "C": state.C.copy(), "G": state.G.copy()}
    prefetching = RobotState(robot, task, np.zeros(robot.nq), np.zeros(robot.nq))
    prefetching.prefetch({"M", "C", "G", "Jdot"})
    prefetching.update(q, v)
    M, C, G, joint_jacobian_rates = prefetching.dynamics_views
    np.testing.assert_array_equal(np.triu(M), np.triu(lazy["M"]))
    np.testing.assert_array_equal(C, lazy["C"])
    np.testing.assert_array_equal(G, lazy["G"])
    np.testing.assert_array_equal(joint_jacobian_rates, data.dJ)
    with pytest.raises(ValueError, match="unknown dynamics terms"):
        prefetching.prefetch({"Mdot"})
