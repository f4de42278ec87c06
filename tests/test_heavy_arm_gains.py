"""Derived gains on heavy industrial arms (rtb-data's KR210 and IRB140, tests/data/wild).

Two derivations were sized on what the model gives where it does not hold on these arms:
the impedance law's force integral k_iF = ω_b ignored that, where d̂ is not an eigenvector of
Λ̂, the free springs make d̂ move Λ̂_dd (16 m_F on the KR210) below their frequency (the
KR210 left its table at 1.95 s); SMC1's K_p = ½ K_D w scaled with the arm's inertia, not
with any model error, and chattered the force by ±3.56 N (KR210) and ±4.3 N (IRB140)
(``docs/theory/gains_from_the_model.md``).
"""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.controllers.gains.model_gains import (
    CHATTER_TOLERANCE_FRACTION,
    FORCE_INTEGRAL_MARGIN,
    MODEL_ERROR_FRACTION,
    force_integral_limit,
    force_integral_rate,
    inertia_coordinates,
    start_model,
    switching_gain,
)
from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.run import simulate_experiment

WILD = PROJECT_ROOT / "tests" / "data" / "wild"
KR210 = WILD / "kr210_press.yaml"
IRB140 = WILD / "irb140_circle.yaml"
UR10 = PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "ur10.yaml"


def build(path, *overrides):
    return build_experiment(*load_config(path, list(overrides)))


def force_loop(start, K, D, force_ki, k):
    """A of ż = A z, z = (x̃, ẋ̃, ∫F̃): Λ̂ ẍ̃ = −K x̃ − D ẋ̃ − d̂ (F̃ + k_iF ∫F̃), F̃ = k d̂ᵀx̃."""
    Lam_inv, d, m = np.linalg.inv(start.Lambda), start.direction_task, len(start.direction_task)
    A = np.zeros((2 * m + 1, 2 * m + 1))
    A[:m, m : 2 * m] = np.eye(m)
    A[m : 2 * m, :m] = -Lam_inv @ (K + k * np.outer(d, d))
    A[m : 2 * m, m : 2 * m] = -Lam_inv @ D
    A[m : 2 * m, 2 * m] = -Lam_inv @ d * force_ki
    A[2 * m, :m] = k * d
    return A


def slowest_decay(start, K, D, force_ki, stiffnesses):
    """The largest real part of the loop's poles over the contact stiffnesses [1/s]."""
    return max(
        float(np.linalg.eigvals(force_loop(start, K, D, force_ki, k)).real.max())
        for k in stiffnesses
    )


def test_the_force_integral_bound_is_exact_over_every_contact_stiffness():
    """On the KR210 at q0 the loop is stable for every k at 0.97 of the bound and unstable
    for some k at 1.05 of it; today's k_iF = ω_b = 10 is unstable at the configured k̂."""
    controller = build(KR210, "controller.type=impedance").controller
    start = start_model(controller.context)
    K, D = controller.stiffness, controller.damping
    d = start.direction_task
    assert d @ start.Lambda @ d > 10 * start.force_direction_inertia  # d̂ far from Λ̂'s axes
    limit = force_integral_limit(start, K, D)
    stiffnesses = np.geomspace(1e2, 1e8, 200)
    assert slowest_decay(start, K, D, 0.97 * limit, stiffnesses) < 0
    assert slowest_decay(start, K, D, 1.05 * limit, stiffnesses) > 0
    assert slowest_decay(start, K, D, 10.0, [start.stiffness]) > 0  # ω_b: the defect
    assert controller.params.force_ki == pytest.approx(limit / FORCE_INTEGRAL_MARGIN)
    assert controller.params.force_ki < 1.0


def test_the_force_integral_runs_at_the_bandwidth_where_d_is_an_eigenvector_of_lambda():
    """Λ̂ diagonal: the bound is c/m_F = 2 ω_p for every k, and k_iF = min(ω_b, ω_p) = ω_b."""
    controller = build(UR10, "controller.type=impedance").controller
    start = start_model(controller.context)
    d, omega_p = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), 30.0
    start = start._replace(Lambda=np.diag([2.0, 3.0, 4.0, 0.1, 0.2, 0.3]), direction_task=d)
    across = np.eye(6) - np.outer(d, d)
    inertia = across @ start.Lambda @ across
    mass = 1.0 / (d @ np.linalg.inv(start.Lambda) @ d)
    K, D = omega_p**2 * inertia, 2.0 * omega_p * inertia + 2.0 * omega_p * mass * np.outer(d, d)
    assert force_integral_limit(start, K, D) == pytest.approx(2.0 * omega_p, rel=1e-6)
    assert force_integral_rate(start, K, D, 10.0) == pytest.approx(10.0)


def test_the_kr210_keeps_its_table_under_the_derived_impedance_gains():
    """It left the table at 1.95 s with k_iF = ω_b (force 0 → 98 N at 2.3 Hz)."""
    experiment = build(KR210, "controller.type=impedance", "simulation.duration=3")
    result = simulate_experiment(experiment, plots=False)
    assert result.status == "completed", result.message
    assert result.metrics["contact_loss_time_s"] is None
    assert result.metrics["task"] == "met", result.metrics["task_reasons"]
    assert result.metrics["task_force_error_max_N"] < 0.02 * 50.0  # during the line, 2-3 s


def test_the_ur10_on_a_four_times_softer_table_holds_its_force_under_derived_gains():
    """The shipped UR10 with k = 2500 N/m: its contact mode falls below the free modes, where
    d̂ moves Λ̂_dd = 12.6 m_F; k_iF = ω_b grew a 5.97 N oscillation by 6 s (tolerance 0.5 N)."""
    experiment = build(UR10, "controller.type=impedance", "environment.contact.stiffness=2500")
    result = simulate_experiment(experiment, plots=False)
    assert result.metrics["task"] == "met", result.metrics["task_reasons"]


def chatter_budget(force):
    return CHATTER_TOLERANCE_FRACTION * max(0.05 * force, 0.5)


@pytest.mark.parametrize("path", [KR210, IRB140])
def test_smc1s_derived_switching_gain_is_the_model_error_it_must_reject(path):
    """K_p = 0.1 |T⁻¹ (Ĝ + J_linᵀ d̂ F)| (no joint friction here) and its chatter's ripple
    k̂ v Δt inside the budget; ½ K_D w was 2.1e4 N·m on the KR210's joint 2 (7.7e3 IRB140)."""
    controller = build(path, "controller.type=smc1").controller
    start = start_model(controller.context)
    T = inertia_coordinates(start)
    force = 50.0 if path == KR210 else 40.0
    task_torque = start.G + start.jacobian_linear.T @ (start.direction_world * force)
    expected = MODEL_ERROR_FRACTION * np.abs(np.linalg.solve(T, task_torque))
    np.testing.assert_allclose(controller.K_p, expected, rtol=1e-9)
    assert controller.K_p.max() < 0.05 * (0.5 * controller.K_D * 0.05).max()  # ½ K_D w / 20
    reach = np.abs(start.direction_world @ start.jacobian_linear @ start.M_inv @ T)
    ripple = start.stiffness * 0.5 * start.period**2 * float(reach @ controller.K_p)
    assert ripple <= chatter_budget(force)


def test_the_chatter_budget_caps_the_switching_gain_on_a_stiff_contact():
    """A 10⁸ N/m contact: the gain that rejects 10 % of the model's torque would ripple the
    force beyond a fifth of its tolerance, so it is scaled to make exactly that ripple."""
    controller = build(KR210, "controller.type=smc1").controller
    start = start_model(controller.context)._replace(stiffness=1e8)
    gain = switching_gain(start, inertia_coordinates(start), 50.0)
    assert gain.scale < 0.1
    assert gain.ripple == pytest.approx(chatter_budget(50.0))
    np.testing.assert_allclose(gain.gain, gain.rejected * gain.scale)


def test_uncompensated_joint_friction_is_part_of_what_the_switching_gain_rejects():
    friction = "estimates.robot.friction.static=[40, 40, 40, 4, 4, 4]"
    plain = build(KR210, "controller.type=smc1").controller
    rubbed = build(
        KR210,
        "controller.type=smc1",
        friction,
        "estimates.robot.friction.coulomb=[20, 20, 20, 2, 2, 2]",
    ).controller
    T_inv = np.abs(np.linalg.inv(plain.T))
    np.testing.assert_allclose(rubbed.K_p - plain.K_p, T_inv @ [40, 40, 40, 4, 4, 4], rtol=1e-9)


def test_smc2_keeps_its_boundary_layer_gain():
    controller = build(KR210, "controller.type=smc2").controller
    np.testing.assert_allclose(controller.K_p, 0.5 * controller.K_D * 0.05)


@pytest.mark.parametrize("path", [KR210, IRB140])
def test_smc1_meets_the_task_on_the_heavy_arms(path):
    """±3.56 N (KR210) and ±4.3 N (IRB140) of 500 Hz force ripple with ½ K_D w."""
    experiment = build(path, "controller.type=smc1", "simulation.duration=3")
    result = simulate_experiment(experiment, plots=False)
    assert result.metrics["task"] == "met", result.metrics["task_reasons"]
    assert result.metrics["stick_slip_amplitude_N"] < 0.2 * result.metrics["task_force_tolerance_N"]


def test_the_hybrid_law_keeps_a_five_times_softer_table_under_the_kr210():
    """The hybrid law's k_iF = (1 + k_pF) min(ω_b, ω_f/5) = 13.7 1/s on k = 2·10⁴ N/m lost
    the table at 1.53 s: the same coupling, its bound (1 + k_pF) × 4.2 1/s."""
    experiment = build(
        KR210, "controller.type=hybrid_pid", "environment.contact.stiffness=2.0e4",
        "simulation.duration=4",
    )  # fmt: skip
    params = experiment.controller.params
    assert params.force_ki < 0.5 * (1.0 + params.force_kp) * 4.3
    result = simulate_experiment(experiment, plots=False)
    assert result.metrics["contact_loss_time_s"] is None
    assert result.metrics["task"] == "met", result.metrics["task_reasons"]
