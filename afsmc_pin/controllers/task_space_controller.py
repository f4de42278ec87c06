"""Base of the classical task-space baselines: τ = Jᵀ F_task + model compensation + posture."""

from __future__ import annotations

import math
from abc import abstractmethod
from typing import Any, Literal, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.compiled import (
    fill_vector,
    kernel,
    layout,
    matrix_part,
    new_workspace,
    vector_part,
)
from afsmc_pin.controllers.controller import Controller, ControllerContext, ControllerParams
from afsmc_pin.controllers.decomposition import right_pseudo_inverse_into, singular_damping
from afsmc_pin.controllers.feedback import (
    Feedback,
    feedback_parts,
    feedback_size,
    index_views,
    measure_on_fixed_surface,
    measured_views,
)
from afsmc_pin.controllers.friction_compensation import friction_compensation
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.model_gains import (
    POSITION_BANDWIDTH_RATIO,
    StartModel,
    sampled_rate_limit,
    start_model,
)
from afsmc_pin.controllers.sensing import TaskMeasurement
from afsmc_pin.controllers.sliding_surface import advance_integral
from afsmc_pin.controllers.small_linalg import cholesky_solve_transposed, gram_into
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.references.reference_grid import (
    ReferenceGrid,
    reference_views,
    table_part,
    table_size,
)
from afsmc_pin.robot.robot_state import RobotState, state_parts, state_size
from afsmc_pin.robot.task_space import task_error_into

#: Entries of a task-space controller's settings after K_q (n), D_q (n) (:func:`posture_views`).
PERIOD, DYNAMIC_NULL_SPACE, LOG_ERROR = range(3)
SCALAR_SETTINGS = 3

#: J⁺ damping of the kinematic null space (the defaults of ``damped_pseudo_inverse``).
_SINGULAR_THRESHOLD = _MAX_DAMPING = 0.05


@layout
def step_views(vectors, matrices, n, m, l):
    """The named arrays of a task-space step buffer pair (n joints, m task axes, l forces).

    Returns F̃ (l), x̃, x̃̇, F_task (m each), τ_model, N τ_0, τ_0 (n each), a command
    scratch (m + l) and φ, φ_d, log₃ scratch (3 each) — views of ``vectors``
    (:func:`step_size`) — and d̂ (l, m), S_force, S_position (m, m), the selection's Gram
    matrix, factor (l, l) and solve (m, l), J M⁻¹ (m, n), J̄ (n, m), J M⁻¹ Jᵀ beside its factor
    (m, 2m), the factor of M (n, n) and an SO(3) scratch (3, 9) — views of
    ``matrices`` (n, 7m + 3l + 2n + 9).
    """
    a = l + 3 * m
    b = a + 3 * n
    c = b + m + l
    vector_views = (
        vectors[0:l], vectors[l : l + m], vectors[l + m : l + 2 * m], vectors[l + 2 * m : a],
        vectors[a : a + n], vectors[a + n : a + 2 * n], vectors[a + 2 * n : b],
        vectors[b:c], vectors[c : c + 3], vectors[c + 3 : c + 6], vectors[c + 6 : c + 9],
    )  # fmt: skip
    d = 3 * m + 2 * l
    e = d + l + m
    f = e + n + m
    matrix_views = (
        matrices[0:l, 0:m], matrices[0:m, m : 2 * m], matrices[0:m, 2 * m : 3 * m],
        matrices[0:l, 3 * m : 3 * m + l], matrices[0:l, 3 * m + l : d],
        matrices[0:m, d : d + l], matrices[0:m, e : e + n], matrices[:, e + n : f],
        matrices[0:m, f : f + 2 * m], matrices[:, f + 2 * m : f + 2 * m + n],
        matrices[0:3, f + 2 * m + n : f + 2 * m + n + 9],
    )  # fmt: skip
    return vector_views + matrix_views


@layout
def step_size(n, m, l):
    """Sizes of the vector and matrix buffers of a task-space step (:func:`step_views`)."""
    return 2 * l + 4 * m + 3 * n + 9, (max(n, 3), 7 * m + 3 * l + 2 * n + 9)


@layout
def task_space_workspace(workspace, n, m, l, law_size):
    """The parts of a task-space controller's workspace (:attr:`TaskSpaceController.workspace`).

    In this order (the logged signals first, compact): the feedback's buffers
    (:func:`~afsmc_pin.controllers.feedback.feedback_parts`), the step's vectors, ∫F̃ (l),
    the law's gains (``law_size``), the settings (:func:`posture_views`), τ (n); then the
    robot state's buffers (:func:`~afsmc_pin.robot.robot_state.state_parts`), the step's
    matrices and the reference table. Returns the nine parts and the offset after them.
    """
    vector_size, (rows, columns) = step_size(n, m, l)
    feedback, at = vector_part(workspace, 0, feedback_size(m, l))
    vectors, at = vector_part(workspace, at, vector_size)
    integral, at = vector_part(workspace, at, l)
    gains, at = vector_part(workspace, at, law_size)
    settings, at = vector_part(workspace, at, 2 * n + SCALAR_SETTINGS)
    tau, at = vector_part(workspace, at, n)
    state, at = vector_part(workspace, at, state_size(n, m))
    matrices, at = matrix_part(workspace, at, rows, columns)
    table, at = table_part(workspace, at, l, m, n)
    return feedback, vectors, integral, gains, settings, tau, state, matrices, table, at


def task_space_workspace_size(n: int, m: int, l: int, law_size: int) -> int:
    """Floats of a task-space controller's workspace (:func:`task_space_workspace`)."""
    vector_size, (rows, columns) = step_size(n, m, l)
    return (
        feedback_size(m, l) + vector_size + l + law_size + 2 * n + SCALAR_SETTINGS + n
        + state_size(n, m) + rows * columns + table_size(l, m, n)
    )  # fmt: skip


@layout
def task_space_arrays(workspace, indices):
    """A task-space step's arrays from its workspace and index array.

    The feedback's vectors, d̂, K̂, the state's kinematics buffers and R_o, the reference
    table, the task rows and support columns, the settings, the law's gains, ∫F̃, the step's
    vectors and matrices and τ. ``indices`` holds the law's scalars as its own size.
    """
    n, m, l, law_scalars, columns, rows = index_views(indices)
    feedback, vectors, integral, gains, settings, tau, state, matrices, table, _ = (
        task_space_workspace(workspace, n, m, l, 2 * m + law_scalars)
    )
    feedback_vectors, direction, K_hat, _ = feedback_parts(feedback, 0, m, l)
    kinematics, kinematic_matrices, _, orientation_origin, _ = state_parts(state, 0, n, m)
    return (
        feedback_vectors, direction, K_hat, kinematics, kinematic_matrices, orientation_origin,
        table, rows, columns, settings, gains, integral, vectors, matrices, tau,
    )  # fmt: skip


@layout
def measure_task_space(q, v, measured_wrench, workspace, indices, joint_jacobians,
                       frame_translation, frame_rotation):  # fmt: skip
    """The measurement of a task-space step on a fixed surface; returns its K̂ (a view).

    :func:`~afsmc_pin.controllers.feedback.measure_on_fixed_surface` into the buffers of
    :func:`task_space_arrays`; the law then reads them (:func:`measured_task_space`).
    """
    (
        feedback, direction, K_hat, kinematics, kinematic_matrices, orientation_origin, _, rows,
        columns, _, _, _, _, _, _,
    ) = task_space_arrays(workspace, indices)  # fmt: skip
    measure_on_fixed_surface(
        feedback, kinematics, kinematic_matrices, q, v, joint_jacobians, frame_translation,
        frame_rotation, columns, rows, orientation_origin, measured_wrench, direction,
    )  # fmt: skip
    return K_hat


@layout
def measured_task_space(workspace, indices):
    """The law's arguments after a measurement (:func:`measure_task_space`, or in Python).

    K̂ is the feedback buffer's: the caller passes the measurement's own.
    """
    (
        feedback, _, K_hat, kinematics, kinematic_matrices, _, table, rows, _, settings, gains,
        integral, vectors, matrices, tau,
    ) = task_space_arrays(workspace, indices)  # fmt: skip
    own_q, own_v, J, x, xdot, _, force = measured_views(
        feedback, kinematics, kinematic_matrices, indices[0], rows.size
    )
    return (
        x, xdot, force, K_hat, J, own_q, own_v, table, rows, settings, gains, integral, vectors,
        matrices, tau,
    )  # fmt: skip


@layout
def law_views(gains, m):
    """A law's two task-axis gains (m each) and its scalars: views of its gains array."""
    return gains[0:m], gains[m : 2 * m], gains[2 * m :]


@layout
def posture_views(settings, n):
    """K_q, D_q (n each) and the scalar settings (module constants) of a settings array."""
    return settings[0:n], settings[n : 2 * n], settings[2 * n :]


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
    K_q, D_q, scalars = posture_views(settings, n)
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
def task_space_errors(x, xdot, force, K_hat, references, row, rows, settings, vectors, matrices, n):
    """F̃ = F − F_d, x̃ (:func:`task_error_into`), x̃̇ = ẋ − ẋ_d and the selection of K̂."""
    l, m = K_hat.shape
    (
        force_error, position_error, position_error_rate, _, _, _, _, _, phi, phi_desired,
        rotation_error, directions, S_force, S_position, gram, factor, solved, _, _, _, _,
        rotation_scratch,
    ) = step_views(vectors, matrices, n, m, l)  # fmt: skip
    F_d, _, _, x_d, x_d_rate, _, _, _, _ = reference_views(references, row, l, m, n)
    for i in range(l):
        force_error[i] = force[i] - F_d[i]
    task_error_into(
        x, x_d, rows, posture_views(settings, n)[2][LOG_ERROR], phi, phi_desired,
        rotation_error, rotation_scratch, position_error,
    )  # fmt: skip
    for i in range(m):
        position_error_rate[i] = xdot[i] - x_d_rate[i]
    force_selection_into(K_hat, directions, S_force, S_position, gram, factor, solved)


@kernel(inline=True)
def joint_torque_into(J, q, v, M, references, row, integral, settings, vectors, matrices, tau):
    """τ = Jᵀ F_task + τ_model + N τ_0 from the step buffers, then ∫F̃ += F̃ Δt."""
    m, n = J.shape
    l = integral.size
    (
        force_error, _, _, task_force, model_torque, posture, tau_0, _, _, _, _, _, _, _, _,
        _, _, J_M_inv, J_bar, pair, factor, _,
    ) = step_views(vectors, matrices, n, m, l)  # fmt: skip
    _, _, _, _, _, _, q_d, q_d_rate, _ = reference_views(references, row, l, m, n)
    posture_torque_into(
        J, M, q, v, q_d, q_d_rate, settings, tau_0, J_M_inv, J_bar, pair, factor, posture
    )
    for j in range(n):
        total = 0.0
        for i in range(m):
            total += J[i, j] * task_force[i]
        tau[j] = (total + model_torque[j]) + posture[j]
    advance_integral(integral, force_error, posture_views(settings, n)[2][PERIOD])


class TaskSpaceParams(ControllerParams):
    """Posture parameters shared by the task-space baselines (redundant arms only).

    For n > m joints the posture torque τ_0 = K_q (q_d − q) + D_q (q̇_d − q̇) acts through the
    null-space projector N = I − Jᵀ J̄ᵀ: ``null_space: dynamic`` (default) uses the
    dynamically consistent J̄ = M̂⁻¹Jᵀ(J M̂⁻¹ Jᵀ)⁻¹, ``kinematic`` uses J̄ = J⁺ (then N = J⁻).
    ``posture_stiffness`` K_q [N·m/rad] and ``posture_damping`` D_q [N·m·s/rad], one value
    or one per joint; left out, K_q = m_j ω_p², D_q = 2 m_j ω_p (critically damped joint j
    of inertia m_j = 1/(M̂⁻¹)_jj at q0, ω_p = POSITION_BANDWIDTH_RATIO ω_b inside the sampled
    bound; :mod:`~afsmc_pin.controllers.model_gains`). For n = m (the paper's arm) the null
    space is empty and N = 0.
    """

    posture_stiffness: Gain | None = pydantic.Field(None, description="[N·m/rad]")
    posture_damping: Gain | None = pydantic.Field(None, description="[N·m·s/rad]")
    null_space: Literal["dynamic", "kinematic"] = "dynamic"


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


class TaskSpaceStep(NamedTuple):
    """What the controller computed at one control instant (for the log).

    Attributes
    ----------
    feedback : x, ẋ, F and the estimated model's state.
    force_error : F̃ = F − F_d [N], shape (l,).
    task_force : commanded force at the task frame F_task [N], shape (m,).
    posture_torque : null-space posture torque N τ_0 [N·m], shape (n,).
    """

    feedback: Feedback
    force_error: np.ndarray
    task_force: np.ndarray
    posture_torque: np.ndarray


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

    τ = Jᵀ F_task + τ_model + N τ_0 (see :class:`TaskSpaceParams`); a subclass gives
    F_task (:meth:`task_force`) and may change τ_model (:meth:`model_compensation`, Ĝ by
    default). The force-error integral ∫F̃ dt is advanced after the torque, by explicit
    Euler at the control period.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : posture gains and null-space kind.
    """

    #: scalars of the law after its two task-axis gains (:func:`law_views`), per task axis
    #: and in all: ``LAW_SCALARS + LAW_SCALARS_PER_AXIS * m``
    LAW_SCALARS = 0
    LAW_SCALARS_PER_AXIS = 0
    #: the model terms τ_model needs at every step (:meth:`RobotState.prefetch`)
    MODEL_TERMS: frozenset[str] = frozenset({"G"})

    def __init__(self, context: ControllerContext, params: TaskSpaceParams) -> None:
        super().__init__(context)
        params = type(self).with_model_gains(params, context)
        self.params = params
        n, m, l = self.robot.nq, self.task.m, context.references.force.size
        law_scalars = self.LAW_SCALARS + self.LAW_SCALARS_PER_AXIS * m
        law_size = 2 * m + law_scalars
        #: every float buffer of the controller (:func:`task_space_workspace`)
        self.workspace = new_workspace(task_space_workspace_size(n, m, l, law_size))
        (
            feedback_workspace, self.step_vectors, integral, law_gains, settings, self._tau,
            state_workspace, self.step_matrices, table, _,
        ) = task_space_workspace(self.workspace, n, m, l, law_size)  # fmt: skip
        #: K_q, D_q and the scalar settings (module constants), read by the kernels
        self.settings = settings
        self.posture_stiffness, self.posture_damping, scalars = posture_views(self.settings, n)
        self.posture_stiffness[:] = gain_vector(
            params.posture_stiffness, n, "controller.posture_stiffness"
        )
        self.posture_damping[:] = gain_vector(
            params.posture_damping, n, "controller.posture_damping"
        )
        dynamic = params.null_space == "dynamic"
        scalars[PERIOD], scalars[DYNAMIC_NULL_SPACE] = self.period, float(dynamic)
        scalars[LOG_ERROR] = float(self.task.uses_log_error)
        #: the law's two task-axis gains and its scalars (:func:`law_views`), set by a subclass
        self.law_gains = law_gains
        self.force_error_integral = integral
        self.feedback = Feedback(
            self.robot, self.task, context.environment, context.sensing, feedback_workspace,
            state_workspace,
        )  # fmt: skip
        self.references = ReferenceGrid(context.references, self.period, table)
        state = self.feedback.state
        state.prefetch(self.MODEL_TERMS | ({"M"} if dynamic and n > m else set()))
        views = step_views(self.step_vectors, self.step_matrices, n, m, l)
        #: sizes, support columns, task rows (:func:`~afsmc_pin.controllers.feedback.index_views`)
        self.indices = self.feedback.indices(law_scalars)
        M, C, G, _ = state.dynamics_views
        joint_jacobians, frame_translation, frame_rotation, _ = state.pinocchio_views
        self._update_state, self._grid_row = state.update, self.references.row
        #: what :attr:`measured_step` reads after the row and K̂
        self._measured_arguments = (self.workspace, self.indices, M, C, G)
        #: the arrays of :attr:`step_on_fixed_surface` after (q, v, wrench, row), or None when
        #: the measurement must come first (online estimates, curved surfaces, a measured x)
        self._fixed_surface_arguments = None if not self.feedback.directions_fixed else (
            self.workspace, self.indices, joint_jacobians, frame_translation, frame_rotation, M,
            C, G,
        )  # fmt: skip
        self._step = TaskSpaceStep(self.feedback, views[0], views[3], views[5])
        self.last: TaskSpaceStep | None = None
        #: the model's joint friction at the measured q̇, added to τ, or None
        self.friction_compensation = friction_compensation(
            self.robot, params.friction_compensation, self._friction_velocity(context)
        )

    def _friction_velocity(self, context: ControllerContext) -> float | np.ndarray:
        """v_s,j = max(``friction_velocity``, 2 F̂_c,j / d_j) per joint.

        d_j = (Jᵀ D_x J)_jj (+ D_q,j on a redundant arm) at q0: the compensation's slope at
        rest F̂_c/v_s is then at most half the law's joint damping; a joint the law does not
        damp (d_j = 0) gets no Coulomb compensation (v_s = ∞)
        (:mod:`~afsmc_pin.controllers.friction_compensation`).
        """
        params = self.params
        if not params.friction_compensation:
            return params.friction_velocity
        start = start_model(context)
        damping = np.diag(start.J.T @ self.task_damping(start) @ start.J).copy()
        if start.J.shape[1] > start.J.shape[0]:
            damping += gain_vector(params.posture_damping, damping.size, "posture_damping")
        coulomb = self.robot.joint_friction.coulomb
        floor = np.divide(2.0 * coulomb, damping, out=np.full(damping.size, np.inf),
                          where=damping > 0)  # fmt: skip
        return np.maximum(params.friction_velocity, np.where(coulomb > 0, floor, 0.0))

    @abstractmethod
    def task_damping(self, start: StartModel) -> np.ndarray:
        """The law's task-space damping D_x at q0 [N·s/m], (m, m) (friction compensation)."""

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
        """τ = Jᵀ F_task + τ_model + N τ_0, then ∫F̃ += F̃ Δt: one kernel after the measurement.

        The subclass's :attr:`step` (the kernels of :meth:`task_force`,
        :meth:`model_compensation` and :meth:`posture_torque`); the returned torque is the
        controller's buffer, overwritten by the next call.
        """
        if self._fixed_surface_arguments is not None:  # d̂, K̂ fixed: one kernel measures too
            self._update_state(q, v, False)
            self.step_on_fixed_surface(
                q, v, force_world, self._grid_row(t), *self._fixed_surface_arguments
            )
        else:
            feedback = self.feedback.measure(q, v, force_world, measured_task)
            self.measured_step(self._grid_row(t), feedback.K_hat, *self._measured_arguments)
        self.last = self._step
        if self.friction_compensation is not None:  # at the measured q̇
            self.friction_compensation.add(self.feedback.state.v, self._tau)
        return self._tau

    @staticmethod
    @abstractmethod
    def step_on_fixed_surface(*arrays: Any) -> None:
        """The compiled measurement and step of the law (see :func:`measure_task_space`).

        Arguments: q, q̇, F̄, the reference row, the workspace, the index array, Pinocchio's
        joint Jacobians, frame translation and rotation, M, C, G.
        """

    @staticmethod
    @abstractmethod
    def measured_step(*arrays: Any) -> None:
        """The compiled step of the law after a measurement made in Python.

        Arguments: the reference row, K̂, the workspace, the index array, M, C, G
        (see :func:`measured_task_space`).
        """

    @abstractmethod
    def task_force(
        self,
        feedback: Feedback,
        force_reference: ReferenceSample,
        position_reference: ReferenceSample,
        force_error: np.ndarray,
    ) -> np.ndarray:
        """Force to exert at the task frame F_task [N], shape (m,).

        Parameters
        ----------
        feedback : x, ẋ, K̂, F of this step.
        force_reference : F_d and its rates [N].
        position_reference : x_d and its rates [m].
        force_error : F̃ = F − F_d [N], shape (l,).
        """

    def model_compensation(self, state: RobotState) -> np.ndarray:
        """Gravity compensation Ĝ(q) from the estimated model [N·m], shape (n,)."""
        return state.G

    def posture_torque(self, state: RobotState, posture_reference: ReferenceSample) -> np.ndarray:
        """N τ_0 with τ_0 = K_q (q_d − q) + D_q (q̇_d − q̇) [N·m]; zero when n = m.

        New arrays, from the step's kernel :func:`posture_torque_into`.
        """
        J = state.J
        m, n = J.shape
        dynamic = self.params.null_space == "dynamic" and n > m
        M = state.M if dynamic else np.zeros((n, n))
        out = np.empty(n)
        posture_torque_into(
            J, M, state.q, state.v, np.asarray(posture_reference.value, dtype=float),
            np.asarray(posture_reference.rate, dtype=float), self.settings, np.empty(n),
            np.empty((m, n)), np.empty((n, m)), np.empty((m, 2 * m)), np.empty((n, n)), out,
        )  # fmt: skip
        return out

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
