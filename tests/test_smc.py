"""SMC1/SMC2 (eq. 25): the switching term, chattering, and dependence on the estimated model."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.controllers import SMC, SMC2, SWITCHING_FUNCTIONS, IdealSMC, SMCParams
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.simulation import load_log
from afsmc_pin.validation import validate

COARSE = ("simulation.step=1.0e-3", "controller.period=1.0e-3")
Q, V, WRENCH = np.array([-0.75, 1.5]), np.array([0.2, -0.3]), np.array([8.0, 0.0, 0.0])


def build(*overrides: str):
    config, base_dir = load_config(None, [*COARSE, *overrides])
    return build_experiment(config, base_dir).controller


@pytest.mark.parametrize(
    ("overrides", "switching", "width"),
    [
        ((), "sign", 1.0),
        (("controller.switching=tanh", "controller.boundary_layer=0.2"), "tanh", 0.2),
        (("controller.switching=saturation",), "saturation", 0.05),
    ],
)
def test_smc_is_the_ideal_law_minus_the_switching_term(overrides, switching, width):
    smc = build("controller.type=smc1", "controller.K_p=[15, 7]", *overrides)
    ideal = build("controller.type=ideal")
    assert isinstance(smc, SMC) and isinstance(ideal, IdealSMC)
    tau_smc = smc.compute_torque(0.1, Q, V, WRENCH)
    tau_ideal = ideal.compute_torque(0.1, Q, V, WRENCH)
    phi = SWITCHING_FUNCTIONS[switching](smc.last.s, width)
    np.testing.assert_allclose(tau_smc, tau_ideal - np.array([15.0, 7.0]) * phi, rtol=1e-12)
    assert np.all(np.abs(phi) <= 1.0)


def test_smc2_defaults_to_a_tanh_boundary_layer():
    smc2 = build("controller.type=smc2")
    assert isinstance(smc2, SMC2)
    assert smc2.params.switching == "tanh" and smc2.params.boundary_layer == 0.05
    tau = smc2.compute_torque(0.1, Q, V, WRENCH)
    ideal = build("controller.type=ideal").compute_torque(0.1, Q, V, WRENCH)
    np.testing.assert_allclose(tau, ideal - 20.0 * np.tanh(smc2.last.s / 0.05), rtol=1e-12)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (("controller.type=smc1", "controller.boundary_layer=0.1"), r"^controller: .*not 'sign'"),
        (("controller.type=smc2", "controller.switching=sign"), r"^controller.switching: "),
        (("controller.type=smc2", "controller.boundary_layer=0"), r"^controller.boundary_layer"),
        (("controller.type=smc1", "controller.K_p=[1, 2, 3]"), r"^controller.K_p: "),
    ],
)
def test_bad_smc_parameters_are_one_line_config_errors(overrides, message):
    with pytest.raises(ConfigError, match=message):
        build(*overrides)


def test_the_section_as_run_validates_again():
    # config.yaml holds every parameter; reading it back must give the same controller.
    for label in ("smc1", "smc2"):
        config, base_dir = load_config(None, [f"controller.type={label}"])
        section = dict(build_experiment(config, base_dir).controller_section)
        assert section.pop("type") == label
        assert validate(SMCParams, section, "controller").K_D == 1000.0


def test_afsmc_ignores_the_estimated_masses_but_smc_does_not():
    torques = {}
    for label in ("afsmc", "smc1", "smc2", "ideal"):
        for scale in (1.0, 0.5):
            controller = build(f"controller.type={label}", f"estimates.robot.mass_scale={scale}")
            torques[label, scale] = controller.compute_torque(0.1, Q, V, WRENCH)
    # AFSMC uses J (link lengths) and K̂ only: bit-identical torques.
    np.testing.assert_array_equal(torques["afsmc", 1.0], torques["afsmc", 0.5])
    for label in ("smc1", "smc2", "ideal"):
        # ẑ = M̂ q̈_r + Ĉ q̇_r + Ĝ: halving the masses halves ẑ, tens of N·m here.
        assert np.max(np.abs(torques[label, 1.0] - torques[label, 0.5])) > 10.0


def test_smc1_chatters_and_smc2_and_afsmc_do_not():
    variation = {}
    for label in ("smc1", "smc2", "afsmc"):
        config, base_dir = load_config(
            None, [f"controller.type={label}", *COARSE, "simulation.duration=1.0"]
        )
        result = run_experiment(config, base_dir, plots=False)
        assert result.status == "completed"
        variation[label] = max(result.metrics["torque_total_variation_after_0.1s_Nm_per_s"])
    # Measured: SMC1 ~1e5 N·m/s (sign(s) flips every period), SMC2 and AFSMC ~3 N·m/s.
    assert variation["smc1"] > 1e3 * variation["smc2"]
    assert variation["smc1"] > 1e3 * variation["afsmc"]


def test_smc_run_reruns_from_its_config_yaml_to_the_same_log(tmp_path):
    short = ["--set", "simulation.duration=0.1", "--quiet", "--no-plots"]
    first, second = tmp_path / "first", tmp_path / "second"
    missed = EXIT_TASK_MISSED  # 0.1 s: the force has not reached its set-point
    assert main(["run", "--set", "controller.type=smc1", *short, "--out", str(first)]) == missed
    assert main(["run", str(first / "config.yaml"), *short, "--out", str(second)]) == missed
    a, meta = load_log(first / "log.npz")
    b, _ = load_log(second / "log.npz")
    assert meta["controller"] == "smc1"
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def test_smc2_holds_force_and_posture_on_a_redundant_arm():
    # n = 3 > m = 2: the J⁻ s_q term of eq. (16) and d(J⁻)/dt in q̈_r are active. The default
    # K_D = 1000 is sized for the paper's heavy arm; the wrist (0.02 kg·m²) needs per-joint
    # gains with K_D·period < 2 M_min.
    section = (
        "controller={type: smc2, period: 1.0e-3, lambda: 5.0, K_D: [284, 50, 5], K_p: [2, 1, 0.2]}"
    )
    config, base_dir = load_config(
        PROJECT_ROOT / "configs" / "arms" / "planar3_wall.yaml",
        [section, "simulation.step=1.0e-3", "simulation.duration=2.0"],
    )
    result = run_experiment(config, base_dir, plots=False)
    assert result.status == "completed"
    # Measured: 20.0019 N, settled at 0.26 s, self-motion within 5.9 mrad (2.47 rad and
    # contact lost with posture_term: false).
    assert abs(result.metrics["force_final_N"] - 20.0) < 0.05
    assert result.metrics["null_space_posture_error_max_rad"] < 0.02


@pytest.mark.parametrize("controller_type", ["ideal", "smc1", "smc2"])
def test_compiled_step_is_the_python_control_law_on_a_redundant_arm(controller_type):
    # compute_torque is one kernel; sliding_variable and control_law call the same kernels.
    config, base_dir = load_config(
        PROJECT_ROOT / "configs" / "arms" / "planar3_wall.yaml",
        [f"controller={{type: {controller_type}, period: 1.0e-3, K_p: 5.0}}"]
        if controller_type != "ideal"
        else ["controller={type: ideal, period: 1.0e-3}"],
    )
    controller = build_experiment(config, base_dir).controller
    q, v, wrench, t = np.array([-0.85, 1.35, 0.7]), np.array([0.4, -0.7, 0.5]), WRENCH, 0.3
    controller.integrals[:] = 0.01 * np.arange(1, controller.integrals.size + 1)
    expected = controller.control_law(controller.sliding_variable(t, q, v, wrench))
    expected_motion = controller.motion
    tau = controller.compute_torque(t, q, v, wrench)
    np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(controller.motion.qddot_r, expected_motion.qddot_r, rtol=1e-12)
    assert np.linalg.norm(controller.motion.J_minus_rate) > 0.1  # J⁻ terms are exercised
