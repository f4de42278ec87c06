"""Cartesian impedance control with a force feed-forward and an integral force loop."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.gains.gain import Gain, gain_vector
from afsmc_pin.controllers.gains.model_gains import (
    POSITION_BANDWIDTH_RATIO,
    StartModel,
    start_model,
    task_space_gains,
)
from afsmc_pin.controllers.measurement.feedback import index_views, state_views
from afsmc_pin.controllers.task_space.task_space_controller import (
    TaskSpaceController,
    TaskSpaceParams,
    joint_torque_into,
    measure_task_space,
    task_space_layout,
)
from afsmc_pin.references.reference_grid import reference_views
from afsmc_pin.workspace import carve


class ImpedanceGains(NamedTuple):
    """The impedance law's gains: K, D (m task axes each) and k_iF."""

    K: Any = "m"
    D: Any = "m"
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
        out[i] = -(K[i] * position_error[i] + D[i] * position_error_rate[i]) + commanded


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
    q, v, measured_wrench, row, workspace, indices, joint_jacobians, frame_translation,
    frame_rotation, M, C, G,
):  # fmt: skip
    """One impedance step in one compiled call (:attr:`TaskSpaceController.step`).

    The measurement (where the index array says so), F̃, x̃, d̂ (:func:`measure_task_space`), F_task,
    Ĝ + Ĉq̇, τ (:func:`joint_torque_into`) and ∫F̃, on the views of
    :data:`ImpedanceWorkspace`.
    """
    index = index_views(indices)
    dims, columns, rows = index.dims, index.columns, index.rows
    ws = carve(ImpedanceWorkspace, workspace, 0, dims)[0]
    state = state_views(ws.state, dims.n, dims.m)
    measure_task_space(
        q, v, measured_wrench, row, index.measure, ws, state, joint_jacobians,
        frame_translation, frame_rotation, columns, rows,
    )  # fmt: skip
    step = ws.step
    F_d = reference_views(ws.table, row, dims.l, dims.m, dims.n).F_d
    impedance_task_force_into(
        ws.matrices.directions, F_d, ws.integral, step.position_error, step.position_error_rate,
        ws.gains, step.task_force,
    )  # fmt: skip
    coriolis_gravity_into(G, C, state.v, step.model_torque)
    joint_torque_into(
        state.J, state.q, state.v, M, ws.table, row, ws.integral, ws.settings, step,
        ws.matrices, ws.tau,
    )  # fmt: skip


class ImpedanceParams(TaskSpaceParams):
    """Gains of the impedance baseline.

    ``stiffness`` K [N/m] and ``damping`` D [N·s/m], one value or one per task axis, act on
    every task axis, the constrained one included (the surface lies between x_d and the arm,
    so the spring and the force loop act in parallel); ``force_ki`` [1/s] is the gain of
    the integral force loop that removes the spring's share of the contact force.

    Left out, they come from the estimated model at q0
    (:mod:`~afsmc_pin.controllers.gains.model_gains`): critically damped springs of natural
    frequency ω_p = POSITION_BANDWIDTH_RATIO ω_b on the task-axis inertia 1/(J M̂⁻¹ Jᵀ)_ii
    (lowered if the period cannot hold them), the spring of axis i scaled by 1 − d̂_i² (along
    the force direction the force loop, not a spring, sets the contact), and force_ki = ω_b.
    The paper configs give the gains tuned on the paper's arm (3000 N/m, 800 N·s/m, force_ki
    2: the lowest overshoot among those that settle within 2 s on a grid, nominal case at
    1 ms). Posture gains: see :class:`TaskSpaceParams`.
    """

    stiffness: Gain | None = pydantic.Field(None, description="[N/m]")
    damping: Gain | None = pydantic.Field(None, description="[N·s/m]")
    force_ki: float | None = pydantic.Field(None, ge=0, description="[1/s]")


@CONTROLLERS.register("impedance")
class Impedance(TaskSpaceController):
    """Impedance law plus F_d feed-forward and ∫F̃ along d̂ (as franka's force example does).

    With F̃ = F − F_d, x̃ = x − x_d (``task.error``) and the unit force direction d̂:

        F_task = −K x̃ − D x̃̇ + d̂ᵀ (F_d − k_iF ∫F̃ dt)
        τ = Jᵀ F_task + Ĝ + Ĉ q̇ + N τ_0,

    Ĝ and Ĉ from the estimated model; N τ_0 is the null-space posture term of redundant arms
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
        self.stiffness[:] = gain_vector(self.params.stiffness, m, "controller.stiffness")
        self.damping[:] = gain_vector(self.params.damping, m, "controller.damping")
        self.law_gains.force_ki[0] = self.params.force_ki

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """Stiffness, damping and force_ki left out: from the model at q0 (class docstring)."""
        params = super().with_model_gains(params, context)
        names = ("stiffness", "damping", "force_ki")
        if all(getattr(params, name) is not None for name in names):
            return params
        start = start_model(context)
        gains = task_space_gains(start, POSITION_BANDWIDTH_RATIO * params.bandwidth)
        # Along d̂ the force loop sets the contact; a spring there would only fight it (on a
        # curved part x_d leaves the surface): the derived spring acts across d̂ only.
        across = 1.0 - start.direction_task**2
        derived = {
            "stiffness": tuple(float(k) for k in gains.stiffness * across),
            "damping": tuple(float(c) for c in gains.damping),
            "force_ki": params.bandwidth,
        }
        return params.model_copy(
            update={name: derived[name] for name in names if getattr(params, name) is None}
        )

    def task_damping(self, start: StartModel) -> np.ndarray:
        """D_x = diag(D) [N·s/m], (m, m)."""
        return np.diag(gain_vector(self.params.damping, start.J.shape[0], "controller.damping"))
