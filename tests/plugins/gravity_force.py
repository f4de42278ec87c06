"""A controller of one's own: gravity compensation, joint damping and a constant push along d̂.

τ = Ĝ(q) − D q̇ + J_linᵀ d̂ F_d(t): the estimated model holds the arm, the damping settles
it, and the task frame pushes the reference force into the estimated surface (open loop:
no force feedback, so F reaches F_d only as far as the model is right). The example of
``docs/developer/adding_a_controller.md``; ``tests/test_adding_a_controller.py`` runs it.
"""

from __future__ import annotations

import numpy as np
import pydantic

from afsmc_pin.controllers import Controller, ControllerContext, ControllerParams, Feedback


class GravityForceParams(ControllerParams):
    """The law's one gain (``period`` and ``bandwidth`` come with every controller)."""

    damping: float = pydantic.Field(5.0, ge=0, description="joint damping D [N·m·s/rad]")


class GravityForce(Controller):
    """τ = Ĝ(q) − D q̇ + J_linᵀ d̂ F_d(t), in Python (module docstring).

    Parameters
    ----------
    context : the controller's estimated models, references, period and sensing.
    params : the joint damping.
    """

    Params = GravityForceParams

    def __init__(self, context: ControllerContext, params: GravityForceParams) -> None:
        super().__init__(context)
        self.params = params
        #: x, ẋ, d̂, K̂, F and the estimated model's state at each measurement
        self.feedback = Feedback(self.robot, self.task, context.environment, context.sensing)
        self.tau = np.zeros(self.robot.nq)

    def control_step(self, t, q, v, force_world, measured_task=None):
        """One period: measure, then the law into :attr:`tau` (returned, overwritten next call)."""
        feedback = self.feedback.measure(q, v, force_world, measured_task)
        state = feedback.state
        F_d = self.context.references.force.sample(t).value  # (l,) [N]
        push = feedback.force_direction_world.T @ F_d  # d̂ F_d, world [N]
        self.tau[:] = state.G - self.params.damping * state.v
        self.tau += state.jacobian_world_aligned[:3].T @ push
        return self.tau

    def reset(self) -> None:
        """Nothing of its own to reset."""
        super().reset()

    def diagnostics(self) -> dict[str, np.ndarray]:
        """The controller's own x of the last step (logged as ``ctrl_x_hat``)."""
        return {"x_hat": self.feedback.x}
