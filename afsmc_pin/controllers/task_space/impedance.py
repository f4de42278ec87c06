"""Cartesian impedance control with a force feed-forward and an integral force loop."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.gains.gain import MatrixGain, gain_matrix, gain_rows
from afsmc_pin.controllers.gains.model_gains import (
    POSITION_BANDWIDTH_RATIO,
    force_integral_rate,
    start_model,
    task_space_gains,
)
from afsmc_pin.controllers.measurement.feedback import index_views, state_views
from afsmc_pin.controllers.measurement.measurement_inputs import accepted, step_inputs
from afsmc_pin.controllers.task_space.task_space_controller import (
    INERTIA_FEEDFORWARD,
    TaskSpaceController,
    TaskSpaceParams,
    joint_torque_into,
    measure_task_space,
    task_rate_term_into,
    task_space_layout,
)
from afsmc_pin.references.reference_grid import reference_views
from afsmc_pin.workspace import carve


class ImpedanceGains(NamedTuple):
    """The impedance law's gains: K, D (m task axes each) and k_iF."""

    K: Any = ("m", "m")
    D: Any = ("m", "m")
    force_ki: Any = "1"


#: The impedance law's workspace (:func:`~afsmc_pin.workspace.carve`).
ImpedanceWorkspace = task_space_layout("ImpedanceWorkspace", __name__, ImpedanceGains)


@kernel(inline=True)
def impedance_task_force_into(
    directions, F_d, integral, position_error, position_error_rate, gains, out
):
    """F_task = −K x̃ − D x̃̇ + d̂ᵀ (F_d − k_iF ∫F̃) (:class:`Impedance`) into ``out`` [N].

    ``gains``: K, D (m each) and k_iF (:class:`ImpedanceGains`).
    """
    l, m = directions.shape
    K, D, force_ki = gains.K, gains.D, gains.force_ki[0]
    for i in range(m):
        commanded = 0.0
        for k in range(l):
            commanded += directions[k, i] * (F_d[k] - force_ki * integral[k])
        spring = 0.0
        for k in range(m):
            spring += K[i, k] * position_error[k] + D[i, k] * position_error_rate[k]
        out[i] = -spring + commanded


@kernel(inline=True)
def coriolis_gravity_into(G, C, v, out):
    """Out = Ĝ(q) + Ĉ(q, q̇) q̇ [N·m], (n,)."""
    for i in range(G.size):
        total = 0.0
        for j in range(v.size):
            total += C[i, j] * v[j]
        out[i] = G[i] + total


@kernel
def impedance_step(
    t, q, v, measured_wrench, row, checks, workspace, indices, joint_jacobians,
    frame_translation, frame_rotation, M, C, G, joint_jacobian_rates,
):  # fmt: skip
    """One impedance step in one compiled call (:attr:`TaskSpaceController.step`).

    The boundary's checks with ``checks``
    (:func:`~afsmc_pin.controllers.measurement.measurement_inputs.step_inputs`: a refused
    call returns their code at once), the measurement (where the index array says so), F̃,
    x̃, d̂ (:func:`measure_task_space`), F_task, Ĝ + Ĉq̇, J̇q̇ for the inertia feed-forward
    (:func:`frame_jacobian_rate`, from the joint Jacobians' rates that Ĉ's Pinocchio call
    filled), τ (:func:`joint_torque_into`) and ∫F̃, on the views of
    :data:`ImpedanceWorkspace`. Returns the checks' code.
    """
    index = index_views(indices)
    dims, columns, rows = index.dims, index.columns, index.rows
    ws = carve(ImpedanceWorkspace, workspace, 0, dims)[0]
    code, q, v, force = step_inputs(checks, t, q, v, measured_wrench, ws.inputs)
    if not accepted(code):
        return code
    state = state_views(ws.state, dims.n, dims.m)
    measure_task_space(
        q, v, force, row, index.measure, ws, state, joint_jacobians, frame_translation,
        frame_rotation, columns, rows,
    )  # fmt: skip
    step = ws.step
    F_d = reference_views(ws.table, row, dims.l, dims.m, dims.n).F_d
    impedance_task_force_into(
        ws.matrices.directions, F_d, ws.integral, step.position_error, step.position_error_rate,
        ws.gains, step.task_force,
    )  # fmt: skip
    coriolis_gravity_into(G, C, state.v, step.model_torque)
    if ws.settings.scalars[INERTIA_FEEDFORWARD] != 0.0:
        task_rate_term_into(
            state, joint_jacobians, joint_jacobian_rates, columns, rows, step.jdot_v
        )  # fmt: skip
    joint_torque_into(
        state.J, state.q, state.v, M, ws.table, row, ws.integral, ws.settings, step,
        ws.matrices, ws.tau,
    )  # fmt: skip
    return code


class ImpedanceParams(TaskSpaceParams):
    """Gains of the impedance baseline.

    ``stiffness`` K [N/m] and ``damping`` D [N·s/m], one value, one per task axis or an
    (m, m) symmetric positive semi-definite matrix, act on every task axis, the constrained
    one included (the surface lies between x_d and the arm,
    so the spring and the force loop act in parallel); ``force_ki`` [1/s] is the gain of
    the integral force loop that removes the spring's share of the contact force.

    Left out, they come from the estimated model at q0
    (:mod:`~afsmc_pin.controllers.gains.model_gains`): a critically damped spring of natural
    frequency ω_p = POSITION_BANDWIDTH_RATIO ω_b on every mode across d̂, in the task-space
    inertia, K = ω_p² S_x Λ̂ S_x and D = 2ω_p S_x Λ̂ S_x + 2 m_F ω_p d̂d̂ᵀ
    (:func:`~afsmc_pin.controllers.gains.model_gains.task_space_gains`, lowered if the period
    cannot hold them; along the force direction the force loop, not a spring, sets the
    contact, and d̂ keeps its own damper), and force_ki = min(ω_b, k_iF,max / 2), k_iF,max the
    largest integral no contact stiffness destabilises with the law's K, D and Λ̂
    (:func:`~afsmc_pin.controllers.gains.model_gains.force_integral_rate`: where d̂ is not an
    eigenvector of Λ̂ the free springs make d̂ move Λ̂_dd, not m_F, below their frequency).
    The paper configs give the gains tuned on the paper's arm (3000 N/m, 800 N·s/m, force_ki
    2: the lowest overshoot among those that settle within 2 s on a grid, nominal case at
    1 ms) and no inertia feed-forward (the baseline as the paper's comparisons ran it).
    Posture gains: see :class:`TaskSpaceParams`.

    ``inertia_feedforward`` (default on) adds τ_ff = M̂ J⁺ (ẍ_d − J̇q̇): without it the spring
    pays the reference's acceleration with an error, x̃ ≈ K⁻¹ Λ̂ (ẍ_d − J̇q̇), and on a 7-joint
    arm Λ̂ couples translation into rotation (with the per-axis springs the law had before,
    25-150 times softer in rotation: a Panda's 5 cm circle at 3 s a lap, 5.3 mm and 2.2°
    without surface friction, 6.9 mm with; docs/theory/gains_from_the_model.md).
    """

    stiffness: MatrixGain | None = pydantic.Field(None, description="[N/m]")
    damping: MatrixGain | None = pydantic.Field(None, description="[N·s/m]")
    force_ki: float | None = pydantic.Field(None, ge=0, description="[1/s]")
    inertia_feedforward: bool = pydantic.Field(
        True, description="add M̂ J⁺ ẍ_d, the torque of the reference's acceleration"
    )


@CONTROLLERS.register("impedance")
class Impedance(TaskSpaceController):
    """Impedance law plus F_d feed-forward and ∫F̃ along d̂ (as franka's force example does).

    With F̃ = F − F_d, x̃ = x − x_d (``task.error``) and the unit force direction d̂:

        F_task = −K x̃ − D x̃̇ + d̂ᵀ (F_d − k_iF ∫F̃ dt)
        τ = Jᵀ F_task + Ĝ + Ĉ q̇ + M̂ J⁺ (ẍ_d − J̇q̇) + N τ_0,

    Ĝ, Ĉ and M̂ from the estimated model, J⁺ damped near singularities (the feed-forward
    only with ``inertia_feedforward``: with it the task accelerates as ẍ_d does, and K, D
    act on the errors alone); N τ_0 is the null-space posture term of redundant arms
    (dynamically consistent by default).

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : impedance and force-loop gains.
    """

    Params = ImpedanceParams

    params: ImpedanceParams

    MODEL_TERMS = frozenset({"G", "C"})
    Workspace = ImpedanceWorkspace
    step = staticmethod(impedance_step)

    def __init__(self, context: ControllerContext, params: ImpedanceParams) -> None:
        super().__init__(context, params)
        m = context.task.m
        self.stiffness, self.damping = self.law_gains.K, self.law_gains.D
        self.stiffness[:] = gain_matrix(self.params.stiffness, m, "controller.stiffness")
        self.damping[:] = gain_matrix(self.params.damping, m, "controller.damping")
        self.law_gains.force_ki[0] = self.params.force_ki

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """Stiffness, damping and force_ki left out: from the model at q0 (class docstring)."""
        params = super().with_model_gains(params, context)
        names = ("stiffness", "damping", "force_ki")
        if all(getattr(params, name) is not None for name in names):
            return params
        start = start_model(context)
        omega, d = POSITION_BANDWIDTH_RATIO * params.bandwidth, start.direction_task
        # Along d̂ the force loop sets the contact; a spring there would only fight it (on a
        # curved part x_d leaves the surface): the derived spring acts across d̂ only, and d̂
        # keeps its own damper 2 m_F ω.
        along = 2.0 * start.force_direction_inertia * omega
        gains = task_space_gains(start, omega, along, np.eye(len(d)) - np.outer(d, d))
        derived = {
            "stiffness": gain_rows(gains.stiffness),
            "damping": gain_rows(gains.damping + gains.force_damping * np.outer(d, d)),
        }
        update: dict[str, Any] = {
            name: derived[name] for name in names[:2] if getattr(params, name) is None
        }
        if params.force_ki is None:  # from the K and D the law runs with, given or derived
            m = len(d)
            K, D = (
                gain_matrix(update.get(name, getattr(params, name)), m, f"controller.{name}")
                for name in names[:2]
            )
            update["force_ki"] = force_integral_rate(start, K, D, params.bandwidth)
        return params.model_copy(update=update)
