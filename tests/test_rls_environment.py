"""RLS environment estimator: convergence, noise, excitation guard, normal without friction."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.controllers import ESTIMATORS, EnvironmentPrior, RLSEnvironment
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.registry import build_plugin

K_TRUE = 1.0e4
NORMAL = np.array([-1.0, 0.0, 0.0])  # outward normal of the paper's wall
WALL = np.array([0.612, 0.0, 0.0])  # the true wall, 2 mm behind the believed one
PERIOD = 1e-3


def estimator(prior_stiffness: float = 2.0 * K_TRUE, **params) -> RLSEnvironment:
    prior = EnvironmentPrior(prior_stiffness, np.array([0.61, 0.0, 0.0]), NORMAL, PERIOD)
    return build_plugin(ESTIMATORS, {"type": "rls", **params}, "estimates.online", prior=prior)


def press(est: RLSEnvironment, depths, noise=0.0, seed=0, slide=0.0, stiffness=K_TRUE, spikes=()):
    """Feed points at ``depths`` [m] behind the true wall, sliding along z; F = k δ (+ noise).

    ``spikes`` are the sample indices at which the sensor reads 50 N too much.
    """
    rng = np.random.default_rng(seed)
    history = []
    for i, depth in enumerate(depths):
        position = WALL + np.array([depth, 0.0, slide * i * PERIOD])
        force = stiffness * max(depth, 0.0) + noise * rng.standard_normal() + 50.0 * (i in spikes)
        est.update(position, np.array([0.0, 0.0, slide]), -force * NORMAL)
        history.append(est.stiffness)
    return np.array(history)


def test_converges_to_the_true_stiffness_and_surface_on_a_clean_signal():
    est = estimator()
    press(est, np.linspace(0.0, 3e-3, 600), slide=0.05)
    assert est.stiffness == pytest.approx(K_TRUE, rel=1e-6)
    # The force-free offset of the fit puts the surface on the true wall.
    assert (est.surface_point - WALL) @ NORMAL == pytest.approx(0.0, abs=1e-8)


def test_stays_bounded_and_near_the_truth_under_noise():
    est = estimator(force_std=0.5, excitation_force=2.0)
    depths = 1.5e-3 + 1e-3 * np.sin(np.linspace(0.0, 6 * np.pi, 3000))
    history = press(est, depths, noise=0.5, seed=3)
    assert np.all((history >= est.stiffness_min) & (history <= est.stiffness_max))
    assert est.stiffness == pytest.approx(K_TRUE, rel=0.1)


def test_bounds_clip_the_estimate():
    est = estimator(stiffness_max=1.5e4, stiffness_min=1.2e4)
    history = press(est, np.linspace(0.0, 3e-3, 300))
    assert history.max() <= 1.5e4 and est.stiffness == pytest.approx(1.2e4)


def test_no_update_without_excitation():
    est = estimator()
    press(est, np.full(500, 2e-3), noise=0.0)
    assert est.updates == 0 and est.stiffness == 2.0 * K_TRUE
    # Force noise at a constant penetration is not excitation either.
    est = estimator()
    press(est, np.full(500, 2e-3), noise=0.5)
    assert est.updates == 0 and est.stiffness == 2.0 * K_TRUE


def test_tracks_a_stiffness_step():
    est = estimator()
    press(est, np.linspace(0.0, 2e-3, 300))
    before = est.stiffness
    press(est, np.linspace(2e-3, 0.4e-3, 300), stiffness=5.0 * K_TRUE)
    assert before == pytest.approx(1.0e4, rel=1e-6) and est.stiffness == pytest.approx(
        5e4, rel=1e-3
    )


def test_a_force_step_at_a_constant_penetration_is_a_change_the_transient_resolves():
    """A ×5 step: one sample cannot tell k from b; the penetration moving after it can."""
    est = estimator()
    press(est, np.linspace(0.0, 2e-3, 300))
    surface = est.surface_point.copy()
    # The tool is on a 5× stiffer material: the force jumps, the penetration has not moved
    # yet; the first samples fail the test, the third confirms the change.
    history = press(est, np.full(3, 2e-3), stiffness=5.0 * K_TRUE)
    n = est.params.change_samples
    assert est.changes == 1
    np.testing.assert_allclose(history[: n - 1], K_TRUE, rtol=1e-6)  # held out, unconfirmed
    # Then the controller answers the step: samples at new depths give k and b (up to the
    # weight of the prior, which the next samples wash out).
    history = press(est, np.linspace(1.95e-3, 1.8e-3, 4), stiffness=5.0 * K_TRUE)
    errors = np.abs(history / (5.0 * K_TRUE) - 1.0)
    assert errors[1] < 1e-2 and np.all(np.diff(errors[1:]) < 0.0)
    np.testing.assert_allclose(est.surface_point, surface, atol=5e-6)  # [m]: not moved
    assert est.changes == 1


def test_a_moved_surface_is_not_read_as_a_new_stiffness():
    """The wall comes 5 mm closer: the force jumps by 50 N at the same k (issue 23)."""
    est = estimator()
    press(est, np.linspace(0.0, 2e-3, 300))
    assert est.stiffness == pytest.approx(K_TRUE, rel=1e-6)
    moved = np.array([-5e-3, 0.0, 0.0])  # along the outward normal: toward the arm
    history = []
    for depth in [2e-3] * 3 + list(np.linspace(1.98e-3, 1.8e-3, 6)):
        position = WALL + np.array([depth, 0.0, 0.0])  # the tool, in the old wall's terms
        force = K_TRUE * (depth + 5e-3)
        est.update(position, np.zeros(3), -force * NORMAL)
        history.append(est.stiffness)
    assert est.changes == 1
    np.testing.assert_allclose(history[-4:], K_TRUE, rtol=1e-2)
    np.testing.assert_allclose(est.surface_point @ NORMAL, (WALL + moved) @ NORMAL, atol=5e-5)


def test_a_single_outlier_is_not_a_change_and_is_not_learnt():
    est = estimator()
    press(est, np.linspace(0.0, 2e-3, 300))
    updates = est.updates
    history = press(est, np.linspace(2e-3, 2.5e-3, 100), spikes=(50,))
    # 100 samples: the first repeats the last depth (no excitation), one is the spike.
    assert est.changes == 0 and est.updates == updates + 98
    np.testing.assert_allclose(history, K_TRUE, rtol=1e-6)


def test_with_the_stiffness_fixed_a_change_moves_the_surface():
    est = estimator(prior_stiffness=K_TRUE, stiffness=False)
    press(est, np.linspace(0.0, 2e-3, 300))
    np.testing.assert_allclose(est.surface_point, WALL, atol=1e-9)
    # The force rises by 5 N at an unmoved tool: with k known, the wall came 0.5 mm closer.
    for _ in range(6):
        est.update(WALL + [2e-3, 0.0, 0.0], np.zeros(3), -25.0 * NORMAL)
    assert est.changes == 1 and est.stiffness == K_TRUE
    np.testing.assert_allclose(est.surface_point, WALL - [5e-4, 0.0, 0.0], atol=1e-6)


def test_without_change_detection_a_force_step_at_a_constant_penetration_is_not_learnt():
    est = estimator(detect_change=False)
    press(est, np.linspace(0.0, 2e-3, 300))
    updates = est.updates
    press(est, np.full(200, 2e-3), stiffness=5.0 * K_TRUE)
    assert est.changes == 0 and est.updates == updates
    assert est.stiffness == pytest.approx(K_TRUE, rel=1e-6)


def test_normal_estimate_removes_friction():
    tilt = np.radians(10.0)
    normal = np.array([-np.cos(tilt), 0.0, np.sin(tilt)])  # the true outward normal
    tangent = np.array([np.sin(tilt), 0.0, np.cos(tilt)])  # sliding direction
    mu, normal_force, speed = 0.3, 20.0, 0.05
    # Force on the environment: into the material plus friction along the sliding velocity.
    wrench = -normal_force * normal + mu * normal_force * tangent
    raw_error = np.degrees(np.arccos(-wrench @ normal / np.linalg.norm(wrench)))
    est = estimator(normal=True, normal_rate=2.0)
    for i in range(3000):
        est.update(
            np.array([0.61, 0.0, 0.0]) + tangent * speed * i * PERIOD, speed * tangent, wrench
        )
    error = np.degrees(np.arccos(np.clip(est.normal @ normal, -1.0, 1.0)))
    assert raw_error == pytest.approx(np.degrees(np.arctan(mu)), rel=1e-9)  # 16.7°
    assert error < 0.01


def test_normal_turns_at_a_bounded_rate():
    est = estimator(normal=True, normal_rate=1.0, normal_cutoff=1000.0)
    up = np.array([0.0, 0.0, 1.0])  # a force 90° away from the believed normal
    est.update(np.zeros(3), np.zeros(3), -20.0 * up)
    turned = np.degrees(np.arccos(est.normal @ NORMAL))
    assert turned == pytest.approx(np.degrees(1.0 * PERIOD), rel=1e-6)


def test_inconsistent_bounds_are_a_config_error():
    with pytest.raises(ConfigError, match="stiffness_min"):
        estimator(stiffness_min=5e4, stiffness_max=1e4)


def test_normal_is_frozen_while_the_point_presses_in_faster_than_it_slides():
    est = estimator(normal=True, normal_rate=10.0)
    tilted = np.array([-np.cos(0.2), 0.0, np.sin(0.2)])  # a force 11° off the prior normal
    for i in range(200):  # the force rises 0.1 N per step (δ̇ = 10 mm/s), sliding 1 mm/s
        force = 1.0 + 0.1 * i
        est.update(np.array([0.61, 0.0, 1e-6 * i]), np.array([0.0, 0.0, 1e-3]), -force * tilted)
    np.testing.assert_allclose(est.normal, NORMAL, atol=1e-12)
