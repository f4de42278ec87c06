"""The ideal law of eq. (22): its torque, and ½ sᵀ M s non-increasing with the exact model."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import closed_form_dynamics

from afsmc_pin.controllers import SMC, IdealSMC
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.runs.build import Experiment, build_experiment
from afsmc_pin.experiments.runs.run import simulate_experiment
from afsmc_pin.robot import RobotState

#: A coarse bench: 1 ms plant step and control period, 1 s.
COARSE = ("simulation.step=1.0e-3", "controller.period=1.0e-3", "simulation.duration=1.0")


def ideal_experiment(*overrides: str) -> Experiment:
    config, base_dir = load_config(None, ["controller.type=ideal", *COARSE, *overrides])
    return build_experiment(config, base_dir)


def lyapunov(experiment: Experiment, arrays: dict[str, np.ndarray]) -> np.ndarray:
    """L = ½ sᵀ M(q) s at every logged control instant, M of the true model [J]."""
    robot, task = experiment.robot, experiment.task
    return np.array(
        [
            0.5 * s @ RobotState(robot, task, q, v).M @ s
            for s, q, v in zip(arrays["s"], arrays["q"], arrays["v"], strict=True)
        ]
    )


def test_lyapunov_function_does_not_increase_with_the_exact_model():
    experiment = ideal_experiment()
    result = simulate_experiment(experiment, plots=False)
    assert result.status == "completed"
    L = lyapunov(experiment, result.arrays)
    # Eq. (24): dL/dt = −sᵀ K_D s ≤ 0. Measured: L falls at every one of the 1000 steps.
    assert np.max(np.diff(L)) <= 1e-12 * L[0]
    assert L[-1] < 1e-5 * L[0]


def test_lyapunov_function_can_increase_when_the_masses_are_wrong():
    # The same check on a wrong model (masses ×0.9) fails: the property is the exact model's.
    experiment = ideal_experiment("estimates.robot.mass_scale=0.9")
    L = lyapunov(experiment, simulate_experiment(experiment, plots=False).arrays)
    assert np.max(np.diff(L)) > 1e-9 * L[0]


def test_torque_is_eq22_with_the_corrected_closed_form_model():
    controller = ideal_experiment().controller
    assert isinstance(controller, IdealSMC)
    q, v = np.array([-0.7, 1.5]), np.array([0.3, -0.2])
    wrench = np.array([12.0, 0.0, 0.0])
    tau = controller.compute_torque(0.25, q, v, wrench)
    sliding, motion = controller.last, controller.motion
    assert sliding is not None and motion is not None
    M, C, G = closed_form_dynamics(q, v)
    J_linear = sliding.state.jacobian_world_aligned[:3]
    expected = J_linear.T @ wrench + M @ motion.qddot_r + C @ motion.qdot_r + G - 1000.0 * sliding.s
    np.testing.assert_allclose(tau, expected, rtol=1e-9)
    # s = q̇ − q̇_r (eq. 15, ERRATA 3).
    np.testing.assert_allclose(sliding.s, v - motion.qdot_r, atol=1e-12)


def test_ideal_law_is_smc_with_zero_switching_gain():
    ideal = ideal_experiment().controller
    smc = ideal_experiment("controller.type=smc1", "controller.K_p=0").controller
    assert isinstance(smc, SMC)
    rng = np.random.default_rng(3)
    for k in range(5):
        q = np.array([-0.787, 1.574]) + 0.05 * rng.standard_normal(2)
        v, wrench = rng.standard_normal(2), np.array([20.0 * rng.random(), 0.0, 0.0])
        np.testing.assert_allclose(
            smc.compute_torque(1e-3 * k, q, v, wrench),
            ideal.compute_torque(1e-3 * k, q, v, wrench),
            rtol=1e-12,
        )


def test_negative_damping_gain_is_a_config_error():
    with pytest.raises(ConfigError, match=r"^controller.K_D: .*>= 0"):
        ideal_experiment("controller.K_D=-5")
