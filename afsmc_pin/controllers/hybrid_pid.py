"""Hybrid force/position control with selection matrices (Raibert and Craig, 1981)."""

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


class HybridPIDParams(TaskSpaceParams):
    """Gains of the hybrid force/position baseline (our choice, tuned on the paper's arm).

    Force loop along the constrained direction d̂: ``force_kp`` [-], default 5; ``force_ki``
    [1/s], default 5; ``force_damping`` c_F [N·s/m], default 600 (active damping along d̂,
    needed against a stiff surface). Position loop on the free directions:
    ``position_stiffness`` K_P [N/m], default 2000, and ``position_damping`` K_D [N·s/m],
    default 300, one value or one per task axis. The force gains are the lowest force
    overshoot among those that settle (±2 %) within 2 s, on a grid force_kp ∈ {0.2, 1, 3,
    5} × force_ki ∈ {5, 10} × c_F ∈ {400, 600, 1200}, nominal case at 1 ms (`afsmc-pin
    sweep`): 6.7 % overshoot, settled at 0.88 s. Posture gains: see
    :class:`TaskSpaceParams`.
    """

    force_kp: float = pydantic.Field(5.0, ge=0, description="[-]")
    force_ki: float = pydantic.Field(5.0, ge=0, description="[1/s]")
    force_damping: float = pydantic.Field(600.0, ge=0, description="[N·s/m]")
    position_stiffness: Gain = pydantic.Field(2000.0, description="[N/m]")
    position_damping: Gain = pydantic.Field(300.0, description="[N·s/m]")


@CONTROLLERS.register("hybrid_pid")
class HybridPID(TaskSpaceController):
    """PI on force along d̂, PD on position along the free directions, through Jᵀ.

    With the selection matrices S_F = K⁺K̂ and S_x = I − S_F = K⁻ of the estimated K̂, the
    unit force direction d̂ (task coordinates) and F̃ = F − F_d:

        F_task = d̂ᵀ (F_d − k_pF F̃ − k_iF ∫F̃ dt) − c_F S_F ẋ + S_x (−K_P x̃ − K_D x̃̇)
        τ = Jᵀ F_task + Ĝ + N τ_0,

    with Ĝ from the estimated model and N τ_0 the null-space posture term of redundant
    arms. x̃ = x − x_d comes from ``task.error``.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : force and position gains.
    """

    Params = HybridPIDParams

    def __init__(self, context: ControllerContext, params: HybridPIDParams) -> None:
        m = context.task.m
        self.position_stiffness = gain_vector(
            params.position_stiffness, m, "controller.position_stiffness"
        )
        self.position_damping = gain_vector(
            params.position_damping, m, "controller.position_damping"
        )
        super().__init__(context, params)
        self.params: HybridPIDParams = params

    def task_force(
        self,
        feedback: Feedback,
        force_reference: ReferenceSample,
        position_reference: ReferenceSample,
        force_error: np.ndarray,
    ) -> np.ndarray:
        """F_task of the selection-matrix law [N], shape (m,)."""
        p = self.params
        selection = force_selection(feedback.K_hat)
        integral = self.force_error_integral
        force_command = force_reference.value - p.force_kp * force_error - p.force_ki * integral
        position_error = self.task.error(feedback.x, position_reference.value)
        position_error_rate = feedback.xdot - position_reference.rate
        position_command = -(
            self.position_stiffness * position_error + self.position_damping * position_error_rate
        )
        return (
            selection.directions.T @ force_command
            - p.force_damping * (selection.S_force @ feedback.xdot)
            + selection.S_position @ position_command
        )
