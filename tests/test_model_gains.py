"""Gains from the model: every controller derives what a config leaves out, inside the bounds."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.controllers.gains.model_gains import (
    SAMPLED_LOOP_MARGIN,
    generalised_rates,
    inertia_coordinates,
    largest_rate,
    position_integral_rate,
    sliding_mode_rates,
    start_model,
    translational_stiffness,
)
from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.run import simulate_experiment

ARMS = PROJECT_ROOT / "configs" / "arms" / "example_robot_data"
CONTROLLERS = ("afsmc", "smc1", "smc2", "ideal", "hybrid_pid", "impedance")


def build(path, *overrides):
    return build_experiment(*load_config(path, list(overrides)))


@pytest.mark.parametrize("label", CONTROLLERS)
def test_every_controller_derives_its_gains_on_an_arm_without_any(label):
    experiment = build(ARMS / "xarm7.yaml", f"controller.type={label}")
    section = dict(experiment.controller_section)
    section.pop("boundary_layer", None)  # only for tanh/saturation switching
    assert all(value is not None for value in section.values()), section


def test_derived_afsmc_gains_sit_at_the_margin_of_the_sampled_loop_bound():
    """In inertia coordinates the damping is κ M̂(q0): every mode at κ = 0.5/Δt, the margin."""
    experiment = build(ARMS / "xarm7.yaml")
    controller = experiment.controller
    assert controller.params.coordinates == "inertia"
    start = start_model(controller.context)
    rates = generalised_rates(start.M, controller.joint_damping)
    np.testing.assert_allclose(rates * controller.period, SAMPLED_LOOP_MARGIN, rtol=1e-9)
    # The light wrist gets a gain hundreds of times smaller than the shoulder.
    assert controller.K_P.max() / controller.K_P.min() > 100
    inner = SAMPLED_LOOP_MARGIN / controller.period
    np.testing.assert_allclose(controller.K_P, inner * start.joint_inertia, rtol=1e-9)
    np.testing.assert_allclose(controller.K_I, controller.K_P * inner * 0.25, rtol=1e-9)


def test_per_joint_gains_sit_at_the_margin_with_their_fastest_mode_only():
    experiment = build(ARMS / "xarm7.yaml", "controller.coordinates=joints")
    controller = experiment.controller
    start = start_model(controller.context)
    np.testing.assert_array_equal(controller.T, np.eye(7))
    rate = largest_rate(start.M, np.diag(controller.K_P))
    assert rate * controller.period == pytest.approx(SAMPLED_LOOP_MARGIN, rel=1e-9)
    inner = sliding_mode_rates(start, 10.0).inner
    np.testing.assert_allclose(controller.K_P, inner * start.joint_inertia, rtol=1e-9)


def test_inertia_coordinates_diagonalise_the_kinetic_energy():
    """T diag(m_j) Tᵀ = M̂, so sᵀM̂s = Σ m_j σ_j² with σ = Tᵀs; T = I for a diagonal M̂."""
    start = start_model(build(ARMS / "xarm7.yaml").controller.context)
    T = inertia_coordinates(start)
    np.testing.assert_allclose(T @ np.diag(start.joint_inertia) @ T.T, start.M, atol=1e-12)
    diagonal = start._replace(M=np.diag([2.0, 0.5, 0.1]), M_inv=np.diag([0.5, 2.0, 10.0]))
    np.testing.assert_allclose(inertia_coordinates(diagonal), np.eye(3), atol=1e-15)


@pytest.mark.parametrize("coordinates", ["joints", "inertia"])
def test_afsmc_starts_with_the_torque_that_holds_the_arm(coordinates):
    """θ0 = −T⁻¹τ_0 on every rule: −T θ̂ᵀW = Ĝ(q0) + J_linᵀ d̂ F_d(0) whatever s is."""
    experiment = build(ARMS / "xarm7.yaml", f"controller.coordinates={coordinates}")
    controller = experiment.controller
    holding = start_model(controller.context).holding_torque
    W = controller.fuzzy.weights(np.linspace(-0.3, 0.3, 7))
    torque = -controller.T @ controller.fuzzy.output(controller.theta_hat, W)
    np.testing.assert_allclose(torque, holding, rtol=1e-9, atol=1e-9)
    assert np.abs(holding).max() > 5.0  # the shoulder carries the arm


def test_explicit_gains_win_and_the_rest_follow_them():
    experiment = build(ARMS / "xarm7.yaml", "controller.K_P0=50", "controller.lambda=3")
    params = experiment.controller.params
    assert params.K_P0 == 50 and params.lam == 3
    assert params.K_I0 is not None and params.theta0 is not None
    assert params.coordinates == "joints"  # a given K_P0 is per joint, as in the paper


def test_the_paper_config_keeps_table_2():
    section = build(None).controller_section
    assert (section["K_P0"], section["K_I0"], section["lambda"]) == (1000.0, 10000.0, 1.0)
    assert section["theta0"] == [-7.5, -5.0, -2.5, 0.0, 2.5, 5.0]
    assert section["coordinates"] == "joints"


@pytest.mark.parametrize("label", ["afsmc", "smc2", "hybrid_pid"])
def test_derived_gains_hold_the_force_on_a_7_joint_arm(label):
    """xarm7 (n = 7, redundant): no gains given, 2 s: within 5 % of 10 N at the end."""
    experiment = build(
        ARMS / "xarm7.yaml", f"controller.type={label}", "simulation.duration=2.0",
        "references.position=null",
    )  # fmt: skip
    result = simulate_experiment(experiment)
    assert result.status == "completed", result.message
    force = result.arrays["F"][:, 0]
    assert abs(force[-1] - 10.0) < 0.5, force[-1]
    assert result.metrics["torque_saturated_fraction"] == 0.0


def free_basis(start):
    """B: an orthonormal basis of the free directions I − d̂d̂ᵀ at q0, (m, m − 1)."""
    d = start.direction_task
    values, vectors = np.linalg.eigh(np.eye(len(d)) - np.outer(d, d))
    return vectors[:, values > 0.5]


def free_direction_poles(controller, stiffness=None, damping=None, integral=None):
    """Closed-loop poles of the hybrid PID's free directions at q0, the contact holding d̂.

    Λ_f e⃛ + D_f ë + K_f ė + K_I,f e = 0 on the free subspace (B: orthonormal basis of
    I − d̂d̂ᵀ), as a first-order system of (∫e, e, ė); gains (m, m), the controller's if None.
    """
    start = start_model(controller.context)
    B = free_basis(start)

    def free(gain, own):
        return B.T @ np.asarray(own if gain is None else gain) @ B

    L_inv = np.linalg.inv(B.T @ start.Lambda @ B)
    Z, I = np.zeros_like(L_inv), np.eye(len(L_inv))
    K_I = free(integral, controller.position_ki)
    K = free(stiffness, controller.position_stiffness)
    D = free(damping, controller.position_damping)
    A = np.block([[Z, I, Z], [Z, Z, I], [-L_inv @ K_I, -L_inv @ K, -L_inv @ D]])
    return np.linalg.eigvals(A)


TIAGO = PROJECT_ROOT / "configs" / "arms" / "new_user" / "tiago_arm_circle.yaml"
FRICTIONLESS = ("robot.armature=0.0", "robot.friction={coulomb: 0.0, viscous: 0.0}")


@pytest.mark.parametrize("label", ["hybrid_pid", "impedance"])
@pytest.mark.parametrize("path", [TIAGO, ARMS.parent / "panda_table_circle.yaml"])
def test_derived_task_space_gains_put_every_free_mode_at_the_position_bandwidth(path, label):
    """K = ω_p² S_x Λ̂ S_x: every mode of K_f φ = μ Λ_f φ at μ = ω_p² (TIAGo at q0 had
    √μ = 5.2 … 50.6 rad/s with per-axis gains on 1/(J M̂⁻¹ Jᵀ)_ii, against ω_p = 30)."""
    controller = build(path, f"controller.type={label}").controller
    start = start_model(controller.context)
    B = free_basis(start)
    stiffness = controller.position_stiffness if label == "hybrid_pid" else controller.stiffness
    damping = controller.position_damping if label == "hybrid_pid" else controller.damping
    omega_p = 3.0 * controller.params.bandwidth
    inertia = B.T @ start.Lambda @ B
    np.testing.assert_allclose(
        generalised_rates(inertia, B.T @ stiffness @ B), omega_p**2, rtol=1e-9
    )
    np.testing.assert_allclose(
        generalised_rates(inertia, B.T @ damping @ B), 2 * omega_p, rtol=1e-9
    )
    # The joint damping Jᵀ D J stays inside the sampled-loop bound on the lightest wrist.
    D_joint = start.J.T @ damping @ start.J
    assert largest_rate(start.M, D_joint) * controller.period < SAMPLED_LOOP_MARGIN


@pytest.mark.parametrize(
    "path", [ARMS / "panda.yaml", ARMS / "xarm7.yaml", ARMS.parent / "panda_table_circle.yaml"]
)
def test_the_hybrid_pid_position_integral_keeps_the_coupled_free_modes_stable(path):
    """Derived gains: every free mode at ω_p, so ω_i = ω_b, K_I = ω_i K_t ≤ ω_i K (the
    translations' Schur complement) and every pole is stable. Per-axis
    gains on 1/(J M̂⁻¹ Jᵀ)_ii leave the coupled translation-rotation modes of a 7-joint arm far
    below ω_p² (Panda: μ_min 39 1/s² against 900): K_I = K_P ω_b made them unstable, K_I =
    K_P ω_i with ω_i = c μ_min / 6 keeps every pole in the left half-plane."""
    controller = build(path, "controller.type=hybrid_pid").controller
    poles = free_direction_poles(controller)
    assert poles.real[np.abs(poles) > 1e-9].max() < 0  # 0: the rotations' ∫ states, unused
    bandwidth = controller.params.bandwidth
    K = controller.position_stiffness
    translational = translational_stiffness(K, np.array([False] * 3 + [True] * 3))
    scale = np.abs(K).max()
    np.testing.assert_allclose(controller.position_ki, bandwidth * translational, atol=1e-9 * scale)
    np.testing.assert_allclose(controller.position_ki[3:], 0.0, atol=1e-9 * scale)
    assert np.linalg.eigvalsh(K - translational).min() > -1e-9 * scale  # K_t ≤ K
    start = start_model(controller.context)
    d = start.direction_task
    selection = np.eye(6) - np.outer(d, d)
    omega_p = 3.0 * bandwidth
    inertia = start.task_axis_inertia
    K, D = np.diag(inertia * omega_p**2), np.diag(2.0 * inertia * omega_p)
    rate = position_integral_rate(start, K, D, selection, bandwidth)
    assert rate < bandwidth / 5
    assert free_direction_poles(controller, K, D, rate * K).real.max() < 0
    assert free_direction_poles(controller, K, D, bandwidth * K).real.max() > 0


def test_the_position_integral_runs_at_the_bandwidth_on_decoupled_axes():
    """Λ diagonal (μ = ω_p² on every axis, c = 2/ω_p): ω_i = ω_p/3 = ω_b."""
    controller = build(ARMS / "xarm7.yaml", "controller.type=hybrid_pid").controller
    start = start_model(controller.context)._replace(Lambda=np.diag([2.0, 3.0, 4.0, 0.1, 0.2, 0.3]))
    omega_p = 30.0
    stiffness = start.Lambda * omega_p**2
    damping = 2.0 * start.Lambda * omega_p
    d = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    rate = position_integral_rate(start, stiffness, damping, np.eye(6) - np.outer(d, d), 10.0)
    assert rate == pytest.approx(10.0)
    assert position_integral_rate(start, stiffness, damping, np.eye(6) - np.outer(d, d), 5.0) == 5.0


@pytest.mark.parametrize("label", ["hybrid_pid", "impedance"])
def test_derived_task_space_gains_hold_tiagos_tool_roll(label):
    """TIAGo without joint friction, the model exact: per-axis gains left a 0.8 Hz roll that
    the circle drove from 0.22 to 0.80 rad between 1.8 and 2.16 s (hybrid_pid; arm_7_joint
    left its range at 2.54 s; impedance reached 9.1 mrad). In the task-space inertia the roll
    stays within 30 mrad (hybrid: no inertia feed-forward, its integral on the path only) and
    5 mrad (impedance)."""
    result = simulate_experiment(
        build(TIAGO, f"controller.type={label}", *FRICTIONLESS, "simulation.duration=2.5")
    )
    assert result.status == "completed", result.message
    error = np.abs(result.arrays["x"] - result.arrays["x_d"])[result.arrays["t"] >= 1.0]
    bound = 3e-2 if label == "hybrid_pid" else 5e-3
    assert error[:, 3:].max() < bound, error[:, 3:].max(axis=0)


def test_the_derived_hybrid_pid_holds_the_panda_wiping_its_circle():
    """With K_I = K_P ω_b the Panda's circle lost contact at 4.37 s (a growing x-ry cycle)."""
    result = simulate_experiment(
        build(ARMS.parent / "panda_table_circle.yaml", "controller.type=hybrid_pid",
              "simulation.duration=6.0")
    )  # fmt: skip
    assert result.status == "completed", result.message
    assert abs(result.arrays["F"][-1, 0] - 10.0) < 0.5


#: The xArm 7 pose the example config had before it was moved (joint 2 at 0.04 rad: the axes
#: of joints 1 and 3 nearly align), with its surface and path.
XARM7_ALIGNED = [
    "initial.q=[0.644043, 0.044134, -0.114073, 0.761906, -0.641414, 0.767571, 1.880985]",
    "environment.surface.point=[0.367981, 0.206726, 0.251436]",
    "environment.surface.normal=[-0.2593, 0.3349, 0.9059]",
    "references.position.direction=[0.5867, -0.6904, 0.4232]",
]


def test_per_joint_gains_leave_a_slow_coupled_mode_where_two_axes_align():
    joints = build(ARMS / "xarm7.yaml", *XARM7_ALIGNED, "controller.coordinates=joints")
    start = start_model(joints.controller.context)
    rates = generalised_rates(start.M, joints.controller.joint_damping)
    assert rates[0] < 2.6 and rates[-1] / rates[0] > 190  # 2.52 1/s against 500 1/s
    inertia = build(ARMS / "xarm7.yaml", *XARM7_ALIGNED).controller
    np.testing.assert_allclose(
        generalised_rates(start.M, inertia.joint_damping), 0.5 / inertia.period, rtol=1e-9
    )


@pytest.mark.parametrize(("coordinates", "completes"), [("joints", False), ("inertia", True)])
def test_afsmc_keeps_the_table_where_two_axes_align(coordinates, completes):
    """Per joint AFSMC leaves the table at 1.55 s; in inertia coordinates it holds 10 N.

    Without the joint friction the xArm's URDF declares: its damping hides the slow coupled
    mode for a while (per joint, 9.82 N at 2.5 s with it).
    """
    experiment = build(
        ARMS / "xarm7.yaml", *XARM7_ALIGNED, f"controller.coordinates={coordinates}",
        "simulation.duration=2.5", "robot.friction={coulomb: 0.0, viscous: 0.0}",
        "controller.friction_compensation=false",
    )  # fmt: skip
    result = simulate_experiment(experiment)
    assert (result.status == "completed") is completes, result.message
    if completes:
        assert abs(result.arrays["F"][-1, 0] - 10.0) < 0.05
