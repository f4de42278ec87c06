"""The integral states of the sliding-mode family integrate only what acts (eqs. 13, 16)."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import DEFAULT_CONFIG, PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment

PANDA = PROJECT_ROOT / "configs" / "arms" / "panda_table_circle.yaml"


def one_step(path, controller_type, q_offset):
    """A controller after one step at q0 + ``q_offset``, and its integrals before and after."""
    overrides = [f"controller.type={controller_type}"]
    experiment = build_experiment(*load_config(path, overrides))
    controller = experiment.controller
    before = controller.integrals.copy()
    q = experiment.q0 + q_offset
    wrench = np.array([0.0, 0.0, 5.0]) if controller.task.m > 2 else np.array([5.0, 0.0, 0.0])
    controller.compute_torque(0.2, q, np.zeros_like(q), wrench)
    return controller, before, controller.integrals.copy()


@pytest.mark.parametrize("controller_type", ["afsmc", "smc2", "ideal"])
def test_a_redundant_arm_integrates_the_acting_parts_of_its_errors(controller_type):
    """Panda (n = 7 > m = 6): ΔI_x = K⁻x̃ Δt ⊥ K̂ and ΔI_q = J⁻q̃ Δt in the null space of J."""
    offset = np.array([0.02, -0.03, 0.01, 0.04, -0.02, 0.03, 0.05])
    controller, before, after = one_step(PANDA, controller_type, offset)
    sliding, dt = controller.sliding, controller.period
    l, m = sliding.K_hat.shape
    d = sliding.decomposition
    change_x = (after - before)[l : l + m]
    change_q = (after - before)[l + m :]
    np.testing.assert_allclose(change_x, d.K_minus @ sliding.position_error * dt, atol=1e-18)
    np.testing.assert_allclose(change_q, d.J_minus @ sliding.posture_error * dt, atol=1e-18)
    np.testing.assert_allclose((after - before)[:l], sliding.force_error * dt, atol=1e-18)
    # What eq. (16) projects away is not integrated: the normal penetration, the row space.
    assert np.abs(sliding.K_hat @ sliding.position_error).max() > 1.0
    assert np.abs(sliding.K_hat @ change_x).max() < 1e-12
    J = sliding.state.J
    assert np.linalg.norm(J @ sliding.posture_error) > 1e-2
    assert np.linalg.norm(J @ change_q) < 1e-15


def test_without_a_null_space_the_posture_integral_is_the_papers():
    """The paper's arm (n = m = 2): J⁻ is rounding noise, I_q integrates q̃ itself."""
    controller, before, after = one_step(DEFAULT_CONFIG, "afsmc", np.array([0.01, -0.02]))
    sliding = controller.sliding
    np.testing.assert_array_equal(sliding.posture_integrand, sliding.posture_error)
    np.testing.assert_allclose(
        (after - before)[3:], sliding.posture_error * controller.period, rtol=1e-12
    )
