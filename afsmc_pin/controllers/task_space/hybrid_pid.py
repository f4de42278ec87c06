"""Hybrid force/position control with selection matrices (Raibert and Craig, 1981)."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.gains.gain import MatrixGain, gain_matrix, gain_rows
from afsmc_pin.controllers.gains.model_gains import (
    FORCE_INTEGRAL_MARGIN,
    POSITION_BANDWIDTH_RATIO,
    force_integral_limit,
    position_integral_rate,
    start_model,
    task_space_gains,
    translational_stiffness,
)
from afsmc_pin.controllers.measurement.feedback import index_views, state_views
from afsmc_pin.controllers.measurement.measurement_inputs import accepted, step_inputs
from afsmc_pin.controllers.sliding_mode.sliding_surface import advance_integral
from afsmc_pin.controllers.task_space.task_space_controller import (
    INERTIA_FEEDFORWARD,
    PERIOD,
    TaskSpaceController,
    TaskSpaceParams,
    joint_torque_into,
    measure_task_space,
    task_rate_term_into,
    task_space_layout,
)
from afsmc_pin.references.reference_grid import reference_views
from afsmc_pin.robot.task_space import POSITION_AXES
from afsmc_pin.workspace import carve, copy_vector


class HybridGains(NamedTuple):
    """The hybrid law's gains (m task axes) and the free directions' error integral."""

    K_P: Any = ("m", "m")
    K_D: Any = ("m", "m")
    K_I: Any = ("m", "m")
    force_kp: Any = "1"  # k_pF
    force_ki: Any = "1"  # k_iF
    force_damping: Any = "1"  # c_F
    position_integral: Any = "m"  # ∫S_x x̃


#: The hybrid law's workspace (:func:`~afsmc_pin.workspace.carve`).
HybridWorkspace = task_space_layout("HybridWorkspace", __name__, HybridGains)


@kernel(inline=True)
def hybrid_task_force_into(
    directions, S_force, S_position, F_d, force_error, integral, xdot, position_error,
    position_error_rate, gains, command, out,
):  # fmt: skip
    """F_task of the selection-matrix law (:class:`HybridPID`) into ``out`` [N], (m,).

    ``gains``: K_P, K_D, K_I, k_pF, k_iF, c_F and ∫S_x x̃ (:class:`HybridGains`);
    ``command`` (m + l) is scratch.
    """
    l, m = directions.shape
    K_P, K_D, K_I, position_integral = gains.K_P, gains.K_D, gains.K_I, gains.position_integral
    force_command, position_command = command[0:l], command[l : l + m]
    for i in range(l):
        force_command[i] = (
            F_d[i] - gains.force_kp[0] * force_error[i] - gains.force_ki[0] * integral[i]
        )
    for i in range(m):
        total = 0.0
        for k in range(m):
            total += (
                K_P[i, k] * position_error[k] + K_D[i, k] * position_error_rate[k]
                + K_I[i, k] * position_integral[k]
            )  # fmt: skip
        position_command[i] = -total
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
        out[i] = (commanded - gains.force_damping[0] * damping) + position


@kernel
def hybrid_step(
    t, q, v, measured_wrench, row, checks, workspace, indices, joint_jacobians,
    frame_translation, frame_rotation, M, C, G, joint_jacobian_rates,
):  # fmt: skip
    """One hybrid PID step in one compiled call (:attr:`TaskSpaceController.step`).

    The boundary's checks with ``checks``
    (:func:`~afsmc_pin.controllers.measurement.measurement_inputs.step_inputs`: a refused
    call returns their code at once), the measurement (where the index array says so), F̃,
    x̃, the selection (:func:`measure_task_space`), F_task, J̇q̇ where the inertia
    feed-forward is on (:func:`task_rate_term_into`), τ (:func:`joint_torque_into`), ∫F̃ and
    ∫S_x x̃, on the views of :data:`HybridWorkspace`. Returns the checks' code.
    """
    index = index_views(indices)
    dims, columns, rows = index.dims, index.columns, index.rows
    ws = carve(HybridWorkspace, workspace, 0, dims)[0]
    code, q, v, force = step_inputs(checks, t, q, v, measured_wrench, ws.inputs)
    if not accepted(code):
        return code
    state = state_views(ws.state, dims.n, dims.m)
    measure_task_space(
        q, v, force, row, index.measure, ws, state, joint_jacobians, frame_translation,
        frame_rotation, columns, rows,
    )  # fmt: skip
    step, selection, gains = ws.step, ws.matrices, ws.gains
    l, m, n = dims.l, dims.m, dims.n
    F_d = reference_views(ws.table, row, l, m, n).F_d
    hybrid_task_force_into(
        selection.directions, selection.S_force, selection.S_position, F_d, step.force_error,
        ws.integral, ws.feedback.xdot, step.position_error, step.position_error_rate, gains,
        step.command, step.task_force,
    )  # fmt: skip
    copy_vector(step.model_torque, G)  # τ_model = Ĝ
    if ws.settings.scalars[INERTIA_FEEDFORWARD] != 0.0:
        task_rate_term_into(
            state, joint_jacobians, joint_jacobian_rates, columns, rows, step.jdot_v
        )  # fmt: skip
    joint_torque_into(
        state.J, state.q, state.v, M, ws.table, row, ws.integral, ws.settings, step,
        selection, ws.tau,
    )  # fmt: skip
    # ∫S_x x̃ += S_x x̃ Δt, after the torque (the free directions' error only)
    projected = step.command[l : l + m]
    for i in range(m):
        total = 0.0
        for k in range(m):
            total += selection.S_position[i, k] * step.position_error[k]
        projected[i] = total
    advance_integral(gains.position_integral, projected, ws.settings.scalars[PERIOD])
    return code


class HybridPIDParams(TaskSpaceParams):
    """Gains of the hybrid force/position baseline.

    Force loop along the constrained direction d̂: ``force_kp`` [-], default 1; ``force_ki``
    [1/s]; ``force_damping`` c_F [N·s/m] (active damping along d̂, needed against a stiff
    surface). Position loop on the free directions: ``position_stiffness`` K_P [N/m] and
    ``position_damping`` K_D [N·s/m], each one value, one per task axis or an (m, m)
    symmetric positive semi-definite matrix (:data:`~afsmc_pin.controllers.gains.gain.MatrixGain`).

    ``position_ki`` K_I [N/(m·s)], the same forms: the integral of the free-direction error,
    −S_x K_I ∫S_x x̃ dt (advanced after the torque).

    Left out, they come from the estimated model at q0
    (:mod:`~afsmc_pin.controllers.gains.model_gains`): along d̂ the tool of inertia m_F on the
    surface k̂ is the loop m_F ẍ + c_F ẋ + (1 + k_pF) k̂ x = …, critically damped by
    c_F = 2 √(m_F k̂ (1 + k_pF)); the integral makes F̃ decay at min(ω_b, ω_f/5) with
    ω_f = √((1 + k_pF) k̂ / m_F), so k_iF = (1 + k_pF) min(ω_b, ω_f/5, k_iF,max/2), k_iF,max
    the largest integral that no contact stiffness destabilises with the free directions'
    gains and Λ̂ (:func:`~afsmc_pin.controllers.gains.model_gains.force_integral_limit`: the
    tool moves m_F along d̂ only above the free modes, Λ̂_dd below them); the free directions
    get K_P and K_D in the task-space inertia, natural frequency ω_p =
    POSITION_BANDWIDTH_RATIO ω_b on every free mode
    (:func:`~afsmc_pin.controllers.gains.model_gains.task_space_gains`), and K_I = ω_i K_t, K_t
    the translations' part of K_P
    (:func:`~afsmc_pin.controllers.gains.model_gains.translational_stiffness`). One factor
    lowers ω_p and c_F if the period cannot hold them. The integral is what holds the path
    against joint friction: a spring alone stops short by the friction over its stiffness
    (7 to 21 mm on the arm configs with 1 N·m per joint, ``afsmc-pin friction``). ω_i
    (:func:`~afsmc_pin.controllers.gains.model_gains.position_integral_rate`) stays a factor 6
    below the rate at which the PID loop on the free modes loses stability, which is also
    where a Coulomb relay starts a stick-slip cycle: ω_b with every mode at ω_p. The paper configs
    give the gains tuned on the paper's arm (force_kp 5, force_ki 5, force_damping 600,
    position 2000 N/m and 300 N·s/m: the lowest overshoot among those that settle within 2 s
    on a grid, nominal case at 1 ms) and position_ki 0 (the baseline as the paper's
    comparisons ran it). Posture gains: see :class:`TaskSpaceParams`.
    """

    force_kp: float = pydantic.Field(1.0, ge=0, description="[-]")
    force_ki: float | None = pydantic.Field(None, ge=0, description="[1/s]")
    force_damping: float | None = pydantic.Field(None, ge=0, description="[N·s/m]")
    position_stiffness: MatrixGain | None = pydantic.Field(None, description="[N/m]")
    position_damping: MatrixGain | None = pydantic.Field(None, description="[N·s/m]")
    position_ki: MatrixGain | None = pydantic.Field(None, description="[N/(m·s)]")


@CONTROLLERS.register("hybrid_pid")
class HybridPID(TaskSpaceController):
    """PI on force along d̂, PD on position along the free directions, through Jᵀ.

    With the selection matrices S_F = K⁺K̂ and S_x = I − S_F = K⁻ of the estimated K̂, the
    unit force direction d̂ (task coordinates) and F̃ = F − F_d::

        F_task = d̂ᵀ (F_d − k_pF F̃ − k_iF ∫F̃ dt) − c_F S_F ẋ
                 + S_x (−K_P x̃ − K_D x̃̇ − K_I ∫S_x x̃ dt)
        τ = Jᵀ F_task + Ĝ + N τ_0 (+ M̂ J⁺ (ẍ_d − J̇q̇)),

    with Ĝ from the estimated model, N τ_0 the null-space posture term of redundant arms and
    the inertia feed-forward only with ``inertia_feedforward`` (:class:`TaskSpaceParams`).
    x̃ = x − x_d comes from ``task.error``; K_P, K_D and K_I are (m, m) matrices.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : force and position gains.
    """

    Params = HybridPIDParams

    params: HybridPIDParams

    Workspace = HybridWorkspace
    step = staticmethod(hybrid_step)

    def __init__(self, context: ControllerContext, params: HybridPIDParams) -> None:
        super().__init__(context, params)
        m = context.task.m
        gains = self.law_gains
        self.position_stiffness, self.position_damping = gains.K_P, gains.K_D
        self.position_ki, self.position_error_integral = gains.K_I, gains.position_integral
        self.position_stiffness[:] = gain_matrix(
            self.params.position_stiffness, m, "controller.position_stiffness"
        )
        self.position_damping[:] = gain_matrix(
            self.params.position_damping, m, "controller.position_damping"
        )
        self.position_ki[:] = gain_matrix(self.params.position_ki, m, "controller.position_ki")
        gains.force_kp[0] = self.params.force_kp
        gains.force_ki[0] = self.params.force_ki
        gains.force_damping[0] = self.params.force_damping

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
            "force_damping": gains.force_damping,
            "position_stiffness": gain_rows(gains.stiffness),
            "position_damping": gain_rows(gains.damping),
        }
        stiffness = (
            gains.stiffness
            if params.position_stiffness is None
            else gain_matrix(params.position_stiffness, len(d), "controller.position_stiffness")
        )
        position_damping = (
            gains.damping
            if params.position_damping is None
            else gain_matrix(params.position_damping, len(d), "controller.position_damping")
        )
        rate = position_integral_rate(
            start, stiffness, position_damping, np.eye(len(d)) - np.outer(d, d), params.bandwidth
        )
        rotation = np.array([axis not in POSITION_AXES for axis in context.task.axes])
        position_ki = (
            rate * translational_stiffness(stiffness, rotation)
            if params.position_ki is None
            else gain_matrix(params.position_ki, len(d), "controller.position_ki")
        )
        derived["position_ki"] = gain_rows(position_ki)
        # The force integral on the contact, with the free directions as the kernel applies
        # them (S_x K, S_x D, S_x K_I) and c_F along d̂: no contact stiffness destabilises it.
        across = np.eye(len(d)) - np.outer(d, d)
        force_damping = (
            gains.force_damping if params.force_damping is None else params.force_damping
        )
        limit = force_integral_limit(
            start,
            across @ stiffness,
            across @ position_damping + force_damping * np.outer(d, d),
            across @ position_ki,
        )
        derived["force_ki"] = (1.0 + params.force_kp) * min(
            params.bandwidth, force_frequency / 5, limit / FORCE_INTEGRAL_MARGIN
        )
        return params.model_copy(
            update={name: derived[name] for name in names if getattr(params, name) is None}
        )

    def reset(self) -> None:
        """Zero the force-error and position-error integrals."""
        super().reset()
        self.position_error_integral[:] = 0.0
