"""Hybrid force/position control with selection matrices (Raibert and Craig, 1981)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import copy_vector, kernel, layout
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.feedback import Feedback
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.model_gains import (
    POSITION_BANDWIDTH_RATIO,
    StartModel,
    position_integral_rate,
    start_model,
    task_space_gains,
)
from afsmc_pin.controllers.sliding_surface import advance_integral
from afsmc_pin.controllers.task_space_controller import (
    PERIOD,
    TaskSpaceController,
    TaskSpaceParams,
    force_selection,
    joint_torque_into,
    law_views,
    measure_task_space,
    measured_task_space,
    posture_views,
    step_views,
    task_space_errors,
)
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.references.reference_grid import reference_views

#: Scalars of the hybrid law's gains after K_P, K_D (:func:`law_views`), then K_I and
#: ∫S_x x̃ (m each, :func:`hybrid_law_views`).
FORCE_KP, FORCE_KI, FORCE_DAMPING = range(3)
SCALARS = 3


@layout
def hybrid_law_views(gains, m):
    """K_P, K_D, K_I (m each), the scalars k_pF, k_iF, c_F and ∫S_x x̃ (m) of a gains array."""
    K_P, K_D, rest = law_views(gains, m)
    return K_P, K_D, rest[SCALARS : SCALARS + m], rest[0:SCALARS], rest[SCALARS + m :]


@kernel(inline=True)
def hybrid_task_force_into(
    directions, S_force, S_position, F_d, force_error, integral, xdot, position_error,
    position_error_rate, gains, command, out,
):  # fmt: skip
    """F_task of the selection-matrix law (:class:`HybridPID`) into ``out`` [N], (m,).

    ``gains``: K_P, K_D, K_I, k_pF, k_iF, c_F and ∫S_x x̃ (:func:`hybrid_law_views`);
    ``command`` (m + l) is scratch.
    """
    l, m = directions.shape
    K_P, K_D, K_I, scalars, position_integral = hybrid_law_views(gains, m)
    force_command, position_command = command[0:l], command[l : l + m]
    for i in range(l):
        force_command[i] = (
            F_d[i] - scalars[FORCE_KP] * force_error[i] - scalars[FORCE_KI] * integral[i]
        )
    for i in range(m):
        position_command[i] = -(
            K_P[i] * position_error[i] + K_D[i] * position_error_rate[i]
            + K_I[i] * position_integral[i]
        )  # fmt: skip
    for i in range(m):
        commanded = 0.0
        for k in range(l):
            commanded += directions[k, i] * force_command[k]
        damping = 0.0
        for k in range(m):
            damping += S_force[i, k] * xdot[k]
        position = 0.0
        for k in range(m):
            position += S_position[i, k] * position_command[k]
        out[i] = (commanded - scalars[FORCE_DAMPING] * damping) + position


@kernel(inline=True)
def hybrid_step(
    x, xdot, force, K_hat, J, q, v, row, references, rows, settings, gains, M, C, G, integral,
    vectors, matrices, tau,
):  # fmt: skip
    """One hybrid PID step after the measurement: F̃, x̃, the selection, F_task, τ, ∫F̃."""
    l, m = K_hat.shape
    n = q.size
    task_space_errors(x, xdot, force, K_hat, references, row, rows, settings, vectors, matrices, n)
    (
        force_error, position_error, position_error_rate, task_force, model_torque, _, _,
        command, _, _, _, directions, S_force, S_position, _, _, _, _, _, _, _, _,
    ) = step_views(vectors, matrices, n, m, l)  # fmt: skip
    F_d = reference_views(references, row, l, m, n)[0]
    hybrid_task_force_into(
        directions, S_force, S_position, F_d, force_error, integral, xdot, position_error,
        position_error_rate, gains, command, task_force,
    )  # fmt: skip
    copy_vector(model_torque, G)  # τ_model = Ĝ
    joint_torque_into(J, q, v, M, references, row, integral, settings, vectors, matrices, tau)
    # ∫S_x x̃ += S_x x̃ Δt, after the torque (the free directions' error only)
    position_integral = hybrid_law_views(gains, m)[4]
    projected = command[l : l + m]
    for i in range(m):
        total = 0.0
        for k in range(m):
            total += S_position[i, k] * position_error[k]
        projected[i] = total
    advance_integral(position_integral, projected, posture_views(settings, n)[2][PERIOD])


@kernel
def hybrid_step_on_fixed_surface(
    q, v, measured_wrench, row, workspace, indices, joint_jacobians, frame_translation,
    frame_rotation, M, C, G,
):  # fmt: skip
    """Measurement, then :func:`hybrid_measured_step`, in one call (d̂, K̂ known before it).

    The law is compiled once, in :func:`hybrid_measured_step`, and called from here (not
    inlined: numba's inlining would compile it twice, ≈ 15 s more on a fresh machine).
    """
    K_hat = measure_task_space(
        q, v, measured_wrench, workspace, indices, joint_jacobians, frame_translation,
        frame_rotation,
    )  # fmt: skip
    hybrid_measured_step(row, K_hat, workspace, indices, M, C, G)


@kernel
def hybrid_measured_step(row, K_hat, workspace, indices, M, C, G):
    """:func:`hybrid_step` after a measurement made in Python, with its K̂."""
    (
        x, xdot, force, _, J, own_q, own_v, references, rows, settings, gains, integral,
        vectors, matrices, tau,
    ) = measured_task_space(workspace, indices)  # fmt: skip
    hybrid_step(
        x, xdot, force, K_hat, J, own_q, own_v, row, references, rows, settings, gains, M, C, G,
        integral, vectors, matrices, tau,
    )  # fmt: skip


class HybridPIDParams(TaskSpaceParams):
    """Gains of the hybrid force/position baseline.

    Force loop along the constrained direction d̂: ``force_kp`` [-], default 1; ``force_ki``
    [1/s]; ``force_damping`` c_F [N·s/m] (active damping along d̂, needed against a stiff
    surface). Position loop on the free directions: ``position_stiffness`` K_P [N/m] and
    ``position_damping`` K_D [N·s/m], one value or one per task axis.

    ``position_ki`` K_I [N/(m·s)], one value or one per task axis: the integral of the
    free-direction error, −S_x K_I ∫S_x x̃ dt (advanced after the torque).

    Left out, they come from the estimated model at q0
    (:mod:`~afsmc_pin.controllers.model_gains`): along d̂ the tool of inertia m_F on the
    surface k̂ is the loop m_F ẍ + c_F ẋ + (1 + k_pF) k̂ x = …, critically damped by
    c_F = 2 √(m_F k̂ (1 + k_pF)); the integral makes F̃ decay at min(ω_b, ω_f/5) with
    ω_f = √((1 + k_pF) k̂ / m_F), so k_iF = (1 + k_pF) min(ω_b, ω_f/5); the free axes are
    critically damped springs of natural frequency ω_p = POSITION_BANDWIDTH_RATIO ω_b on the
    task-axis inertia 1/(J M̂⁻¹ Jᵀ)_ii, with K_I = K_P ω_i. One factor lowers ω_p and c_F if
    the period cannot hold them. The integral is what holds the path against joint friction:
    a spring alone stops short by the friction over its stiffness (7 to 21 mm on the arm
    configs with 1 N·m per joint, ``afsmc-pin friction``). ω_i
    (:func:`~afsmc_pin.controllers.model_gains.position_integral_rate`) is ω_b on decoupled
    axes and stays a factor 6 below the rate at which the PID loop on the coupled free
    directions m s³ + K_D s² + K_P s + K_I loses stability, which is also where a Coulomb
    relay starts a stick-slip cycle: on the 7-joint arms the coupled translation-rotation
    modes are 10-50 times slower than ω_p² and ω_i is 0.2-0.9 1/s there. The paper configs
    give the gains tuned on the paper's arm (force_kp 5, force_ki 5, force_damping 600,
    position 2000 N/m and 300 N·s/m: the lowest overshoot among those that settle within 2 s
    on a grid, nominal case at 1 ms) and position_ki 0 (the baseline as the paper's
    comparisons ran it). Posture gains: see :class:`TaskSpaceParams`.
    """

    force_kp: float = pydantic.Field(1.0, ge=0, description="[-]")
    force_ki: float | None = pydantic.Field(None, ge=0, description="[1/s]")
    force_damping: float | None = pydantic.Field(None, ge=0, description="[N·s/m]")
    position_stiffness: Gain | None = pydantic.Field(None, description="[N/m]")
    position_damping: Gain | None = pydantic.Field(None, description="[N·s/m]")
    position_ki: Gain | None = pydantic.Field(None, description="[N/(m·s)]")


@CONTROLLERS.register("hybrid_pid")
class HybridPID(TaskSpaceController):
    """PI on force along d̂, PD on position along the free directions, through Jᵀ.

    With the selection matrices S_F = K⁺K̂ and S_x = I − S_F = K⁻ of the estimated K̂, the
    unit force direction d̂ (task coordinates) and F̃ = F − F_d::

        F_task = d̂ᵀ (F_d − k_pF F̃ − k_iF ∫F̃ dt) − c_F S_F ẋ
                 + S_x (−K_P x̃ − K_D x̃̇ − K_I ∫S_x x̃ dt)
        τ = Jᵀ F_task + Ĝ + N τ_0,

    with Ĝ from the estimated model and N τ_0 the null-space posture term of redundant
    arms. x̃ = x − x_d comes from ``task.error``.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : force and position gains.
    """

    Params = HybridPIDParams

    params: HybridPIDParams

    LAW_SCALARS = SCALARS
    LAW_SCALARS_PER_AXIS = 2  # K_I and ∫S_x x̃
    step_on_fixed_surface = staticmethod(hybrid_step_on_fixed_surface)
    measured_step = staticmethod(hybrid_measured_step)

    def __init__(self, context: ControllerContext, params: HybridPIDParams) -> None:
        super().__init__(context, params)
        m = context.task.m
        (
            self.position_stiffness, self.position_damping, self.position_ki, scalars,
            self.position_error_integral,
        ) = hybrid_law_views(self.law_gains, m)  # fmt: skip
        self.position_stiffness[:] = gain_vector(
            self.params.position_stiffness, m, "controller.position_stiffness"
        )
        self.position_damping[:] = gain_vector(
            self.params.position_damping, m, "controller.position_damping"
        )
        self.position_ki[:] = gain_vector(self.params.position_ki, m, "controller.position_ki")
        scalars[FORCE_KP] = self.params.force_kp
        scalars[FORCE_KI] = self.params.force_ki
        scalars[FORCE_DAMPING] = self.params.force_damping

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """Force and position gains left out: from the model at q0 (class docstring)."""
        params = super().with_model_gains(params, context)
        names = (
            "force_ki", "force_damping", "position_stiffness", "position_damping", "position_ki"
        )  # fmt: skip
        if all(getattr(params, name) is not None for name in names):
            return params
        start = start_model(context)
        stiffness = (1.0 + params.force_kp) * start.stiffness
        force_frequency = float(np.sqrt(stiffness / start.force_direction_inertia))
        damping = 2.0 * np.sqrt(start.force_direction_inertia * stiffness)
        d = start.direction_task
        gains = task_space_gains(
            start,
            POSITION_BANDWIDTH_RATIO * params.bandwidth,
            damping if params.force_damping is None else params.force_damping,
            np.eye(len(d)) - np.outer(d, d),
        )
        derived = {
            "force_ki": (1.0 + params.force_kp) * min(params.bandwidth, force_frequency / 5),
            "force_damping": gains.force_damping,
            "position_stiffness": tuple(float(k) for k in gains.stiffness),
            "position_damping": tuple(float(c) for c in gains.damping),
        }
        stiffness = (
            gains.stiffness
            if params.position_stiffness is None
            else gain_vector(params.position_stiffness, len(d), "controller.position_stiffness")
        )
        position_damping = (
            gains.damping
            if params.position_damping is None
            else gain_vector(params.position_damping, len(d), "controller.position_damping")
        )
        rate = position_integral_rate(
            start, stiffness, position_damping, np.eye(len(d)) - np.outer(d, d), params.bandwidth
        )
        derived["position_ki"] = tuple(float(k) for k in stiffness * rate)
        return params.model_copy(
            update={name: derived[name] for name in names if getattr(params, name) is None}
        )

    def reset(self) -> None:
        """Zero the force-error and position-error integrals."""
        super().reset()
        self.position_error_integral[:] = 0.0

    def task_damping(self, start: StartModel) -> np.ndarray:
        """D_x = S_x diag(K_D) S_x + c_F d̂ d̂ᵀ at q0 [N·s/m], (m, m)."""
        d = start.direction_task
        S_position = np.eye(d.size) - np.outer(d, d)
        K_D = gain_vector(self.params.position_damping, d.size, "controller.position_damping")
        force_damping = float(self.params.force_damping or 0.0)
        return S_position @ np.diag(K_D) @ S_position + force_damping * np.outer(d, d)

    def task_force(
        self,
        feedback: Feedback,
        force_reference: ReferenceSample,
        position_reference: ReferenceSample,
        force_error: np.ndarray,
    ) -> np.ndarray:
        """F_task of the selection-matrix law [N], shape (m,), by :func:`hybrid_task_force_into`."""
        selection = force_selection(feedback.K_hat)
        position_error = self.task.error(feedback.x, position_reference.value)
        position_error_rate = feedback.xdot - position_reference.rate
        m, l = self.task.m, selection.directions.shape[0]
        out = np.empty(m)
        hybrid_task_force_into(
            *selection, np.asarray(force_reference.value, dtype=float),
            np.asarray(force_error, dtype=float), self.force_error_integral, feedback.xdot,
            position_error, position_error_rate, self.law_gains, np.empty(m + l), out,
        )  # fmt: skip
        return out
