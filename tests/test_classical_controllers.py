"""The classical baselines: hybrid force/position (Raibert–Craig) and Cartesian impedance."""

from __future__ import annotations

import numpy as np
from conftest import closed_form_dynamics

from afsmc_pin.controllers import HybridPID, Impedance, force_selection, gain_matrix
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
        q, v = (
            np.array([-0.9, 1.4, 0.6]),
            np.array([0.1, -0.2, 0.3]),
        )  # q_d(0) + (0.23, −0.13, −0.13)
        controller.compute_torque(0.0, q, v, WRENCH)
        posture = controller.last.posture_torque
        state = RobotState(controller.robot, controller.task, q, v)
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


def task_space_reference(controller, t, q, v, wrench, integral):
    """τ = Jᵀ F_task + τ_model + N τ_0 of the hybrid or impedance law, in NumPy."""
    params = controller.params
    state = RobotState(controller.robot, controller.task, q, v)
    J, M = state.J, (np.triu(state.M) + np.triu(state.M, 1).T)
    force_ref, position_ref, posture_ref = controller.references.samples(
        controller.references.row(t)
    )
    K_hat = np.array(controller.feedback.K_hat)
    d = K_hat / np.linalg.norm(K_hat, axis=1, keepdims=True)  # d̂ in task coordinates
    S_force = d.T @ np.linalg.solve(d @ d.T, d)
    S_position = np.eye(S_force.shape[0]) - S_force
    force_error = controller.feedback.force_direction_world @ wrench - force_ref.value
    x_error, x_error_rate = state.x - position_ref.value, state.xdot - position_ref.rate
    if isinstance(controller, HybridPID):
        force_command = force_ref.value - params.force_kp * force_error - params.force_ki * integral
        F_task = d.T @ force_command - params.force_damping * S_force @ state.xdot
        F_task += S_position @ (
            -gain_matrix(params.position_stiffness, len(x_error), "K_P") @ x_error
            - gain_matrix(params.position_damping, len(x_error), "K_D") @ x_error_rate
        )  # ∫S_x x̃ = 0 at the first step
        model_torque = state.G
    else:
        K = gain_matrix(params.stiffness, len(x_error), "K")
        F_task = -K @ x_error - gain_matrix(params.damping, len(x_error), "D") @ x_error_rate
        F_task += d.T @ (force_ref.value - params.force_ki * integral)
        model_torque = state.G + state.C @ v
        if params.inertia_feedforward:  # M̂ J⁺ (ẍ_d − J̇q̇)
            model_torque += M @ np.linalg.pinv(J) @ (position_ref.acceleration - state.Jdot_v)
    tau_0 = np.asarray(params.posture_stiffness) * (posture_ref.value - q) + np.asarray(
        params.posture_damping
    ) * (posture_ref.rate - v)
    if params.null_space == "dynamic":  # J̄ = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ (Khatib)
        M_inv_JT = np.linalg.solve(M, J.T)
        J_bar = M_inv_JT @ np.linalg.inv(J @ M_inv_JT)
    else:
        J_bar = np.linalg.pinv(J)
    posture = tau_0 - J.T @ (J_bar.T @ tau_0)  # N τ_0, N = I − Jᵀ J̄ᵀ
    return J.T @ F_task + model_torque + posture, force_error


def test_compiled_step_is_the_numpy_law_on_a_redundant_arm():
    """The one kernel's τ and ∫F̃ against the laws written in NumPy, every null space."""
    q, v, wrench, t = np.array([-0.9, 1.4, 0.6]), np.array([0.1, -0.2, 0.3]), WRENCH, 0.4
    for law in ("hybrid_pid", "impedance"):
        for null_space in ("dynamic", "kinematic"):
            controller = build(
                f"controller={{type: {law}, null_space: {null_space}}}", path=PLANAR3
            )
            controller.force_error_integral[:] = 0.3
            expected, force_error = task_space_reference(controller, t, q, v, wrench, 0.3)
            tau = controller.compute_torque(t, q, v, wrench)
            np.testing.assert_allclose(tau, expected, rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(controller.force_error_integral, 0.3 + force_error * 1e-3)
            assert np.linalg.norm(controller.last.posture_torque) > 0.1  # N τ_0 is exercised


def test_hybrid_position_integral_is_derived_from_the_stiffness_and_the_paper_has_none():
    """K_I = K_P ω_i, ω_i = min(ω_b, c μ_min / 6): μ_min the slowest free mode of K on Λ̂.

    The derived K_P = ω_p² S_x Λ̂ S_x puts every free mode at ω_p (ω_i = ω_b); per-axis gains
    on the 3-link arm's coupled free directions put μ_min lower and ω_i with it.
    """
    import scipy.linalg

    from afsmc_pin.controllers.gains.model_gains import start_model

    derived = build("controller.type=hybrid_pid", path=PLANAR3)
    bandwidth = derived.params.bandwidth
    np.testing.assert_allclose(derived.position_ki, derived.position_stiffness * bandwidth)
    start = start_model(derived.context)
    d = start.direction_task
    values, vectors = np.linalg.eigh(np.eye(len(d)) - np.outer(d, d))
    B = vectors[:, values > 0.5]
    omega_p = 3.0 * bandwidth  # per-axis gains on the task-axis inertia 1/(J M̂⁻¹ Jᵀ)_ii
    K, D = start.task_axis_inertia * omega_p**2, 2.0 * start.task_axis_inertia * omega_p
    given = (
        f"controller.position_stiffness={K.tolist()}",
        f"controller.position_damping={D.tolist()}",
    )
    per_axis = build("controller.type=hybrid_pid", *given, path=PLANAR3)
    mu = scipy.linalg.eigh(B.T @ np.diag(K) @ B, B.T @ start.Lambda @ B, eigvals_only=True)
    free = np.abs(B).sum(axis=1) > 0
    c = float(np.min(D[free] / K[free]))
    rate = min(bandwidth, c * mu[0] / 6.0)
    assert rate < bandwidth  # the 3-link arm's free directions are coupled
    np.testing.assert_allclose(per_axis.position_ki, np.diag(K * rate), rtol=1e-9)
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


PANDA_CYLINDER = PROJECT_ROOT / "configs" / "arms" / "panda_cylinder_circle.yaml"


def test_impedance_feed_forward_gives_the_task_the_references_acceleration():
    """τ_on − τ_off = M̂ J⁺ ẍ_d, and J M̂⁻¹ of it is ẍ_d: the spring no longer pays for it."""
    on = build("controller.type=impedance", path=PANDA_CYLINDER)
    off = build("controller.type=impedance", "controller.inertia_feedforward=false",
                path=PANDA_CYLINDER)  # fmt: skip
    q, v, t = on.context.initial_q, np.zeros(7), 2.2  # on the circle, ẍ_d ≠ 0
    extra = on.compute_torque(t, q, v, np.zeros(3)) - off.compute_torque(t, q, v, np.zeros(3))
    state = RobotState(on.robot, on.task, q, v)
    x_d_acceleration = on.references.references.position.sample(t).acceleration
    assert np.linalg.norm(x_d_acceleration[:3]) > 0.05
    np.testing.assert_allclose(
        state.J @ np.linalg.solve(state.M, extra), x_d_acceleration, rtol=1e-6, atol=1e-9
    )


def test_derived_impedance_holds_the_panda_on_its_cylinder():
    """Without the feed-forward the circle's x̃ ≈ K⁻¹Λ̂ẍ_d: 6.9 mm and 0.67 N off in 2-4 s."""
    config, base_dir = load_config(
        PANDA_CYLINDER, ["controller.type=impedance", "simulation.duration=4.0"]
    )
    result = run_experiment(config, base_dir, plots=False)
    arrays = result.arrays
    late = arrays["t"] >= 2.0
    force_error = np.abs(arrays["F"][late, 0] - arrays["F_d"][late, 0])
    path_error = np.linalg.norm((arrays["x"] - arrays["x_d"])[late, :3], axis=1)
    assert result.meta["status"] == "completed"
    assert force_error.max() < 0.5
    assert path_error.max() < 5e-3


def test_a_diagonal_gain_matrix_is_the_per_axis_gain():
    """Per-axis gains are the diagonal of the (m, m) gain: the same torque to the last bit."""
    q, v, t = np.array([-0.9, 1.4, 0.6]), np.array([0.1, -0.2, 0.3]), 0.4
    vector = ("controller.position_stiffness=[800, 900]", "controller.position_damping=[40, 50]")
    matrix = (
        "controller.position_stiffness=[[800, 0], [0, 900]]",
        "controller.position_damping=[[40, 0], [0, 50]]",
    )
    torques = []
    for gains in (vector, matrix):
        controller = build("controller.type=hybrid_pid", *gains, path=PLANAR3)
        torques.append(controller.compute_torque(t, q, v, WRENCH).copy())
        np.testing.assert_array_equal(controller.position_stiffness, np.diag([800.0, 900.0]))
    np.testing.assert_array_equal(torques[0], torques[1])
