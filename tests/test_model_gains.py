"""Gains from the model: every controller derives what a config leaves out, inside the bounds."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.controllers.model_gains import (
    SAMPLED_LOOP_MARGIN,
    largest_rate,
    start_model,
)
from afsmc_pin.experiments.build import build_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
from afsmc_pin.experiments.run import simulate_experiment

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
    experiment = build(ARMS / "xarm7.yaml")
    controller = experiment.controller
    start = start_model(controller.context)
    rate = largest_rate(start.M, np.diag(controller.K_P))
    assert rate * controller.period == pytest.approx(SAMPLED_LOOP_MARGIN, rel=1e-9)
    # The light wrist gets a gain hundreds of times smaller than the shoulder.
    assert controller.K_P.max() / controller.K_P.min() > 100
    inner = SAMPLED_LOOP_MARGIN / (
        controller.period * largest_rate(start.M, np.diag(start.joint_inertia))
    )
    np.testing.assert_allclose(controller.K_P, inner * start.joint_inertia, rtol=1e-9)
    np.testing.assert_allclose(controller.K_I, controller.K_P * inner * 0.25, rtol=1e-9)


def test_afsmc_starts_with_the_torque_that_holds_the_arm():
    """θ0_j = −τ_0j on every rule: θ̂ᵀW = −(Ĝ(q0) + J_linᵀ d̂ F_d(0)) whatever s is."""
    experiment = build(ARMS / "xarm7.yaml")
    controller = experiment.controller
    holding = start_model(controller.context).holding_torque
    W = controller.fuzzy.weights(np.linspace(-0.3, 0.3, 7))
    np.testing.assert_allclose(
        controller.fuzzy.output(controller.theta_hat, W), -holding, rtol=1e-12, atol=1e-12
    )
    assert np.abs(holding).max() > 5.0  # the shoulder carries the arm


def test_explicit_gains_win_and_the_rest_follow_them():
    experiment = build(ARMS / "xarm7.yaml", "controller.K_P0=50", "controller.lambda=3")
    params = experiment.controller.params
    assert params.K_P0 == 50 and params.lam == 3
    assert params.K_I0 is not None and params.theta0 is not None


def test_the_paper_config_keeps_table_2():
    section = build(None).controller_section
    assert (section["K_P0"], section["K_I0"], section["lambda"]) == (1000.0, 10000.0, 1.0)
    assert section["theta0"] == [-7.5, -5.0, -2.5, 0.0, 2.5, 5.0]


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
