"""The coordinates σ = Tᵀ s of the sliding-mode laws: SMC1, SMC2 and the ideal law as AFSMC.

Where two joint axes nearly align (``configs/arms/xarm7_aligned.yaml``: joints 1 and 3),
per-joint gains K_D = κ m_j leave the mode turning both joints together at 2.5 1/s; in the
inertia coordinates the damping is κ M̂(q0), every mode at κ = 0.5/Δt.
"""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.controllers.gains.model_gains import (
    SAMPLED_LOOP_MARGIN,
    generalised_rates,
    start_model,
)
from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.run import simulate_experiment

ALIGNED = PROJECT_ROOT / "configs" / "arms" / "xarm7_aligned.yaml"
MODEL_BASED = ("smc1", "smc2", "ideal")


def build(path, *overrides):
    return build_experiment(*load_config(path, list(overrides)))


@pytest.mark.parametrize("label", MODEL_BASED)
def test_derived_model_based_laws_damp_every_mode_at_the_sampled_loop_margin(label):
    controller = build(ALIGNED, f"controller.type={label}").controller
    assert controller.params.coordinates == "inertia"
    start = start_model(controller.context)
    rates = generalised_rates(start.M, controller.joint_damping)  # T diag(K_D) Tᵀ = κ M̂₀
    np.testing.assert_allclose(rates * controller.period, SAMPLED_LOOP_MARGIN, rtol=1e-9)
    np.testing.assert_allclose(
        controller.K_D, SAMPLED_LOOP_MARGIN / controller.period * start.joint_inertia, rtol=1e-9
    )
    per_joint = build(ALIGNED, f"controller.type={label}", "controller.coordinates=joints")
    np.testing.assert_array_equal(per_joint.controller.T, np.eye(7))
    slow = generalised_rates(start.M, per_joint.controller.joint_damping)
    assert slow[0] < 2.6 and slow[-1] / slow[0] > 190  # 2.52 1/s against 500 1/s


def test_a_given_K_D_keeps_the_per_joint_law():
    """The paper's configs give K_D: T = I, eq. (22)/(25) per joint (results bit for bit)."""
    nominal = PROJECT_ROOT / "configs" / "paper" / "nominal.yaml"
    controller = build(nominal, "controller.type=smc2").controller
    assert controller.params.coordinates == "joints"
    np.testing.assert_array_equal(controller.T, np.eye(2))


@pytest.mark.parametrize("label", MODEL_BASED)
def test_model_based_laws_keep_the_table_where_two_axes_align(label):
    """The joint friction unknown to the controller: per joint the table is lost at 1.5 s.

    Per joint, the mode turning joints 1 and 3 together (modal inertia 1.83 kg·m²) gets
    4.6 N·m·s/rad of damping: it stays stuck in the joints' 1 N·m stiction until |s| along it
    is about 0.5 rad/s, and the heavy joints 2 and 4 lift the tool as they take up the path
    (contact lost at 1.48, 1.54, 1.56 s). In inertia coordinates it gets κ × 1.83 =
    915 N·m·s/rad and the force stays near F_d = 10 N.
    """
    no_compensation = (
        f"controller.type={label}", "controller.friction_compensation=false",
        "simulation.duration=2.0",
    )  # fmt: skip
    result = simulate_experiment(build(ALIGNED, *no_compensation))
    assert result.status == "completed", result.message
    t, force = result.arrays["t"], result.arrays["F"][:, 0]
    held = force[t >= 1.0]
    assert held.min() > 8.0 and held.max() < 13.0, (held.min(), held.max())
    if label == "ideal":  # the per-joint law, as before the inertia coordinates
        per_joint = build(ALIGNED, *no_compensation, "controller.coordinates=joints")
        result = simulate_experiment(per_joint)
        assert result.status == "contact_lost" and 1.5 < result.meta["contact_loss_time"] < 1.6
