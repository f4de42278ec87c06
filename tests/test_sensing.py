"""The ERRATA's silent choices: how x and Ḟ are obtained."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_nominal

from afsmc_pin.controllers import FilteredDerivative


def test_filtered_derivative_of_a_ramp_converges_to_its_slope():
    derivative = FilteredDerivative(1, period=1e-3, cutoff=20.0)
    rates = [derivative.update(np.array([3.0 * k * 1e-3]))[0] for k in range(500)]
    assert rates[0] == 0.0  # no history yet
    assert rates[-1] == pytest.approx(3.0, rel=1e-9)
    assert 0.0 < rates[5] < 3.0  # low-pass: approaches the slope gradually


def test_estimated_fk_sees_the_wrong_lengths_and_measured_sees_the_truth():
    overrides = ["simulation.duration=0.2", "estimates.robot.link_length_scale=1.2"]
    fk = run_nominal(overrides)
    measured = run_nominal([*overrides, "sensing.position=measured"])
    # With L̂ = 1.2 L the controller's FK puts the tool 20 % further out than it is.
    np.testing.assert_allclose(fk.arrays["ctrl_x_hat"][0], 1.2 * fk.arrays["x"][0], atol=1e-12)
    np.testing.assert_allclose(measured.arrays["ctrl_x_hat"], measured.arrays["x"], atol=1e-12)
    assert not np.allclose(fk.arrays["tau"], measured.arrays["tau"])


def test_both_force_rate_options_reach_the_force_set_point():
    model = run_nominal(["simulation.duration=3.0"])
    filtered = run_nominal(["simulation.duration=3.0", "sensing.force_rate=filtered_derivative"])
    for result in (model, filtered):
        assert result.status == "completed"
        assert abs(result.arrays["F"][-1, 0] - 20.0) < 2.0
    assert not np.allclose(model.arrays["F"], filtered.arrays["F"])


def test_filtered_force_rate_reaches_the_sliding_variable():
    """With ``force_rate: filtered_derivative`` the controller's Ḟ is the filter's output
    (not K̂ ẋ, not zero), for every sliding-mode controller on the one-kernel path too."""
    from afsmc_pin.experiments import load_config
    from afsmc_pin.experiments.config import DEFAULT_CONFIG
    from afsmc_pin.experiments.runs.build import build_experiment

    for controller_type in ("afsmc", "smc2"):
        config, base_dir = load_config(
            DEFAULT_CONFIG,
            ["sensing.force_rate=filtered_derivative", f"controller.type={controller_type}"],
        )
        controller = build_experiment(config, base_dir).controller
        reference = FilteredDerivative(1, controller.period, config.sensing.force_rate_cutoff)
        q, v = np.array([-0.787, 1.574]), np.array([0.1, 0.0])
        for k in range(5):
            force = 2.0 * k
            controller.compute_torque(k * controller.period, q, v, np.array([force, 0.0, 0.0]))
            expected = reference.update(np.array([force]))
            np.testing.assert_allclose(controller.last.force_rate, expected, rtol=1e-12)
        assert controller.last.force_rate[0] > 1000.0
