"""Cartesian impedance control with a force feed-forward and an integral force loop."""

from __future__ import annotations

import numpy as np
import pydantic

from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.feedback import Feedback
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.task_space_controller import (
    TaskSpaceController,
    TaskSpaceParams,
    force_selection,
)
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.robot.robot_state import RobotState


class ImpedanceParams(TaskSpaceParams):
    """Gains of the impedance baseline (our choice, tuned on the paper's arm).

    ``stiffness`` K [N/m], default 3000, and ``damping`` D [N·s/m], default 800, one value or
    one per task axis, act on every task axis, the constrained one included (the surface
    lies between x_d and the arm, so the spring and the force loop act in parallel);
    ``force_ki`` [1/s], default 2, is the gain of the integral force loop that removes the
    spring's share of the contact force. The gains are the lowest force overshoot among
    those that settle (±2 %) within 2 s, on grids K ∈ {1000, 3000} × D ∈ {400, 800} ×
    force_ki ∈ {5, 20} and K = 3000 × D ∈ {800, 1600, 3200} × force_ki ∈ {2, 5}, nominal
    case at 1 ms (`afsmc-pin sweep`): 9.3 % overshoot, settled at 1.58 s (force_ki = 5
    settles in 0.99 s with 42 % overshoot). Posture gains: see :class:`TaskSpaceParams`.
    """

    stiffness: Gain = pydantic.Field(3000.0, description="[N/m]")
    damping: Gain = pydantic.Field(800.0, description="[N·s/m]")
    force_ki: float = pydantic.Field(2.0, ge=0, description="[1/s]")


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

    def __init__(self, context: ControllerContext, params: ImpedanceParams) -> None:
        m = context.task.m
        self.stiffness = gain_vector(params.stiffness, m, "controller.stiffness")
        self.damping = gain_vector(params.damping, m, "controller.damping")
        super().__init__(context, params)
        self.params: ImpedanceParams = params

    def task_force(
        self,
        feedback: Feedback,
        force_reference: ReferenceSample,
        position_reference: ReferenceSample,
        force_error: np.ndarray,
    ) -> np.ndarray:
        """F_task of the impedance law with force feed-forward and integral [N], shape (m,)."""
        selection = force_selection(feedback.K_hat)
        position_error = self.task.error(feedback.x, position_reference.value)
        position_error_rate = feedback.xdot - position_reference.rate
        force_command = force_reference.value - self.params.force_ki * self.force_error_integral
        return (
            -(self.stiffness * position_error + self.damping * position_error_rate)
            + selection.directions.T @ force_command
        )

    def model_compensation(self, state: RobotState) -> np.ndarray:
        """Ĝ(q) + Ĉ(q, q̇) q̇ from the estimated model [N·m], shape (n,)."""
        return state.G + state.C @ state.v
