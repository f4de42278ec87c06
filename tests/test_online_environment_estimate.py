"""Online estimation in closed loop: k̂ = 2k recovers, a mid-run stiffness step is followed."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_nominal

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.build import build_experiment
from afsmc_pin.experiments.config import DEFAULT_CONFIG

#: 1 ms step and period (the paper's 0.2 ms is 5× slower; the conclusions are the same).
FAST = ["controller.period=1e-3", "simulation.step=1e-3"]
ONLINE = "estimates.online={type: rls}"


def test_with_k_hat_2k_online_estimation_ends_closer_to_the_nominal_force():
    overrides = [*FAST, "simulation.duration=1.0"]
    nominal = run_nominal(overrides).arrays["F"][-1, 0]
    wrong = run_nominal([*overrides, "estimates.stiffness_scale=2"]).arrays
    learnt = run_nominal([*overrides, "estimates.stiffness_scale=2", ONLINE]).arrays
    assert "est_stiffness" not in wrong
    assert abs(learnt["F"][-1, 0] - nominal) < 0.1 * abs(wrong["F"][-1, 0] - nominal)
    assert learnt["est_stiffness"][0] == 2.0e4
    assert learnt["est_stiffness"][-1] == pytest.approx(1.0e4, rel=1e-3)


def test_a_mid_run_stiffness_step_is_followed_by_k_hat_and_the_force():
    """Issue 14: k ×5 at 1 s; k̂ within 10 % by 0.5 s, F within 10 % of F_d after the transient.

    Gains derived from the model (λ = 10 1/s): with the right k̂ the force error follows the
    sliding surface (d/dt + λ)² ∫F̃ = 0 and is within 10 % of the 80 N step after 5.1/λ.
    """
    step, transient = 1.0, 0.6  # [s]
    result = run_nominal(
        [*FAST, "simulation.duration=3.0", ONLINE, "controllers.afsmc={}",
         f"events=[{{type: environment, at: {step}, scale: {{stiffness: 5.0}}}}]"]
    )  # fmt: skip
    t, k_hat = result.arrays["t"], result.arrays["est_stiffness"]
    F, F_d = result.arrays["F"][:, 0], result.arrays["F_d"][:, 0]
    assert result.status == "completed"
    assert k_hat[np.searchsorted(t, step - 0.01)] == pytest.approx(1.0e4, rel=1e-3)
    followed = t >= step + 0.5
    np.testing.assert_allclose(k_hat[followed], 5.0e4, rtol=0.10)
    settled = t >= step + transient
    assert np.all(np.abs(F[settled] - F_d[settled]) <= 0.10 * np.abs(F_d[settled]))
    # The controller never sees the true environment: the log's belief and the plant differ.
    assert result.meta["events"][0]["scale"] == {"stiffness": 5.0}


def test_online_estimation_is_off_by_default_and_bad_sections_are_config_errors():
    config, base_dir = load_config(DEFAULT_CONFIG, FAST)
    assert config.estimates.online is None
    config, base_dir = load_config(DEFAULT_CONFIG, [*FAST, "estimates.online={type: kalman}"])
    with pytest.raises(ConfigError, match="known: rls"):
        build_experiment(config, base_dir)
    config, base_dir = load_config(
        DEFAULT_CONFIG, [*FAST, "estimates.online={type: rls, forgetting: 1.5}"]
    )
    with pytest.raises(ConfigError, match="estimates.online.forgetting"):
        build_experiment(config, base_dir)


@pytest.mark.parametrize("controller", ["hybrid_pid", "smc2"])
def test_every_controller_reads_the_online_estimate(controller):
    result = run_nominal(
        [*FAST, "simulation.duration=0.5", f"controller.type={controller}",
         "estimates.stiffness_scale=2", ONLINE]
    )  # fmt: skip
    assert result.status == "completed"
    assert result.arrays["est_stiffness"][-1] == pytest.approx(1.0e4, rel=0.02)
