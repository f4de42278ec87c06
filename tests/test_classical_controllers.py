"""The classical baselines: hybrid force/position (Raibert–Craig) and Cartesian impedance."""

from __future__ import annotations

import numpy as np
from conftest import closed_form_dynamics

from afsmc_pin.controllers import HybridPID, Impedance, force_selection
from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.robot import RobotState

COARSE = ("simulation.step=1.0e-3", "controller.period=1.0e-3")
PLANAR3 = PROJECT_ROOT / "configs" / "arms" / "planar3_wall.yaml"
Q, V, WRENCH = np.array([-0.75, 1.5]), np.array([0.2, -0.3]), np.array([8.0, 0.0, 0.0])


def build(*overrides: str, path=None):
    config, base_dir = load_config(path, [*COARSE, *overrides])
    return build_experiment(config, base_dir).controller


def test_selection_matrices_are_complementary_projectors():
    K_hat = 1e4 * np.array([[0.6, 0.8]])
    selection = force_selection(K_hat)
    S_F, S_x = selection.S_force, selection.S_position
    np.testing.assert_allclose(S_F @ S_F, S_F, atol=1e-12)
    np.testing.assert_allclose(S_F + S_x, np.eye(2), atol=1e-12)
    np.testing.assert_allclose(S_F @ selection.directions.T, selection.directions.T, atol=1e-12)
    np.testing.assert_allclose(S_x @ selection.directions.T, 0.0, atol=1e-12)


def test_hybrid_torque_is_the_selection_law_through_J_transpose_plus_gravity():
    controller = build("controller.type=hybrid_pid")
    assert isinstance(controller, HybridPID)
    t = 0.5
    tau = controller.compute_torque(t, Q, V, WRENCH)
    state = controller.last.feedback.state
    x, xdot = state.x, state.xdot
    # Nominal references: F_d = 20 N, x2_d = 0.5 (1 − e^−t); ∫F̃ = 0 at the first step.
    x2_d, x2_d_rate = 0.5 * (1 - np.exp(-t)), 0.5 * np.exp(-t)
    force_error = 8.0 - 20.0
    F_task = np.array(
        [
            20.0 - 5.0 * force_error - 600.0 * xdot[0],  # PI on force + active damping along x1
            -2000.0 * (x[1] - x2_d) - 300.0 * (xdot[1] - x2_d_rate),  # PD on x2
        ]
    )
    G = closed_form_dynamics(Q, V)[2]
    np.testing.assert_allclose(tau, state.J.T @ F_task + G, rtol=1e-9)


def test_impedance_torque_has_force_feed_forward_and_coriolis_compensation():
    controller = build("controller.type=impedance")
    assert isinstance(controller, Impedance)
    t = 0.5
    tau = controller.compute_torque(t, Q, V, WRENCH)
    state = controller.last.feedback.state
    x_d = np.array([0.61, 0.5 * (1 - np.exp(-t))])
    x_d_rate = np.array([0.0, 0.5 * np.exp(-t)])
    F_task = -3000.0 * (state.x - x_d) - 800.0 * (state.xdot - x_d_rate) + np.array([20.0, 0.0])
    _, C, G = closed_form_dynamics(Q, V)
    np.testing.assert_allclose(tau, state.J.T @ F_task + G + C @ V, rtol=1e-9)


def test_posture_torque_of_a_redundant_arm_does_not_accelerate_the_task():
    for null_space in ("dynamic", "kinematic"):
        # (replacing the file's AFSMC section).
        controller = build(
            f"controller={{type: impedance, null_space: {null_space}}}", path=PLANAR3
        )
        q, v = np.array([-0.9, 1.4, 0.6]), np.array([0.1, -0.2, 0.3])
        state = RobotState(controller.robot, controller.task, q, v)
        posture = controller.posture_torque(
            state,
            controller.context.references.posture.sample(0.0)._replace(
                value=q + np.array([0.2, -0.1, 0.3])
            ),
        )
        assert np.linalg.norm(posture) > 1.0
        if null_space == "dynamic":
            # Dynamically consistent: J M⁻¹ N τ_0 = 0, no task acceleration.
            np.testing.assert_allclose(state.J @ np.linalg.solve(state.M, posture), 0, atol=1e-9)
        else:
            # Kinematic: N τ_0 = J⁻ᵀ τ_0 lies in the null space of J⁺ᵀ.
            J_plus = np.linalg.pinv(state.J)
            np.testing.assert_allclose(J_plus.T @ posture, 0, atol=1e-9)


def run_short(*overrides: str, duration: float = 3.0):
    config, base_dir = load_config(None, [*COARSE, f"simulation.duration={duration}", *overrides])
    return run_experiment(config, base_dir, plots=False)


def test_integral_force_loop_removes_the_impedance_springs_share():
    with_loop = run_short("controller.type=impedance", duration=8.0).metrics["force_final_N"]
    without = run_short("controller.type=impedance", "controller.force_ki=0", duration=8.0).metrics[
        "force_final_N"
    ]
    # Without ∫F̃ the spring K (3000 N/m) and the wall k (1e4 N/m) share F_d at rest:
    # F = F_d k / (k + K) = 15.38 N (measured 15.386 N at 8 s). With it, F reaches F_d.
    assert abs(without - 20.0 * 1e4 / 1.3e4) < 0.02
    assert abs(with_loop - 20.0) < 0.02


def test_hybrid_reaches_the_set_point_under_a_wrong_stiffness_estimate():
    result = run_short(
        "controller.type=hybrid_pid",
        "estimates.stiffness_scale=1.5",
        "estimates.robot.link_length_scale=1.1",
        "estimates.robot.mass_scale=0.9",
    )
    assert result.status == "completed"
    assert abs(result.metrics["force_final_N"] - 20.0) < 0.05


def test_compiled_step_is_the_python_methods_on_a_redundant_arm():
    # compute_torque is one kernel; task_force, model_compensation and posture_torque call
    # the same kernels: Jᵀ F_task + τ_model + N τ_0 from them is the step's torque.
    q, v, wrench, t = np.array([-0.9, 1.4, 0.6]), np.array([0.1, -0.2, 0.3]), WRENCH, 0.4
    for law in ("hybrid_pid", "impedance"):
        for null_space in ("dynamic", "kinematic"):
            controller = build(
                f"controller={{type: {law}, null_space: {null_space}}}", path=PLANAR3
            )
            controller.force_error_integral[:] = 0.3
            feedback = controller.feedback.measure(q, v, wrench)
            force_ref, position_ref, posture_ref = controller.references.samples(
                controller.references.row(t)
            )
            force_error = feedback.force - force_ref.value
            state = feedback.state
            expected = (
                state.J.T @ controller.task_force(feedback, force_ref, position_ref, force_error)
                + controller.model_compensation(state)
                + controller.posture_torque(state, posture_ref)
            )
            tau = controller.compute_torque(t, q, v, wrench)
            np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(controller.force_error_integral, 0.3 + force_error * 1e-3)


def test_hybrid_position_integral_is_derived_from_the_stiffness_and_the_paper_has_none():
    """K_I = K_P ω_i, ω_i = min(ω_b, c μ_min / 6): μ_min the slowest free mode of K on Λ̂."""
    import scipy.linalg

    from afsmc_pin.controllers.model_gains import start_model

    derived = build("controller.type=hybrid_pid", path=PLANAR3)
    start = start_model(derived.context)
    d = start.direction_task
    values, vectors = np.linalg.eigh(np.eye(len(d)) - np.outer(d, d))
    B = vectors[:, values > 0.5]
    K, D = np.asarray(derived.position_stiffness), np.asarray(derived.position_damping)
    mu = scipy.linalg.eigh(B.T @ np.diag(K) @ B, B.T @ start.Lambda @ B, eigvals_only=True)
    c = float(np.min((D / K)[np.abs(B).sum(axis=1) > 0]))
    rate = min(derived.params.bandwidth, c * mu[0] / 6.0)
    assert rate < derived.params.bandwidth  # the 3-link arm's free directions are coupled
    np.testing.assert_allclose(derived.position_ki, K * rate, rtol=1e-9)
    assert np.all(build("controller.type=hybrid_pid").position_ki == 0.0)  # the paper's baseline


def test_hybrid_position_integral_acts_on_the_free_directions_only():
    """One step: ∫S_x x̃ += S_x x̃ Δt; the next step's F_task has −S_x K_I ∫S_x x̃ more."""
    q, v, t = np.array([-0.9, 1.4, 0.6]), np.array([0.1, -0.2, 0.3]), 0.4
    with_integral = build("controller.type=hybrid_pid", "controller.position_ki=500", path=PLANAR3)
    without = build("controller.type=hybrid_pid", "controller.position_ki=0", path=PLANAR3)
    for controller in (with_integral, without):
        controller.compute_torque(t, q, v, WRENCH)
    feedback = with_integral.last.feedback
    selection = force_selection(feedback.K_hat)
    _, position_ref, _ = with_integral.references.samples(with_integral.references.row(t))
    error = with_integral.task.error(feedback.x, position_ref.value)
    expected = selection.S_position @ error * 1e-3
    np.testing.assert_allclose(with_integral.position_error_integral, expected, rtol=1e-12)
    tau_with = with_integral.compute_torque(t, q, v, WRENCH).copy()
    tau_without = without.compute_torque(t, q, v, WRENCH).copy()
    J = with_integral.last.feedback.state.J
    np.testing.assert_allclose(
        tau_with - tau_without, J.T @ (-selection.S_position @ (500.0 * expected)), atol=1e-9
    )
    with_integral.reset()
    assert not with_integral.position_error_integral.any()


def test_hybrid_position_integral_holds_the_path_against_joint_friction():
    """Planar 3-link arm, 2 N·m Coulomb friction per joint: a spring alone stops short."""
    friction = ("controller.type=hybrid_pid", "robot.friction.coulomb=2.0", "simulation.duration=4")
    errors = {}
    for label, extra in (("pid", ()), ("pd", ("controller.position_ki=0",))):
        config, base_dir = load_config(PLANAR3, [*COARSE, *friction, *extra])
        metrics = run_experiment(config, base_dir, plots=False).metrics
        errors[label] = metrics["position_max_abs_error_after_3s_m"]["z"]
    assert errors["pid"] < 0.2 * errors["pd"], errors
