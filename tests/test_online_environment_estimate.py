"""Online estimation in closed loop: k̂ = 2k recovers, a mid-run stiffness step is followed."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import run_nominal

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.experiments.runs.build import build_experiment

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
    """Issues 14, 23: k ×5 at 1 s; k̂ and F within 10 % 0.5 s after the step, and staying.

    Gains derived from the model (λ = 10 1/s): the detected change pre-loads ∫F̃ by −F̃/λ,
    so the force error decays as 80 e^(−λt), within 2 N after ln 40/λ = 0.37 s.
    """
    step, transient = 1.0, 0.5  # [s]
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


def test_a_wall_moved_toward_the_arm_keeps_k_hat_and_the_force_comes_back():
    """Issue 23: the wall moves 5 mm at 1 s (F jumps by 50 N); k̂ stays, F is back in 0.5 s."""
    step = 1.0
    result = run_nominal(
        [*FAST, "simulation.duration=2.5", ONLINE, "controllers.afsmc={}",
         f"events=[{{type: environment, at: {step}, set: {{point: [0.605, 0.0, 0.0]}}}}]"]
    )  # fmt: skip
    t, k_hat = result.arrays["t"], result.arrays["est_stiffness"]
    F, F_d = result.arrays["F"][:, 0], result.arrays["F_d"][:, 0]
    assert result.status == "completed"
    np.testing.assert_allclose(k_hat[t >= step + 0.1], 1.0e4, rtol=0.10)
    settled = t >= step + 0.5
    assert np.all(np.abs(F[settled] - F_d[settled]) <= 0.10 * np.abs(F_d[settled]))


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
