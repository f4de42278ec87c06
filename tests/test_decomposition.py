"""Projector identities of eqs. (5)-(6) on random redundant cases."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.controllers import damped_pseudo_inverse, decompose

RNG = np.random.default_rng(3)
CASES = [
    (RNG.normal(size=(m, n)), RNG.normal(size=(1, m)))
    for n, m in [(2, 2), (3, 2), (7, 3), (6, 3), (9, 3), (4, 1)]
    for _ in range(3)
]


@pytest.mark.parametrize(("J", "K"), CASES)
def test_projector_identities(J, K):
    n, m = J.shape[1], J.shape[0]
    d = decompose(J, K, singular_threshold=1e-6)
    np.testing.assert_allclose(J @ d.J_plus, np.eye(m), atol=1e-9)
    np.testing.assert_allclose(J @ d.J_minus, np.zeros((m, n)), atol=1e-9)
    np.testing.assert_allclose(d.J_minus @ d.J_minus, d.J_minus, atol=1e-9)
    np.testing.assert_allclose(d.J_minus, d.J_minus.T, atol=1e-9)
    np.testing.assert_allclose(K @ d.K_plus, np.eye(1), atol=1e-9)
    np.testing.assert_allclose(K @ d.K_minus, np.zeros((1, m)), atol=1e-9)
    # Eq. (5): I = J+ J + J- and I = K+ K + K-.
    np.testing.assert_allclose(d.J_plus @ J + d.J_minus, np.eye(n), atol=1e-12)
    np.testing.assert_allclose(d.K_plus @ K + d.K_minus, np.eye(m), atol=1e-12)


def test_square_jacobian_has_no_null_space_and_paper_k_plus():
    J = np.array([[0.3, -0.2], [0.5, 0.4]])
    K = np.array([[1e4, 0.0]])
    d = decompose(J, K)
    np.testing.assert_allclose(d.J_plus, np.linalg.inv(J), atol=1e-12)
    np.testing.assert_allclose(d.J_minus, 0.0, atol=1e-12)
    # ERRATA 3: K+ = [1/k, 0]^T, K- = [0 0; 0 1].
    np.testing.assert_allclose(d.K_plus, [[1e-4], [0.0]], atol=1e-15)
    np.testing.assert_allclose(d.K_minus, [[0.0, 0.0], [0.0, 1.0]], atol=1e-12)


def test_damping_bounds_the_pseudo_inverse_at_a_singularity():
    J = np.array([[1.0, 1.0], [1e-9, 0.0]])  # rank-deficient to 1e-9
    J_plus = damped_pseudo_inverse(J, singular_threshold=1e-3, max_damping=1e-2)
    assert np.all(np.isfinite(J_plus))
    assert np.linalg.norm(J_plus) < 1e3


def test_the_damping_of_j_plus_is_smooth_through_the_threshold():
    """Through σ_min = ε, J⁺ changes in proportion to J (no jump, no kink), and is bounded."""
    threshold, damping = 0.05, 0.05
    sigmas = np.linspace(0.08, 0.0, 801)

    def j_plus(sigma):
        return damped_pseudo_inverse(np.diag([1.0, sigma]), threshold, damping)[1, 1]

    values = np.array([j_plus(sigma) for sigma in sigmas])
    steps = np.diff(values)  # per 1e-4 of σ
    crossing = int(np.argmin(np.abs(sigmas - threshold)))
    # The slope of J⁺(σ) is continuous at ε (C¹): neighbouring steps differ by < 2 %.
    assert np.abs(np.diff(steps[crossing - 3 : crossing + 3])).max() < 0.02 * steps[crossing]
    # Bounded through σ = 0 (measured 21.3 = 1.07/ε), where the undamped 1/σ is infinite.
    assert values.max() < 1.1 / threshold and values[-1] == 0.0
    assert j_plus(0.1) == pytest.approx(10.0, rel=1e-12)  # exact away from singularities


def test_a_run_at_a_wrist_singularity_has_smooth_torques_and_keeps_contact():
    """TALOS arm at q = [0.17, 0, -1.57, 0, 0, 0] (σ_min(J) = 1e-16), 10 N on a wall, 5 cm line.

    With J⁺ damped smoothly the torques change by less than 1 % of their peak per control
    step, stay below the effort limits and the tool keeps the wall (the force itself is
    slow along the nearly singular pressing direction: docs: "Singularities", user/your_own_arm.md).
    """
    from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
    from afsmc_pin.experiments.runs.build import build_experiment
    from afsmc_pin.experiments.runs.run import simulate_experiment

    path = PROJECT_ROOT / "tests" / "data" / "talos_singular_wall.yaml"
    experiment = build_experiment(*load_config(path, ["simulation.duration=2.0"]))
    result = simulate_experiment(experiment)
    assert result.status == "completed", result.message
    tau = result.arrays["tau"]
    steps = np.abs(np.diff(tau, axis=0)).max(axis=0)
    assert np.all(steps < 0.01 * np.abs(tau).max(axis=0) + 1e-6), steps
    assert result.metrics["torque_saturated_fraction"] == 0.0
    assert result.arrays["F"][-1, 0] > 5.0
