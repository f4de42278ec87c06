"""Base of the classical task-space baselines: τ = Jᵀ F_task + model compensation + posture."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar, Literal, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import Controller, ControllerContext, ControllerParams
from afsmc_pin.controllers.friction_compensation import friction_compensation
from afsmc_pin.controllers.gains.gain import Gain, gain_vector
from afsmc_pin.controllers.gains.model_gains import (
    POSITION_BANDWIDTH_RATIO,
    sampled_rate_limit,
    start_model,
)
from afsmc_pin.controllers.measurement.feedback import (
    Feedback,
    FeedbackBuffers,
    measure_on_fixed_surface,
)
from afsmc_pin.controllers.measurement.measurement_inputs import (  # noqa: F401 - named in layouts
    CLOCK_SIZE,
    GUARD_SIZE,
)
from afsmc_pin.controllers.measurement.sensing import TaskMeasurement
from afsmc_pin.controllers.sliding_mode.decomposition import (
    right_pseudo_inverse_into,
    singular_damping,
)
from afsmc_pin.controllers.sliding_mode.sliding_surface import advance_integral
from afsmc_pin.controllers.small_linalg import cholesky_solve_transposed, gram_into
from afsmc_pin.references.reference_grid import BLOCK, ReferenceGrid, reference_views  # noqa: F401 - named in layouts
from afsmc_pin.robot.robot_state import (  # noqa: F401 - state_size named in layouts
    frame_jacobian_rate,
    rate_views,
    state_size,
)
from afsmc_pin.robot.task_space import task_error_into
from afsmc_pin.workspace import Dims, carve, declare, fill_vector, layout_size, new_workspace

#: Entries of a task-space controller's scalar settings (:class:`PostureSettings`): Δt, the
#: null space's kind, the orientation error's kind, and whether the step computes the planned
#: joint velocity w (friction compensation) and the inertia feed-forward M̂ J⁺ (ẍ_d − J̇q̇).
PERIOD, DYNAMIC_NULL_SPACE, LOG_ERROR, PLANNED_VELOCITY, INERTIA_FEEDFORWARD = range(5)
SCALAR_SETTINGS = 5

#: J⁺ damping of the kinematic null space (the defaults of ``damped_pseudo_inverse``).
_SINGULAR_THRESHOLD = _MAX_DAMPING = 0.05


class StepSignals(NamedTuple):
    """The vectors of a task-space step (n joints, m task axes, l forces)."""

    force_error: Any = "l"  # F̃
    position_error: Any = "m"  # x̃
    position_error_rate: Any = "m"
    task_force: Any = "m"  # F_task
    model_torque: Any = "n"  # τ_model
    posture: Any = "n"  # N τ_0
    tau_0: Any = "n"
    planned_velocity: Any = "n"  # w = J⁺ẋ_d + (I − J⁺J) q̇_d
    feedforward: Any = "n"  # M̂ J⁺ (ẍ_d − J̇q̇)
    jdot_v: Any = "m"  # J̇q̇, where a law's step computes it (else 0)
    joint_scratch: Any = "n"
    task_scratch: Any = "m"
    command: Any = "m + l"  # scratch of a law
    phi: Any = "3"  # task_error_into's SO(3) scratch
    phi_desired: Any = "3"
    rotation_error: Any = "3"


class StepMatrices(NamedTuple):
    """The matrices of a task-space step: the force selection and the posture's scratch."""

    directions: Any = ("l", "m")  # d̂ in task coordinates
    S_force: Any = ("m", "m")
    S_position: Any = ("m", "m")
    gram: Any = ("l", "l")  # the selection's Gram matrix d̂d̂ᵀ, its factor, the solve
    factor: Any = ("l", "l")
    solved: Any = ("m", "l")
    J_M_inv: Any = ("m", "n")  # J M⁻¹
    J_bar: Any = ("n", "m")  # J̄
    J_pinv: Any = ("n", "m")  # damped J⁺ of the planned motion
    pair: Any = ("m", "2 * m")  # J M⁻¹ Jᵀ beside its factor
    factor_M: Any = ("n", "n")  # the factor of M
    rotation_scratch: Any = ("3", "9")


class PostureSettings(NamedTuple):
    """K_q, D_q of the posture torque and the scalar settings (module constants)."""

    K_q: Any = "n"
    D_q: Any = "n"
    scalars: Any = "SCALAR_SETTINGS"


def task_space_layout(name: str, module: str, gains: Any) -> Any:
    """The workspace declaration of a task-space controller whose law has ``gains``.

    In this order (the logged signals first, compact): the feedback's buffers, the step's
    vectors, ∫F̃ (l), the law's gains, the settings, τ (n); then the robot state's buffers
    (:func:`~afsmc_pin.robot.robot_state.state_parts`), the step's matrices, the reference
    table and the checked inputs
    (:class:`~afsmc_pin.controllers.measurement.measurement_inputs.InputBuffers`).
    """
    return declare(
        name, module, __name__, feedback=FeedbackBuffers, step=StepSignals, integral="l",
        gains=gains, settings=PostureSettings, tau="n", state="state_size(n, m)",
        matrices=StepMatrices, table=("BLOCK + 1", "3 * (l + m + n)"),
        inputs="4 * n + 6 + CLOCK_SIZE + GUARD_SIZE",
    )  # fmt: skip


@kernel(inline=True)
def measure_task_space(q, v, measured_wrench, row, measure, ws, state, joint_jacobians,
                       frame_translation, frame_rotation, columns, rows):  # fmt: skip
    """The measurement of a task-space step, when ``measure``; then F̃, x̃ and the selection.

    :func:`~afsmc_pin.controllers.measurement.feedback.measure_on_fixed_surface` into the workspace
    views ``ws`` (d̂, K̂ known before it), or nothing (measured in Python, K̂ copied in),
    then :func:`task_space_errors`.
    """
    feedback = ws.feedback
    if measure:
        measure_on_fixed_surface(
            feedback, state.kinematics, state.kinematic_matrices, q, v, joint_jacobians,
            frame_translation, frame_rotation, columns, rows, state.orientation_origin,
            measured_wrench,
        )  # fmt: skip
    task_space_errors(
        feedback.x, feedback.xdot, feedback.force, feedback.K_hat, ws.table, row, rows,
        ws.settings, ws.step, ws.matrices,
    )  # fmt: skip


@kernel(inline=True)
def force_selection_into(K_hat, directions, S_force, S_position, gram, factor, solved):
    """d̂ = K̂ rows / their norms, S_force = d̂ᵀ(d̂d̂ᵀ)⁻¹d̂ = K⁺K̂, S_position = I − S_force.

    ``gram``, ``factor`` (l, l) and ``solved`` (m, l) are scratch.
    """
    l, m = K_hat.shape
    for i in range(l):
        total = 0.0
        for k in range(m):
            total += K_hat[i, k] * K_hat[i, k]
        norm = math.sqrt(total)
        for k in range(m):
            directions[i, k] = K_hat[i, k] / norm
    gram_into(directions, gram)
    cholesky_solve_transposed(gram, directions, factor, solved)  # ((d̂d̂ᵀ)⁻¹d̂)ᵀ
    for i in range(m):
        for j in range(m):
            total = 0.0
            for k in range(l):
                total += directions[k, i] * solved[j, k]
            S_force[i, j] = total
            S_position[i, j] = (1.0 if i == j else 0.0) - total


@kernel(inline=True)
def posture_torque_into(
    J, M, q, v, q_d, q_d_rate, settings, tau_0, J_M_inv, J_bar, pair, factor, out
):
    """N τ_0 into ``out``: τ_0 = K_q (q_d − q) + D_q (q̇_d − q̇), N = I − Jᵀ J̄ᵀ; 0 if n = m.

    Dynamic null space: J̄ = M⁻¹Jᵀ(J M⁻¹ Jᵀ)⁻¹ (Khatib), M read from its upper triangle
    (Cholesky of Mᵀ's lower one); kinematic: J̄ = J⁺ (damped, N = J⁻ᵀ). ``J_M_inv`` (m, n),
    ``J_bar`` (n, m), ``pair`` (m, 2m: J M⁻¹ Jᵀ and its factor) and ``factor`` (n, n) are
    scratch.
    """
    m, n = J.shape
    if n == m:
        fill_vector(out, 0.0)
        return
    K_q, D_q, scalars = settings.K_q, settings.D_q, settings.scalars
    for j in range(n):
        tau_0[j] = K_q[j] * (q_d[j] - q[j]) + D_q[j] * (q_d_rate[j] - v[j])
    if scalars[DYNAMIC_NULL_SPACE] != 0.0:
        cholesky_solve_transposed(M.T, J.T, factor, J_M_inv)  # (M⁻¹Jᵀ)ᵀ
        Lambda_inv = pair[:, 0:m]
        for i in range(m):
            for j in range(m):
                total = 0.0
                for k in range(n):
                    total += J_M_inv[i, k] * J[j, k]
                Lambda_inv[i, j] = total
        cholesky_solve_transposed(Lambda_inv, J_M_inv, pair[:, m : 2 * m], J_bar)
    else:
        damping = singular_damping(J, _SINGULAR_THRESHOLD, _MAX_DAMPING, pair)
        right_pseudo_inverse_into(J, damping, J_bar, pair)
    for j in range(n):
        out[j] = tau_0[j]
    for i in range(m):
        total = 0.0  # (J̄ᵀ τ_0)_i
        for j in range(n):
            total += J_bar[j, i] * tau_0[j]
        for j in range(n):
            out[j] -= J[i, j] * total


@kernel(inline=True)
def task_space_errors(x, xdot, force, K_hat, references, row, rows, settings, step, matrices):
    """F̃ = F − F_d, x̃ (:func:`task_error_into`), x̃̇ = ẋ − ẋ_d and the selection of K̂.

    Into the step's views (:class:`StepSignals`, :class:`StepMatrices`).
    """
    l, m = K_hat.shape
    n = settings.K_q.size
    S, P = step, matrices
    reference = reference_views(references, row, l, m, n)
    F_d, x_d, x_d_rate = reference.F_d, reference.x_d, reference.x_d_rate
    for i in range(l):
        S.force_error[i] = force[i] - F_d[i]
    task_error_into(
        x, x_d, rows, settings.scalars[LOG_ERROR], S.phi, S.phi_desired, S.rotation_error,
        P.rotation_scratch, S.position_error,
    )  # fmt: skip
    for i in range(m):
        S.position_error_rate[i] = xdot[i] - x_d_rate[i]
    force_selection_into(K_hat, P.directions, P.S_force, P.S_position, P.gram, P.factor, P.solved)


@kernel(inline=True)
def planned_motion_into(J, M, reference, settings, step, matrices):
    """The joint motion the references plan, where the settings ask for it.

    With the damped J⁺ (:func:`singular_damping`, the posture's defaults):
    ``step.planned_velocity`` w = J⁺ẋ_d + (I − J⁺J) q̇_d = q̇_d + J⁺(ẋ_d − J q̇_d), the
    velocity at which the task-space laws compensate joint friction (a function of time,
    not of the measured q̇: :class:`TaskSpaceController`); ``step.feedforward``
    τ_ff = M̂ J⁺ (ẍ_d − J̇q̇) (M̂ read from its upper triangle, J̇q̇ from ``step.jdot_v``),
    the torque that gives the task the reference's acceleration: with Ĉq̇ + Ĝ compensated,
    ẍ = J q̈ + J̇q̇ = J J⁺ (ẍ_d − J̇q̇) + J̇q̇ = ẍ_d off singularities. Else τ_ff = 0.
    """
    m, n = J.shape
    scalars = settings.scalars
    velocity, feedforward = scalars[PLANNED_VELOCITY] != 0.0, scalars[INERTIA_FEEDFORWARD] != 0.0
    fill_vector(step.feedforward, 0.0)
    if not (velocity or feedforward):
        return
    J_pinv, pair, residual = matrices.J_pinv, matrices.pair, step.task_scratch
    damping = singular_damping(J, _SINGULAR_THRESHOLD, _MAX_DAMPING, pair)
    right_pseudo_inverse_into(J, damping, J_pinv, pair)
    if velocity:
        q_d_rate, w = reference.q_d_rate, step.planned_velocity
        for i in range(m):
            total = reference.x_d_rate[i]
            for k in range(n):
                total -= J[i, k] * q_d_rate[k]
            residual[i] = total
        for j in range(n):
            total = q_d_rate[j]
            for i in range(m):
                total += J_pinv[j, i] * residual[i]
            w[j] = total
    if feedforward:
        acceleration = step.joint_scratch  # J⁺ (ẍ_d − J̇q̇)
        for j in range(n):
            total = 0.0
            for i in range(m):
                total += J_pinv[j, i] * (reference.x_d_acceleration[i] - step.jdot_v[i])
            acceleration[j] = total
        for i in range(n):
            total = 0.0
            for j in range(n):
                total += (M[i, j] if i <= j else M[j, i]) * acceleration[j]
            step.feedforward[i] = total


@kernel(inline=True)
def task_rate_term_into(state, joint_jacobians, joint_jacobian_rates, columns, rows, out):
    """J̇q̇ [m/s², rad/s²] into ``out`` (m,): for τ_ff of :func:`planned_motion_into`.

    :func:`frame_jacobian_rate` from the joint Jacobians' rates that Ĉ's Pinocchio call
    filled (a law with the feed-forward prefetches C).
    """
    frame_jacobian_rate(
        state.rate_matrices, state.kinematics, state.kinematic_matrices, joint_jacobians,
        joint_jacobian_rates, columns, rows,
    )  # fmt: skip
    Jdot = rate_views(state.rate_matrices, out.size).task
    for i in range(out.size):
        total = 0.0
        for j in range(state.v.size):
            total += Jdot[i, j] * state.v[j]
        out[i] = total


@kernel(inline=True)
def joint_torque_into(J, q, v, M, references, row, integral, settings, step, matrices, tau):
    """τ = Jᵀ F_task + τ_model + N τ_0 (+ τ_ff) from the step's views, then ∫F̃ += F̃ Δt.

    τ_ff and the planned velocity w: :func:`planned_motion_into`.
    """
    m, n = J.shape
    l = integral.size
    reference = reference_views(references, row, l, m, n)
    planned_motion_into(J, M, reference, settings, step, matrices)
    posture_torque_into(
        J, M, q, v, reference.q_d, reference.q_d_rate, settings, step.tau_0, matrices.J_M_inv,
        matrices.J_bar, matrices.pair, matrices.factor_M, step.posture,
    )  # fmt: skip
    for j in range(n):
        total = 0.0
        for i in range(m):
            total += J[i, j] * step.task_force[i]
        tau[j] = ((total + step.model_torque[j]) + step.posture[j]) + step.feedforward[j]
    advance_integral(integral, step.force_error, settings.scalars[PERIOD])


class TaskSpaceParams(ControllerParams):
    """Posture parameters shared by the task-space baselines (redundant arms only).

    For n > m joints the posture torque τ_0 = K_q (q_d − q) + D_q (q̇_d − q̇) acts through the
    null-space projector N = I − Jᵀ J̄ᵀ: ``null_space: dynamic`` (default) uses the
    dynamically consistent J̄ = M̂⁻¹Jᵀ(J M̂⁻¹ Jᵀ)⁻¹, ``kinematic`` uses J̄ = J⁺ (then N = J⁻).
    ``posture_stiffness`` K_q [N·m/rad] and ``posture_damping`` D_q [N·m·s/rad], one value
    or one per joint; left out, K_q = m_j ω_p², D_q = 2 m_j ω_p (critically damped joint j
    of inertia m_j = 1/(M̂⁻¹)_jj at q0, ω_p = POSITION_BANDWIDTH_RATIO ω_b inside the sampled
    bound; :mod:`~afsmc_pin.controllers.gains.model_gains`). For n = m (the paper's arm) the null
    space is empty and N = 0.

    ``inertia_feedforward`` adds τ_ff = M̂ J⁺ (ẍ_d − J̇q̇) (:func:`planned_motion_into`): the
    task accelerates as ẍ_d does and the law's gains act on the errors alone (the impedance
    law's default; off for the hybrid law, the classical baseline).
    """

    posture_stiffness: Gain | None = pydantic.Field(None, description="[N·m/rad]")
    posture_damping: Gain | None = pydantic.Field(None, description="[N·m·s/rad]")
    null_space: Literal["dynamic", "kinematic"] = "dynamic"
    inertia_feedforward: bool = pydantic.Field(
        False, description="add M̂ J⁺ (ẍ_d − J̇q̇), the torque of the reference's acceleration"
    )


class ForceSelection(NamedTuple):
    """Selection matrices of the hybrid task (Raibert–Craig) from the estimated K̂.

    Shapes: m task coordinates, l force directions.

    Attributes
    ----------
    directions : unit force directions d̂ in task coordinates, shape (l, m).
    S_force : projector onto the constrained directions, K⁺K̂, shape (m, m).
    S_position : projector onto the free directions, I − S_force = K⁻, shape (m, m).
    """

    directions: np.ndarray
    S_force: np.ndarray
    S_position: np.ndarray


@dataclass(slots=True)
class TaskSpaceStep:
    """What the controller computed at one control instant (for the log).

    Attributes
    ----------
    feedback : x, ẋ, F and the estimated model's state.
    force_error : F̃ = F − F_d [N], shape (l,).
    task_force : commanded force at the task frame F_task [N], shape (m,).
    posture_torque : null-space posture torque N τ_0 [N·m], shape (n,).
    t : the instant [s] and row : its row of the reference table (set by each step).
    """

    feedback: Feedback
    force_error: np.ndarray
    task_force: np.ndarray
    posture_torque: np.ndarray
    t: float = 0.0
    row: int = 0


def force_selection(K_hat: np.ndarray) -> ForceSelection:
    """Unit directions and the projectors K⁺K̂, K⁻ of a full-row-rank K̂ (l, m).

    New arrays from the step's kernel, :func:`force_selection_into`.
    """
    K_hat = np.ascontiguousarray(K_hat, dtype=float)
    l, m = K_hat.shape
    selection = ForceSelection(np.empty((l, m)), np.empty((m, m)), np.empty((m, m)))
    force_selection_into(K_hat, *selection, np.empty((l, l)), np.empty((l, l)), np.empty((m, l)))
    return selection


class TaskSpaceController(Controller):
    """Measure, command a force at the task frame, add model compensation and posture.

    τ = Jᵀ F_task + τ_model + N τ_0 (see :class:`TaskSpaceParams`); a subclass gives its
    gains' layout (:attr:`Workspace`, :func:`task_space_layout`) and its one compiled
    :attr:`step`, which computes F_task and τ_model between :func:`measure_task_space` and
    :func:`joint_torque_into`. The force-error integral ∫F̃ dt is advanced after the
    torque, by explicit Euler at the control period.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : posture gains and null-space kind.
    """

    #: the model terms τ_model needs at every step (:meth:`RobotState.prefetch`)
    MODEL_TERMS: frozenset[str] = frozenset({"G"})
    #: the layout of :attr:`workspace` (:func:`task_space_layout` with the law's gains)
    Workspace: ClassVar[Any]
    #: the law's one compiled step: (t, q, q̇, F̄, the reference row, whether it checks
    #: them first (:meth:`use_step`), the workspace, the index array, Pinocchio's joint
    #: Jacobians, frame translation and rotation, M, C, G and the joint Jacobians' rates,
    #: valid where the law prefetched C or J̇); where the index array says it does not
    #: measure, the measurement was made in Python. Returns the checks' code
    step: ClassVar[Callable[..., int]]

    def __init__(self, context: ControllerContext, params: TaskSpaceParams) -> None:
        super().__init__(context)
        params = type(self).with_model_gains(params, context)
        self.params = params
        n, m, l = self.robot.nq, self.task.m, context.references.force.size
        #: the sizes the workspace is laid out in (:class:`~afsmc_pin.workspace.Dims`)
        self.dims = dims = Dims(n, m, l)
        #: every float buffer of the controller (:attr:`Workspace`)
        self.workspace = new_workspace(layout_size(self.Workspace, dims))
        #: the named views of :attr:`workspace` (an instance of :attr:`Workspace`)
        self.buffers = buffers = carve(self.Workspace, self.workspace, 0, dims)[0]
        self.inputs.use_buffer(buffers.inputs)  # the step kernel stages the checked inputs there
        self._tau = buffers.tau
        #: K_q, D_q and the scalar settings (:class:`PostureSettings`), read by the kernels
        self.settings = settings = buffers.settings
        self.posture_stiffness, self.posture_damping = settings.K_q, settings.D_q
        self.posture_stiffness[:] = gain_vector(
            params.posture_stiffness, n, "controller.posture_stiffness"
        )
        self.posture_damping[:] = gain_vector(
            params.posture_damping, n, "controller.posture_damping"
        )
        dynamic = params.null_space == "dynamic"
        settings.scalars[PERIOD], settings.scalars[DYNAMIC_NULL_SPACE] = self.period, float(dynamic)
        settings.scalars[LOG_ERROR] = float(self.task.uses_log_error)
        #: the law's gains (its :attr:`Workspace`'s ``gains``), set by a subclass
        self.law_gains = buffers.gains
        self.force_error_integral = buffers.integral
        self.feedback = Feedback(
            self.robot, self.task, context.environment, context.sensing, buffers.feedback,
            buffers.state,
        )  # fmt: skip
        self.references = ReferenceGrid(context.references, self.period, buffers.table)
        state = self.feedback.state
        state.prefetch(self.MODEL_TERMS | ({"M"} if dynamic and n > m else set()))
        #: sizes, support columns, task rows (:func:`.index_views`)
        self.indices = self.feedback.indices(measure=self.feedback.directions_fixed)
        M, C, G, joint_jacobian_rates = state.dynamics_views
        joint_jacobians, frame_translation, frame_rotation, _ = state.pinocchio_views
        self._update_state, self._grid_row = state.update, self.references.row
        #: the arrays of :attr:`step` after (t, q, v, wrench, row, checks)
        self._step_arrays = (
            self.workspace, self.indices, joint_jacobians, frame_translation, frame_rotation, M,
            C, G, joint_jacobian_rates,
        )  # fmt: skip
        step = buffers.step
        self._step = TaskSpaceStep(self.feedback, step.force_error, step.task_force, step.posture)
        self.use_step(
            self.step, self._step_arrays, self.feedback.directions_fixed, self._step,
            self._update_state, self._grid_row,
        )  # fmt: skip
        self.last: TaskSpaceStep | None = None
        #: the model's joint friction at the planned velocity w, added to τ, or None
        self.friction_compensation = friction_compensation(
            self.robot, params.friction_compensation, params.friction_velocity
        )
        settings.scalars[PLANNED_VELOCITY] = float(self.friction_compensation is not None)
        if params.inertia_feedforward:  # J̇q̇ from Ĉ's call, M̂ for τ_ff
            settings.scalars[INERTIA_FEEDFORWARD] = 1.0
            state.prefetch(self.MODEL_TERMS | {"C", "M"})
        #: w = J⁺ẋ_d + (I − J⁺J) q̇_d of the last step (:func:`planned_motion_into`) [rad/s]
        self.planned_velocity = step.planned_velocity

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """Posture gains left out: critically damped joints at ω_p (class docstring)."""
        params = super().with_model_gains(params, context)
        if params.posture_stiffness is not None and params.posture_damping is not None:
            return params
        start = start_model(context)
        inertia = start.joint_inertia
        limit = sampled_rate_limit(start.M, np.diag(inertia), start.period)
        omega = min(POSITION_BANDWIDTH_RATIO * params.bandwidth, 0.5 * limit)
        update = {}
        if params.posture_stiffness is None:
            update["posture_stiffness"] = tuple(float(m) for m in inertia * omega**2)
        if params.posture_damping is None:
            update["posture_damping"] = tuple(float(m) for m in 2.0 * inertia * omega)
        return params.model_copy(update=update)

    def control_step(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        force_world: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """τ = Jᵀ F_task + τ_model + N τ_0, then ∫F̃ += F̃ Δt: the law's one kernel.

        The subclass's :attr:`step`; the returned torque is the controller's buffer,
        overwritten by the next call.
        """
        if self.feedback.directions_fixed:  # d̂, K̂ fixed: the kernel measures too
            self._update_state(q, v, False)
            row = self._grid_row(t)
            self.step(t, q, v, force_world, row, False, *self._step_arrays)
        else:
            feedback = self.feedback.measure(q, v, force_world, measured_task)
            self.feedback.buffers.K_hat[:] = feedback.K_hat  # this measurement's
            row = self._grid_row(t)
            self.step(t, q, v, force_world, row, False, *self._step_arrays)
        last = self.last = self._step
        last.t, last.row = t, row
        if self.friction_compensation is not None:  # at the planned w, not the measured q̇
            self.compensate_friction()
        return self._tau

    def compensate_friction(self) -> None:
        """Add the model's joint friction to τ at the planned w, not the measured q̇."""
        self.friction_compensation.add(self.planned_velocity, self._tau)

    def reset(self) -> None:
        """Zero the force-error integral."""
        super().reset()
        self.force_error_integral[:] = 0.0
        self.last = None

    def diagnostics(self) -> dict[str, np.ndarray]:
        """The controller's x, ∫F̃, F_task and the posture torque of the last step."""
        if self.last is None:
            return {}
        return self.workspace_views(
            self.workspace,
            x_hat=self.last.feedback.x,
            force_error_integral=self.force_error_integral,
            task_force=self.last.task_force,
            posture_torque=self.last.posture_torque,
        )
