"""Friction compensation from the controller's model: the torque, its sign, where it acts."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afsmc_pin.controllers.friction_compensation import FrictionCompensation
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.run import simulate_experiment
from afsmc_pin.robot import RobotModel
from afsmc_pin.robot.joint_friction import apply_joint_dynamics

NOMINAL = PROJECT_ROOT / "configs" / "paper" / "nominal.yaml"
Z1 = PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "z1.yaml"
TALOS = Z1.parent / "talos_arm.yaml"


def two_link(**dynamics) -> RobotModel:
    robot = RobotModel.from_urdf(PROJECT_ROOT / "urdf" / "two_link_planar.urdf")
    apply_joint_dynamics(robot, **dynamics)
    return robot


def test_the_torque_is_the_smoothed_coulomb_plus_viscous_friction():
    compensation = FrictionCompensation(two_link(coulomb=[1.0, 2.0], viscous=[0.1, 0.3]), 0.01)
    w = np.array([0.004, -0.5])
    expected = np.array([1.0, 2.0]) * np.tanh(w / 0.01) + np.array([0.1, 0.3]) * w
    np.testing.assert_allclose(compensation.torque(w), expected, rtol=1e-15)
    tau = np.array([3.0, 4.0])
    compensation.add_at_reference(np.array([0.1, -0.2]), np.array([0.096, 0.3]), tau)
    np.testing.assert_allclose(tau, np.array([3.0, 4.0]) + expected, rtol=1e-15)


@settings(max_examples=200, deadline=None)
@given(
    st.floats(-2.0, 2.0), st.floats(-2.0, 2.0), st.floats(0.0, 5.0), st.floats(0.0, 2.0),
    st.floats(1e-4, 1.0),
)  # fmt: skip
def test_compensating_at_the_reference_velocity_leaves_a_dissipative_residual(
    qdot_r, s, coulomb, viscous, smoothing
):
    """sᵀ (f(q̇_r + s) − f(q̇_r)) ≥ 0 for the monotone friction f: L̇ keeps its sign."""
    compensation = FrictionCompensation(two_link(coulomb=coulomb, viscous=viscous), smoothing)
    reference, actual = np.array([qdot_r, 0.0]), np.array([qdot_r + s, 0.0])
    residual = compensation.torque(actual) - compensation.torque(reference)
    assert s * residual[0] >= -1e-12


def build(*overrides: str, path=NOMINAL):
    config, base = load_config(path, ["simulation.duration=0.01", *overrides])
    return build_experiment(config, base)


def test_it_is_off_by_default_and_needs_a_model_with_friction():
    assert build().controller.friction_compensation is None
    with pytest.raises(ConfigError, match=r"^controller\.friction_compensation: is on, but"):
        build("controller.friction_compensation=true")
    friction = "estimates.robot.friction={coulomb: 1.5, viscous: 0.2}"
    for controller in ("afsmc", "smc2", "ideal", "hybrid_pid", "impedance"):
        experiment = build(
            f"controller.type={controller}", friction, "controller.friction_compensation=true"
        )
        compensation = experiment.controller.friction_compensation
        np.testing.assert_array_equal(compensation.coulomb, [1.5, 1.5])
        np.testing.assert_array_equal(compensation.viscous, [0.2, 0.2])
        assert experiment.controller_section["friction_compensation"] is True


def test_the_task_space_laws_hold_a_press_without_a_friction_cycle():
    """Compensated at the measured q̇, hybrid PID stick-slipped between 5 and 15 N on TALOS.

    F̂_c tanh(q̇/v_s) is 0 at rest and F̂_c sliding: the loop met F_s to break a joint away
    and almost nothing once it slid, an effective stiction its integrals hunted on (4.8 N
    off F_d within 2 s of the line's end). At the planned velocity the compensation is a
    function of time; once the line ends it is 0 and the stuck arm holds the force.
    """
    result = simulate_experiment(
        build("controller.type=hybrid_pid", "simulation.duration=6.0", path=TALOS)
    )
    held = result.arrays["t"] >= 4.0
    error = np.abs(result.arrays["F"][held, 0] - result.arrays["F_d"][held, 0])
    assert result.status == "completed", result.message
    assert error.max() < 0.1


@pytest.mark.parametrize("controller", ["ideal", "afsmc", "hybrid_pid"])
def test_the_compensation_is_added_where_the_law_says(controller):
    """τ with compensation − τ without = F̂_c tanh(w/v_s) + b̂ w at w = q̇_r or J⁺ẋ_d."""
    friction = "estimates.robot.friction={coulomb: 2.0, viscous: 0.5}"
    common = [f"controller.type={controller}", friction, "controller.friction_velocity=0.05"]
    off = build(*common)
    on = build(*common, "controller.friction_compensation=true")
    q = off.q0
    v = np.array([0.03, -0.02])
    wrench = np.array([5.0, 0.0, 0.0])
    tau_off = np.array(off.controller.compute_torque(0.0, q, v, wrench))
    tau_on = np.array(on.controller.compute_torque(0.0, q, v, wrench))
    if controller == "hybrid_pid":  # w = J⁺ ẋ_d: ẋ_d = (0, 0.5 e^−t) on the nominal path
        J = on.controller.last.feedback.state.J
        w = np.linalg.solve(J, [0.0, 0.5])
        np.testing.assert_allclose(on.controller.planned_velocity, w, rtol=1e-12, atol=1e-12)
    elif controller == "ideal":
        w = on.controller.motion.qdot_r
    else:
        w = v - on.controller.last.s
    expected = 2.0 * np.tanh(w / 0.05) + 0.5 * w
    np.testing.assert_allclose(tau_on - tau_off, expected, rtol=1e-9, atol=1e-12)
