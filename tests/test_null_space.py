"""The null-space term J⁻ s_q of eq. (16) holds the self-motion of a redundant arm.

On the planar 3-link arm (n = 3, m = 2) and on the Panda (n = 7, m = 6) the posture
reference q_d is put 0.2 rad along the self-motion direction away from q0. With the term the
null-space posture error ‖J⁻(q − q_d)‖ converges; without it (``controller.posture_term:
false``) nothing holds the self-motion: gravity folds the arm and it loses the surface.
"""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.metrics import null_space_posture_error
from afsmc_pin.robot import RobotState

ARMS = PROJECT_ROOT / "configs" / "arms"
OFFSET = 0.2  # [rad] along the self-motion direction
#: The derived θ0 holds gravity at q0 from the first step; starting AFSMC's fuzzy system at
#: zero instead leaves gravity to the controller's loops, and the self-motion to J⁻ s_q alone.
NO_GRAVITY_HOLD = "controller.theta0=[0, 0, 0, 0, 0, 0]"
#: config, overrides (hold the start point), horizon [s]
CASES = {
    "planar3": (
        ARMS / "planar3_wall.yaml",
        ["references.position={type: constant}", NO_GRAVITY_HOLD],
        1.0,
    ),
    "panda": (
        ARMS / "panda_table_circle.yaml",
        ["references.position={type: constant}", NO_GRAVITY_HOLD],
        1.0,
    ),
}


def self_motion_direction(path, overrides):
    """q0 and the unit null vector of J(q0) of the experiment's arm."""
    experiment = build_experiment(*load_config(path, overrides))
    J = RobotState(experiment.robot, experiment.task, experiment.q0, experiment.v0).J
    null = np.linalg.svd(J)[2][-1]
    np.testing.assert_allclose(J @ null, 0.0, atol=1e-10)
    return experiment, null


def run_with_posture_offset(name, posture_term):
    path, overrides, horizon = CASES[name]
    experiment, null = self_motion_direction(path, overrides)
    posture = (experiment.q0 + OFFSET * null).tolist()
    config, base_dir = load_config(
        path,
        [
            *overrides,
            f"simulation.duration={horizon}",
            f"controller.posture_term={str(posture_term).lower()}",
            f"references.posture={{type: constant, value: {posture}}}",
        ],
    )
    result = run_experiment(config, base_dir, plots=False)
    _, errors = null_space_posture_error(
        experiment.robot, experiment.task, result.arrays["q"], result.arrays["q_d"], samples=50
    )
    return result, errors


def test_metric_measures_only_the_self_motion_part_of_the_posture_error():
    experiment, null = self_motion_direction(*CASES["planar3"][:2])
    q0 = experiment.q0
    J = RobotState(experiment.robot, experiment.task, q0, np.zeros(3)).J
    q = np.tile(q0, (2, 1))
    task_motion = np.linalg.pinv(J) @ np.array([0.01, -0.02])  # moves the tool, no self-motion
    q_d = np.stack([q0 + 0.3 * null, q0 + task_motion])
    _, errors = null_space_posture_error(experiment.robot, experiment.task, q, q_d)
    np.testing.assert_allclose(errors, [0.3, 0.0], atol=1e-12)


@pytest.mark.parametrize("name", CASES)
def test_posture_error_converges_with_the_null_space_term(name):
    result, errors = run_with_posture_offset(name, posture_term=True)
    assert result.status == "completed"
    assert errors[0] == pytest.approx(OFFSET, abs=1e-9)
    assert errors[-1] < 0.05 * OFFSET
    assert np.max(errors) <= OFFSET + 1e-9
    assert result.metrics["null_space_posture_error_final_rad"] == pytest.approx(
        errors[-1], rel=1e-9
    )


@pytest.mark.parametrize("name", CASES)
def test_self_motion_drifts_without_the_null_space_term(name):
    result, errors = run_with_posture_offset(name, posture_term=False)
    assert np.max(errors) > 5 * OFFSET
    assert result.metrics["null_space_posture_error_max_rad"] > 5 * OFFSET


def test_a_panda_wiping_a_circle_holds_its_posture_for_40_s():
    """panda_table_circle, AFSMC, 40 s: the posture does not walk along the self-motion.

    Before the integral states were projected (İ_x = K⁻x̃, İ_q = J⁻q̃), ∫q̃ grew without bound
    (max |s_q| 66 at 10 s, 188 at 25 s), leaked back through J⁻(q), and joint 2 left its
    range at 26.2 s.
    """
    config, base_dir = load_config(ARMS / "panda_table_circle.yaml", ["simulation.duration=40"])
    result = run_experiment(config, base_dir, plots=False)
    assert result.status == "completed", result.message
    metrics = result.metrics
    assert metrics["task"] == "met", metrics["task_reasons"]
    assert metrics["null_space_posture_drift_method"] == "periods"  # 2 s laps from 20 s
    assert metrics["null_space_posture_drift_rad_per_min"] < 1e-3  # 1.1e-7 measured
    assert metrics["null_space_posture_error_max_rad"] < 0.02
    assert np.abs(result.arrays["ctrl_s_q"][-1]).max() < 5.0  # 1.34 measured
