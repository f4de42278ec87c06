"""A push on the robot: an external wrench at a frame for a while."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin
import pydantic

from afsmc_pin.exceptions import AmbiguousFrame, ConfigError, FrameNotFound
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.simulation.event import EVENTS, Disturbance, EventTiming

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@EVENTS.register("push")
class Push(Disturbance):
    """An external wrench (``force`` [N], ``torque`` [N·m], world axes) at ``frame``.

    The plant feels τ_ext = Jᵀ(q) [f; m] with the world-aligned Jacobian of the frame (the
    robot's task frame by default), evaluated at each control instant and held over the
    control period like the commanded torque.
    """

    class Params(EventTiming):
        """Timing (``duration`` required), the wrench and the frame."""

        duration: float = pydantic.Field(gt=0, allow_inf_nan=False, description="[s]")
        force: tuple[float, float, float] = pydantic.Field(description="[N], world axes")
        torque: tuple[float, float, float] = pydantic.Field(
            (0.0, 0.0, 0.0), description="[N·m], world axes"
        )
        frame: str | None = pydantic.Field(None, description="default: the task frame")

    params: Params

    def bind(self, robot: RobotModel, default_frame: str, key: str) -> None:
        """Attach the true robot and resolve the frame; an unknown frame lists the known ones."""
        frame = self.params.frame or default_frame
        try:
            self.frame_id = robot.frame_id(frame)
        except (FrameNotFound, AmbiguousFrame) as error:
            raise ConfigError(f"{key}.frame", str(error)) from None
        self.robot = robot
        self._data = robot.model.createData()
        self.wrench = np.concatenate([self.params.force, self.params.torque])

    def joint_torque(self, q: np.ndarray) -> np.ndarray:
        """τ_ext = Jᵀ(q) [f; m] [N·m], shape (n,)."""
        model, data = self.robot.model, self._data
        configuration = self.robot.configuration(q)
        J = pin.computeFrameJacobian(model, data, configuration, self.frame_id, _LWA)
        return J.T @ self.wrench

    def record(self) -> dict[str, Any]:
        """The logged record; ``frame`` resolved."""
        return {**super().record(), "frame": self.robot.model.frames[self.frame_id].name}
