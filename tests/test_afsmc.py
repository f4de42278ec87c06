"""AFSMC (Theorem 1): the law of eqs. (42)-(43), the adaptation of eq. (44), the nominal run."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_nominal

from afsmc_pin.contacts import Plane
from afsmc_pin.controllers import (
    AFSMC,
    PAPER_STEEP,
    AFSMCParams,
    ControllerContext,
    EnvironmentEstimate,
    SensingOptions,
    TSKFuzzy,
)
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.references import Constant, Exponential, ReferenceSet

WALL = Plane(np.array([0.61, 0.0, 0.0]), np.array([-1.0, 0.0, 0.0]))
Q0 = np.array([-0.78694, 1.57387])


def make_afsmc(robot, task, period=1e-3, **params):
    references = ReferenceSet(
        Constant(np.array([20.0])),
        Exponential(np.array([0.61, 0.0]), np.array([0.61, 0.5]), 1.0),
        Constant(Q0),
    )
    context = ControllerContext(
        robot, task, EnvironmentEstimate(WALL, 1e4), references, period, SensingOptions()
    )
    return AFSMC(context, AFSMCParams.paper_table2(period=period, **params))


def test_torque_is_eq42_with_table2_initial_values(two_link, two_link_task):
    controller = make_afsmc(two_link, two_link_task)
    q, v, wrench = Q0, np.array([0.1, -0.2]), np.array([3.0, 0.0, 0.0])
    tau = controller.compute_torque(0.0, q, v, wrench)
    s = controller.last.s
    W = TSKFuzzy(PAPER_STEEP).weights(s)
    theta0 = np.array([-7.5, -5.0, -2.5, 0.0, 2.5, 5.0])
    expected = -(W @ theta0 + 1000.0 * s + 10000.0 * 0.0)  # ∫s = 0 at the first step
    np.testing.assert_allclose(tau, expected, rtol=1e-12)


def test_sliding_variable_is_eq16(two_link, two_link_task):
    controller = make_afsmc(two_link, two_link_task)
    q, v, wrench = Q0, np.array([0.1, -0.2]), np.array([3.0, 0.0, 0.0])
    controller.compute_torque(0.0, q, v, wrench)
    sliding = controller.last
    state = sliding.state
    # F = 3 N, F_d = 20 N, Ḟ = k̂ ẋ1; x2_d(0) = 0, ẋ2_d(0) = 0.5; integrals zero at t = 0.
    s_F = 1e4 * state.xdot[0] + 2.0 * (3.0 - 20.0)
    s_x2 = (state.xdot[1] - 0.5) + 2.0 * (state.x[1] - 0.0)
    task_rate = np.array([s_F / 1e4, s_x2])
    np.testing.assert_allclose(sliding.s, np.linalg.solve(state.J, task_rate), rtol=1e-9)


def test_one_adaptation_step_matches_eq44_by_hand(two_link, two_link_task):
    dt = 1e-3
    gamma = (0.7, 1.3, 2.1)
    controller = make_afsmc(two_link, two_link_task, period=dt, gamma=gamma)
    q, v, wrench = Q0, np.array([0.05, 0.02]), np.array([1.0, 0.0, 0.0])
    controller.compute_torque(0.0, q, v, wrench)
    s1 = controller.last.s.copy()
    W1 = controller.fuzzy.weights(s1)
    theta1, e1 = controller.theta_hat.copy(), controller.e_hat.copy()
    K_P1, K_I1, integral1 = (
        controller.K_P.copy(),
        controller.K_I.copy(),
        controller.s_integral.copy(),
    )
    # State after the first step, by hand from eq. (44):
    theta0 = np.tile([-7.5, -5.0, -2.5, 0.0, 2.5, 5.0], (2, 1))
    np.testing.assert_allclose(theta1, theta0 + dt * gamma[0] * s1[:, None] * W1, rtol=1e-12)
    np.testing.assert_allclose(e1, 0.5 + dt * gamma[1] * np.abs(s1), rtol=1e-12)
    np.testing.assert_allclose(K_P1, 1000.0 + dt * gamma[2] * s1**2, rtol=1e-12)
    np.testing.assert_allclose(K_I1, 10000.0 + dt * gamma[2] * s1 * 0.0, rtol=1e-12)
    np.testing.assert_allclose(integral1, dt * s1, rtol=1e-12)
    # Second step uses the adapted values and ∫s.
    tau2 = controller.compute_torque(dt, q + dt * v, v, wrench)
    s2 = controller.last.s
    W2 = controller.fuzzy.weights(s2)
    expected = -(np.einsum("jr,jr->j", theta1, W2) + K_P1 * s2 + K_I1 * integral1)
    np.testing.assert_allclose(tau2, expected, rtol=1e-12)
    np.testing.assert_allclose(controller.K_I, K_I1 + dt * gamma[2] * s2 * integral1, rtol=1e-12)
    assert np.all(controller.K_P >= K_P1)  # K̇_P = γ s² ≥ 0 (ERRATA 4)


def test_reset_restores_table2(two_link, two_link_task):
    controller = make_afsmc(two_link, two_link_task)
    # compute_torque returns the controller's own buffer (overwritten by the next call).
    first = controller.compute_torque(0.0, Q0, np.zeros(2), np.zeros(3)).copy()
    controller.compute_torque(1e-3, Q0, np.array([0.3, 0.1]), np.array([5.0, 0.0, 0.0]))
    controller.reset()
    np.testing.assert_array_equal(
        controller.compute_torque(0.0, Q0, np.zeros(2), np.zeros(3)), first
    )


def test_theta0_must_match_the_rule_count(two_link, two_link_task):
    with pytest.raises(ConfigError, match=r"controller.theta0: has shape \[2, 3\]: give 6 values"):
        make_afsmc(two_link, two_link_task, theta0=(1.0, 2.0, 3.0))


def test_nominal_case_converges(nominal_run):
    """Fig. 4/5: F within 1 % of 20 N at 10 s, x2 within 1 mm after 3 s, smooth finite torques."""
    metrics, arrays = nominal_run.metrics, nominal_run.arrays
    assert nominal_run.status == "completed"
    assert arrays["t"][-1] == pytest.approx(10.0)
    assert abs(arrays["F"][-1, 0] - 20.0) < 0.2
    assert metrics["position_max_abs_error_after_3s_m"]["z"] < 1e-3
    assert np.all(np.isfinite(arrays["tau"]))
    # Chattering-free: after the initial kick the torque varies by a few N·m per second.
    assert max(metrics["torque_total_variation_after_0.1s_Nm_per_s"]) < 10.0
    assert metrics["contact_loss_time_s"] is None
    # The sliding variable converges to zero (Theorem 1).
    assert np.max(np.abs(arrays["s"][-100:])) < 1e-3 * np.max(np.abs(arrays["s"]))


def test_adapted_k_p_never_decreases(nominal_run):
    K_P = nominal_run.arrays["ctrl_K_P"]
    assert np.all(np.diff(K_P, axis=0) >= 0.0)


def test_opposite_sign_diverges_and_the_guard_reports_it(tmp_path):
    result = run_nominal(["controller.sign=-1", "simulation.duration=1.0"], tmp_path)
    assert result.status == "diverged"
    assert "simulation diverged at t =" in result.message
    assert result.arrays["t"][-1] < 0.1  # ERRATA: within tens of milliseconds
    assert (tmp_path / "log.npz").is_file()  # the log so far is kept
    assert (tmp_path / "metrics.json").is_file()
