"""Cartesian impedance control with a force feed-forward and an integral force loop."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.feedback import Feedback
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.model_gains import (
    POSITION_BANDWIDTH_RATIO,
    StartModel,
    start_model,
    task_space_gains,
)
from afsmc_pin.controllers.task_space_controller import (
    TaskSpaceController,
    TaskSpaceParams,
    force_selection,
    joint_torque_into,
    law_views,
    measure_task_space,
    measured_task_space,
    step_views,
    task_space_errors,
)
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.references.reference_grid import reference_views
from afsmc_pin.robot.robot_state import RobotState

#: The scalar of the impedance law's gains after K, D (:func:`law_views`).
FORCE_KI = 0


@kernel(inline=True)
def impedance_task_force_into(
    directions, F_d, integral, position_error, position_error_rate, gains, out
):
    """F_task = −K x̃ − D x̃̇ + d̂ᵀ (F_d − k_iF ∫F̃) (:class:`Impedance`) into ``out`` [N].

    ``gains``: K, D (m each) and k_iF (:func:`law_views`).
    """
    l, m = directions.shape
    K, D, scalars = law_views(gains, m)
    for i in range(m):
        commanded = 0.0
        for k in range(l):
            commanded += directions[k, i] * (F_d[k] - scalars[FORCE_KI] * integral[k])
        out[i] = -(K[i] * position_error[i] + D[i] * position_error_rate[i]) + commanded


@kernel(inline=True)
def coriolis_gravity_into(G, C, v, out):
    """Out = Ĝ(q) + Ĉ(q, q̇) q̇ [N·m], (n,)."""
    for i in range(G.size):
        total = 0.0
        for j in range(v.size):
            total += C[i, j] * v[j]
        out[i] = G[i] + total


@kernel(inline=True)
def impedance_step(
    x, xdot, force, K_hat, J, q, v, row, references, rows, settings, gains, M, C, G, integral,
    vectors, matrices, tau,
):  # fmt: skip
    """One impedance step after the measurement: F̃, x̃, d̂, F_task, Ĝ + Ĉq̇, τ, ∫F̃."""
    l, m = K_hat.shape
    n = q.size
    task_space_errors(x, xdot, force, K_hat, references, row, rows, settings, vectors, matrices, n)
    (
        _, position_error, position_error_rate, task_force, model_torque, _, _, _, _, _, _,
        directions, _, _, _, _, _, _, _, _, _, _,
    ) = step_views(vectors, matrices, n, m, l)  # fmt: skip
    F_d = reference_views(references, row, l, m, n)[0]
    impedance_task_force_into(
        directions, F_d, integral, position_error, position_error_rate, gains, task_force
    )
    coriolis_gravity_into(G, C, v, model_torque)
    joint_torque_into(J, q, v, M, references, row, integral, settings, vectors, matrices, tau)


@kernel
def impedance_step_on_fixed_surface(
    q, v, measured_wrench, row, workspace, indices, joint_jacobians, frame_translation,
    frame_rotation, M, C, G,
):  # fmt: skip
    """Measurement, then :func:`impedance_measured_step`, in one call (d̂, K̂ known before it).

    The law is compiled once, in :func:`impedance_measured_step`, and called from here (not
    inlined: numba's inlining would compile it twice, ≈ 15 s more on a fresh machine).
    """
    K_hat = measure_task_space(
        q, v, measured_wrench, workspace, indices, joint_jacobians, frame_translation,
        frame_rotation,
    )  # fmt: skip
    impedance_measured_step(row, K_hat, workspace, indices, M, C, G)


@kernel
def impedance_measured_step(row, K_hat, workspace, indices, M, C, G):
    """:func:`impedance_step` after a measurement made in Python, with its K̂."""
    (
        x, xdot, force, _, J, own_q, own_v, references, rows, settings, gains, integral,
        vectors, matrices, tau,
    ) = measured_task_space(workspace, indices)  # fmt: skip
    impedance_step(
        x, xdot, force, K_hat, J, own_q, own_v, row, references, rows, settings, gains, M, C, G,
        integral, vectors, matrices, tau,
    )  # fmt: skip


class ImpedanceParams(TaskSpaceParams):
    """Gains of the impedance baseline.

    ``stiffness`` K [N/m] and ``damping`` D [N·s/m], one value or one per task axis, act on
    every task axis, the constrained one included (the surface lies between x_d and the arm,
    so the spring and the force loop act in parallel); ``force_ki`` [1/s] is the gain of
    the integral force loop that removes the spring's share of the contact force.

    Left out, they come from the estimated model at q0
    (:mod:`~afsmc_pin.controllers.model_gains`): critically damped springs of natural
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

    LAW_SCALARS = 1
    MODEL_TERMS = frozenset({"G", "C"})
    step_on_fixed_surface = staticmethod(impedance_step_on_fixed_surface)
    measured_step = staticmethod(impedance_measured_step)

    def __init__(self, context: ControllerContext, params: ImpedanceParams) -> None:
        super().__init__(context, params)
        m = context.task.m
        self.stiffness, self.damping, scalars = law_views(self.law_gains, m)
        self.stiffness[:] = gain_vector(self.params.stiffness, m, "controller.stiffness")
        self.damping[:] = gain_vector(self.params.damping, m, "controller.damping")
        scalars[FORCE_KI] = self.params.force_ki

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

    def task_force(
        self,
        feedback: Feedback,
        force_reference: ReferenceSample,
        position_reference: ReferenceSample,
        force_error: np.ndarray,
    ) -> np.ndarray:
        """F_task of the impedance law with force feed-forward and integral [N], shape (m,).

        By the step's kernel, :func:`impedance_task_force_into`.
        """
        selection = force_selection(feedback.K_hat)
        position_error = self.task.error(feedback.x, position_reference.value)
        position_error_rate = feedback.xdot - position_reference.rate
        out = np.empty(self.task.m)
        impedance_task_force_into(
            selection.directions, np.asarray(force_reference.value, dtype=float),
            self.force_error_integral, position_error, position_error_rate, self.law_gains, out,
        )  # fmt: skip
        return out

    def model_compensation(self, state: RobotState) -> np.ndarray:
        """Ĝ(q) + Ĉ(q, q̇) q̇ from the estimated model [N·m], shape (n,)."""
        out = np.empty(self.robot.nq)
        coriolis_gravity_into(state.G, state.C, state.v, out)
        return out
