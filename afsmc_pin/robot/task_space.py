"""Task space: the controlled frame and which of its world-aligned coordinates form x."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot.robot_model import RobotModel

#: Coordinate names and their row in a 6D world-aligned twist [linear; angular].
AXIS_ROWS = {"x": 0, "y": 1, "z": 2, "rx": 3, "ry": 4, "rz": 5}
POSITION_AXES = ("x", "y", "z")


class TaskSpace:
    """The task frame and the task axes: x ∈ R^m are the selected world coordinates.

    Parameters
    ----------
    robot : the robot model the frame belongs to.
    frame : name of the task frame (the end effector / tool tip).
    axes : selected coordinates among ``x, y, z`` (world-aligned position of the frame).
    """

    def __init__(self, robot: RobotModel, frame: str, axes: Sequence[str]) -> None:
        axes = list(axes)
        if not axes:
            raise ConfigError("robot.task_axes", "at least one task axis is needed")
        for axis in axes:
            if axis not in AXIS_ROWS:
                raise ConfigError(
                    "robot.task_axes",
                    f"'{axis}' is not a task axis (allowed: {', '.join(AXIS_ROWS)})",
                )
            if axis not in POSITION_AXES:
                raise ConfigError(
                    "robot.task_axes",
                    f"orientation axis '{axis}' is not supported yet (allowed: x, y, z)",
                )
        if len(set(axes)) != len(axes):
            raise ConfigError("robot.task_axes", f"axes {axes} repeat an axis")
        if len(axes) > robot.nq:
            raise ConfigError(
                "robot.task_axes",
                f"{len(axes)} task axes exceed the robot's {robot.nq} joints",
            )
        self.frame = frame
        self.frame_id = robot.frame_id(frame)
        self.axes = tuple(axes)
        self.rows = np.array([AXIS_ROWS[axis] for axis in axes], dtype=int)

    @property
    def m(self) -> int:
        """Number of task coordinates m."""
        return len(self.axes)

    def from_world(self, vector_world: np.ndarray) -> np.ndarray:
        """Select the task coordinates of a world 3D (or 6D) vector."""
        return np.asarray(vector_world)[self.rows]

    def error(self, x: np.ndarray, x_desired: np.ndarray) -> np.ndarray:
        """Task error x̃ = x − x_d [m], shape (m,).

        Every controller computes task errors here, so that coordinates which are not a
        vector space (orientation) have one definition of their error.
        """
        return np.asarray(x) - np.asarray(x_desired)

    def to_world(self, vector_task: np.ndarray) -> np.ndarray:
        """Embed task coordinates into a world 3D vector (other entries zero)."""
        world = np.zeros(3)
        world[self.rows] = vector_task
        return world
