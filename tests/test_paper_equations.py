"""Independent NumPy references of the paper's equations against the controllers' one kernel.

Each reference is written from the paper (``/work/shared/paper``) and its errata with NumPy
and Pinocchio only: the task Jacobian by finite differences of the forward kinematics,
pseudo-inverses by ``np.linalg.pinv``, the fuzzy memberships of eq. (56) by their formula.
None of them calls a kernel of the package; each is compared with what
``compute_torque`` (the controller's one compiled step) leaves in its buffers.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from afsmc_pin.controllers import AFSMC, SMC, IdealSMC
from afsmc_pin.controllers.gains.model_gains import start_model
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment

PLANAR3 = PROJECT_ROOT / "configs" / "arms" / "planar3_wall.yaml"
#: A pose of the planar 3-link arm far from singular (J⁺ undamped) and its rates.
Q3, V3 = np.array([-0.85, 1.35, 0.7]), np.array([0.4, -0.7, 0.5])
WRENCH = np.array([8.0, 0.0, 0.0])


def build(path, *overrides):
    return build_experiment(*load_config(path, list(overrides))).controller


def task_coordinates(controller, q):
    """x(q) of the controller's model, from Pinocchio's forward kinematics."""
    model = controller.robot.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    placement = data.oMf[controller.task.frame_id]
    return controller.task.coordinates(placement.translation, placement.rotation)


def task_jacobian(controller, q, h=1e-7):
    """J = ∂x/∂q by central differences (m, n)."""
    columns = []
    for j in range(q.size):
        step = np.zeros(q.size)
        step[j] = h
        columns.append(
            (task_coordinates(controller, q + step) - task_coordinates(controller, q - step))
            / (2 * h)
        )
    return np.array(columns).T


def sliding_reference(controller, t, q, v, force, integrals):
    """Eqs. (13), (16), (17): s = J⁺[K⁺ s_F + K⁻ s_x] + J⁻ s_q, in NumPy.

    s_η = (d/dt + λ)² ∫η̃ = η̃̇ + 2λη̃ + λ² I_η (eq. 13), Ḟ = K̂ ẋ (eq. 8), J⁺ = pinv(J),
    J⁻ = I − J⁺J, K⁺ = pinv(K̂), K⁻ = I − K⁺K̂ (eq. 6).
    """
    lam = controller.params.lam
    force_ref, position_ref, posture_ref = controller.references.samples(
        controller.references.row(t)
    )
    J = task_jacobian(controller, q)
    K_hat = np.array(controller.feedback.K_hat)
    x, xdot = task_coordinates(controller, q), J @ v
    I_F, I_x, I_q = integrals
    s_F = (K_hat @ xdot - force_ref.rate) + 2 * lam * (force - force_ref.value) + lam**2 * I_F
    s_x = (xdot - position_ref.rate) + 2 * lam * (x - position_ref.value) + lam**2 * I_x
    s_q = (v - posture_ref.rate) + 2 * lam * (q - posture_ref.value) + lam**2 * I_q
    J_plus = np.linalg.pinv(J)
    K_plus = np.linalg.pinv(K_hat)
    J_minus = np.eye(q.size) - J_plus @ J
    K_minus = np.eye(x.size) - K_plus @ K_hat
    return J_plus @ (K_plus @ s_F + K_minus @ s_x) + J_minus @ s_q


def dynamics(controller, q, v):
    """M, C, G of the controller's model at (q, q̇), from Pinocchio."""
    model = controller.robot.model
    data = model.createData()
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    C = pin.computeCoriolisMatrix(model, data, q, v)
    G = pin.computeGeneralizedGravity(model, data, q)
    return M, C, G


@pytest.mark.parametrize("coordinates", ["joints", "inertia"])
@pytest.mark.parametrize("controller_type", ["ideal", "smc1", "smc2"])
def test_eq16_s_and_eqs_14_22_25_torque_match_numpy_on_a_redundant_arm(
    controller_type, coordinates
):
    """s of eq. (16); q̇_r = q̇ − s (eq. 14); τ = J_linᵀF̄ + M q̈_r + C q̇_r + G − T u(Tᵀs).

    u(σ) = K_D σ + K_p φ(σ) per coordinate of σ = Tᵀ s (eqs. 22, 25): T = I per joint, the
    inertia coordinates of M̂(q0) where the law derives K_D (``law_coordinates``).
    """
    section = f"controller={{type: {controller_type}, period: 1.0e-3, coordinates: {coordinates}"
    section += ", K_p: 5.0}" if controller_type != "ideal" else "}"
    controller = build(PLANAR3, section)
    assert isinstance(controller, IdealSMC)
    t = 0.3
    integrals = controller.integrals
    integrals[:] = 0.01 * np.arange(1, integrals.size + 1)
    l, m = controller.dims.l, controller.dims.m
    parts = (integrals[:l].copy(), integrals[l : l + m].copy(), integrals[l + m :].copy())
    tau = controller.compute_torque(t, Q3, V3, WRENCH).copy()
    force = controller.feedback.force_direction_world @ WRENCH  # F = d̂ · F̄
    s = sliding_reference(controller, t, Q3, V3, force, parts)
    np.testing.assert_allclose(controller.last.s, s, rtol=1e-6, atol=1e-7)
    assert (
        np.linalg.norm(
            np.eye(3)
            - np.linalg.pinv(task_jacobian(controller, Q3)) @ task_jacobian(controller, Q3)
        )
        > 0.5
    )  # J⁻ ≠ 0: the null-space term is exercised
    motion = controller.motion
    np.testing.assert_allclose(motion.qdot_r, V3 - s, rtol=1e-6, atol=1e-7)  # eq. (14)
    M, C, G = dynamics(controller, Q3, V3)
    model = controller.robot.model
    data = model.createData()
    pin.computeJointJacobians(model, data, Q3)
    pin.updateFramePlacements(model, data)
    J_world = pin.getFrameJacobian(
        model, data, controller.task.frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    expected = J_world[:3].T @ WRENCH + M @ motion.qddot_r + C @ motion.qdot_r + G  # eq. (20)
    T = controller.T
    if coordinates == "joints":
        np.testing.assert_array_equal(T, np.eye(3))
    else:  # T diag(m_j) Tᵀ = M̂(q0)
        start = start_model(controller.context)
        np.testing.assert_allclose(T @ np.diag(start.joint_inertia) @ T.T, start.M, rtol=1e-9)
    sigma = T.T @ s
    u = controller.K_D * sigma  # eq. (22)
    if isinstance(controller, SMC):  # eq. (25)
        width = controller.params.width
        phi = {"sign": np.sign(sigma), "tanh": np.tanh(sigma / width)}[controller.params.switching]
        u += controller.K_p * phi
    expected -= T @ u
    np.testing.assert_allclose(tau, expected, rtol=1e-6, atol=1e-5)


def paper_memberships(s):
    """μ of eq. (56) (NB, NM, NS, PS, PM, PB), the sigmoids read with slope 50 (ERRATA 2)."""
    s = np.asarray(s, dtype=float)[:, None]
    gaussians = np.exp(-((s - np.array([-0.12, -0.04, 0.04, 0.12])) ** 2) / 0.0008)
    negative_big = 1.0 / (1.0 + np.exp(50.0 * (s + 0.2)))
    positive_big = 1.0 / (1.0 + np.exp(-50.0 * (s - 0.2)))
    return np.hstack([negative_big, gaussians, positive_big])


def test_eqs_31_42_44_afsmc_torque_and_adaptation_match_numpy_on_the_paper_arm():
    """Table 2's AFSMC: τ_j = −(θ̂_jᵀW_j + K_Pj s_j + K_Ij ∫s_j) and eq. (44), Euler at Δt."""
    controller = build(None, "simulation.step=1.0e-3", "controller.period=1.0e-3")
    assert isinstance(controller, AFSMC) and controller.params.coordinates == "joints"
    dt = controller.period
    gamma1, gamma2, gamma3 = controller.params.gamma
    theta = np.tile(np.array(controller.params.theta0, dtype=float), (2, 1))
    e_hat = np.full(2, controller.params.e_hat0)
    K_P = np.full(2, float(controller.params.K_P0))
    K_I = np.full(2, float(controller.params.K_I0))
    integral = np.zeros(2)
    rng = np.random.default_rng(7)
    q, v = np.array([-0.75, 1.5]), np.array([0.02, -0.03])
    for k in range(40):
        wrench = np.array([18.0 + rng.normal(), 0.0, 0.0])
        q_k = q + 1e-3 * rng.normal(size=2)
        tau = controller.compute_torque(k * dt, q_k, v, wrench)
        s = controller.last.s.copy()
        mu = paper_memberships(s)
        W = mu / mu.sum(axis=1, keepdims=True)  # eq. (31)
        expected = -(np.sum(theta * W, axis=1) + K_P * s + K_I * integral)  # eqs. (42)-(43)
        np.testing.assert_allclose(tau, expected, rtol=1e-10, atol=1e-9)
        # Eq. (44) over one period, after the torque; then ∫s += s Δt.
        theta = theta + dt * gamma1 * s[:, None] * W
        e_hat = e_hat + dt * gamma2 * np.abs(s)
        K_P, K_I = K_P + dt * gamma3 * s * s, K_I + dt * gamma3 * s * integral
        integral = integral + dt * s
        np.testing.assert_allclose(controller.theta_hat, theta, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(controller.e_hat, e_hat, rtol=1e-12)
        np.testing.assert_allclose(controller.K_P, K_P, rtol=1e-12)
        np.testing.assert_allclose(controller.K_I, K_I, rtol=1e-12)
        np.testing.assert_allclose(controller.s_integral, integral, rtol=1e-12, atol=1e-15)
    assert np.abs(theta - np.array(controller.params.theta0)).max() > 1e-3  # θ̂ has moved
