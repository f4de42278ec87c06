"""Base of the classical task-space baselines: τ = Jᵀ F_task + model compensation + posture."""

from __future__ import annotations

from abc import abstractmethod
from typing import Any, Literal, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.controllers.controller import Controller, ControllerContext, ControllerParams
from afsmc_pin.controllers.decomposition import damped_pseudo_inverse
from afsmc_pin.controllers.feedback import Feedback
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.model_gains import (
    POSITION_BANDWIDTH_RATIO,
    sampled_rate_limit,
    start_model,
)
from afsmc_pin.controllers.sensing import TaskMeasurement
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.references.reference_grid import ReferenceGrid
from afsmc_pin.robot.robot_state import RobotState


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
    """Unit directions and the projectors K⁺K̂, K⁻ of a full-row-rank K̂ (l, m)."""
    directions = K_hat / np.linalg.norm(K_hat, axis=1, keepdims=True)
    S_force = directions.T @ np.linalg.solve(directions @ directions.T, directions)
    return ForceSelection(directions, S_force, np.eye(K_hat.shape[1]) - S_force)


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

    def __init__(self, context: ControllerContext, params: TaskSpaceParams) -> None:
        super().__init__(context)
        params = type(self).with_model_gains(params, context)
        self.params = params
        n = self.robot.nq
        self.posture_stiffness = gain_vector(
            params.posture_stiffness, n, "controller.posture_stiffness"
        )
        self.posture_damping = gain_vector(params.posture_damping, n, "controller.posture_damping")
        self.force_error_integral = np.zeros(context.references.force.size)
        self.feedback = Feedback(self.robot, self.task, context.environment, context.sensing)
        self.references = ReferenceGrid(context.references, self.period)
        self.last: TaskSpaceStep | None = None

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

    def compute_torque(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        measured_wrench: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """τ = Jᵀ F_task + τ_model + N τ_0, then ∫F̃ += F̃ Δt."""
        feedback = self.feedback.measure(q, v, measured_wrench, measured_task)
        force_ref, position_ref, posture_ref = self.references.samples(self.references.row(t))
        force_error = feedback.force - force_ref.value
        task_force = self.task_force(feedback, force_ref, position_ref, force_error)
        state = feedback.state
        posture = self.posture_torque(state, posture_ref)
        tau = state.J.T @ task_force + self.model_compensation(state) + posture
        self.force_error_integral = self.force_error_integral + force_error * self.period
        self.last = TaskSpaceStep(feedback, force_error, task_force, posture)
        return tau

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
        """N τ_0 with τ_0 = K_q (q_d − q) + D_q (q̇_d − q̇) [N·m]; zero when n = m."""
        J = state.J
        n, m = J.shape[1], J.shape[0]
        if n == m:
            return np.zeros(n)
        tau_0 = self.posture_stiffness * (posture_reference.value - state.q) + (
            self.posture_damping * (posture_reference.rate - state.v)
        )
        if self.params.null_space == "dynamic":
            M_inv_Jt = np.linalg.solve(state.M, J.T)
            # J̄ᵀ = (J M⁻¹ Jᵀ)⁻¹ J M⁻¹, the dynamically consistent inverse (Khatib).
            J_bar_T = np.linalg.solve(J @ M_inv_Jt, M_inv_Jt.T)
        else:
            J_bar_T = damped_pseudo_inverse(J).T  # N = I − Jᵀ J⁺ᵀ = J⁻ᵀ
        return tau_0 - J.T @ (J_bar_T @ tau_0)

    def reset(self) -> None:
        """Zero the force-error integral."""
        self.force_error_integral = np.zeros(self.context.references.force.size)
        self.last = None

    def diagnostics(self) -> dict[str, np.ndarray]:
        """The controller's x, ∫F̃, F_task and the posture torque of the last step."""
        if self.last is None:
            return {}
        return {
            "x_hat": self.last.feedback.x,
            "force_error_integral": self.force_error_integral.copy(),
            "task_force": self.last.task_force,
            "posture_torque": self.last.posture_torque,
        }
