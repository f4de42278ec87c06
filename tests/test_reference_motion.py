"""Reference joint motion q̇_r, q̈_r (eqs. 14-20): q̈_r is the time derivative of q̇_r."""

from __future__ import annotations

import numpy as np

from afsmc_pin.controllers import IdealSMC
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment

PLANAR3 = PROJECT_ROOT / "configs" / "arms" / "planar3_wall.yaml"
WALL_X, STIFFNESS = 0.6, 1.0e4


def redundant_ideal() -> IdealSMC:
    """The ideal law on the planar 3-link arm (n = 3 > m = 2: J⁻ ≠ 0)."""
    # The file's own controller section is replaced (it is tuned for AFSMC).
    overrides = ["controller={type: ideal, period: 1.0e-3}", "simulation.step=1.0e-3"]
    config, base_dir = load_config(PLANAR3, overrides)
    controller = build_experiment(config, base_dir).controller
    assert isinstance(controller, IdealSMC)
    return controller


def wall_wrench(controller: IdealSMC, q: np.ndarray) -> np.ndarray:
    """The linear spring's force on the wall at q (so that Ḟ = k ẋ1 holds exactly) [N]."""
    x = controller.robot.frame_position(q, controller.task.frame_id)
    return np.array([STIFFNESS * (x[0] - WALL_X), 0.0, 0.0])


def qdot_r_at(controller: IdealSMC, t: float, q: np.ndarray, v: np.ndarray, integrals):
    """The step's sliding variable and reference motion (q̇_r, q̈_r) at (t, q, q̇).

    The surfaces' integrals are set to ``integrals`` first; copies, as the next step
    overwrites the controller's buffers.
    """
    for surface, integral in zip(
        (controller.force_surface, controller.position_surface, controller.posture_surface),
        integrals,
        strict=True,
    ):
        surface.error_integral[:] = integral  # a view of the controller's integrals
    controller.inputs.reset()  # probed at any t, back and forth: the calls' clock restarts
    controller.compute_torque(t, q, v, wall_wrench(controller, q))
    sliding, motion = controller.last, controller.motion
    assert sliding is not None and motion is not None
    return sliding, type(motion)(*(np.copy(part) for part in motion))


def test_qddot_r_is_the_time_derivative_of_qdot_r_on_a_redundant_arm():
    controller = redundant_ideal()
    t, h = 0.3, 1e-6
    q = np.array([-0.85, 1.35, 0.7])
    v = np.array([0.4, -0.7, 0.5])
    integrals = ([0.3], [0.002, -0.01], [0.01, -0.02, 0.015])
    sliding, motion = qdot_r_at(controller, t, q, v, integrals)
    integrands = (sliding.force_error, sliding.position_integrand, sliding.posture_integrand)
    integrands = tuple(np.copy(rate) for rate in integrands)  # the next step overwrites them
    # The integrands are what acts (K⁻x̃, J⁻q̃), not the whole errors.
    assert not np.allclose(integrands[1], sliding.position_error)
    assert not np.allclose(integrands[2], sliding.posture_error)
    # Along the motion, q moves with v and each integral state with its integrand.
    rates = []
    for sign in (1.0, -1.0):
        shifted = [np.add(i, sign * h * e) for i, e in zip(integrals, integrands, strict=True)]
        rates.append(qdot_r_at(controller, t + sign * h, q + sign * h * v, v, shifted)[1].qdot_r)
    finite_difference = (rates[0] - rates[1]) / (2 * h)
    np.testing.assert_allclose(motion.qddot_r, finite_difference, rtol=1e-5, atol=1e-6)
    # The J-rate terms are not small here: dropping d(J+)/dt fails the check by ~0.14 rad/s².
    assert np.linalg.norm(motion.J_plus_rate) > 0.1
    assert np.linalg.norm(motion.J_minus_rate) > 0.1


def test_pseudo_inverse_rate_matches_finite_differences():
    controller = redundant_ideal()
    q, v, h = np.array([-0.85, 1.35, 0.7]), np.array([0.4, -0.7, 0.5]), 1e-6
    integrals = ([0.0], [0.0, 0.0], [0.0, 0.0, 0.0])
    _, motion = qdot_r_at(controller, 0.0, q, v, integrals)
    J_plus = [
        qdot_r_at(controller, sign * h, q + sign * h * v, v, integrals)[
            0
        ].decomposition.J_plus.copy()
        for sign in (1.0, -1.0)
    ]
    np.testing.assert_allclose(motion.J_plus_rate, (J_plus[0] - J_plus[1]) / (2 * h), atol=1e-6)
