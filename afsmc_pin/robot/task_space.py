"""Task space: the controlled frame and which of its six world-aligned coordinates form x.

Coordinates (world frame, the rows of a world-aligned twist [linear; angular]):

- ``x, y, z``: position of the frame origin [m]; their rate is the linear velocity [m/s].
- ``rx, ry, rz``: orientation as the rotation vector φ = log₃(R R_oᵀ) [rad] of the frame's
  rotation R relative to the *orientation origin* R_o (the frame's orientation at the
  initial configuration ``initial.q`` in an experiment; identity if none is given). Their rate is
  the world angular velocity ω [rad/s] and their Jacobian rows are the angular rows of the
  world-aligned frame Jacobian.

An orientation reference is a rotation vector in the same coordinates: R_d = exp₃(φ_d) R_o,
so φ_d = 0 holds the initial orientation. Its rate is read as the world angular velocity ω_d
(exact when the reference turns about a fixed axis, e.g. ``ry`` of a planar arm).

The task error (:meth:`TaskSpace.error`, :func:`task_error`) is x − x_d on position rows. On
orientation rows it is the SO(3) log of R R_dᵀ (world frame) when all three of ``rx, ry, rz``
are selected; with a subset the unselected rotation components are unknown and the
selected components of φ − φ_d are used (exact while the rotation stays about those axes).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from afsmc_pin.compiled import kernel
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.so3 import rotation_error_into, rotation_vector_into

#: Coordinate names and their row in a 6D world-aligned twist [linear; angular].
AXIS_ROWS = {"x": 0, "y": 1, "z": 2, "rx": 3, "ry": 4, "rz": 5}
POSITION_AXES = ("x", "y", "z")
ORIENTATION_AXES = ("rx", "ry", "rz")


def task_error(axes: Sequence[str], x: np.ndarray, x_desired: np.ndarray) -> np.ndarray:
    """Task error x̃ for coordinates named ``axes``; rows of shape (..., m).

    Position rows: x − x_d [m]. Orientation rows [rad]: log₃(exp₃(φ) exp₃(φ_d)ᵀ) when all
    of ``rx, ry, rz`` are selected, else φ − φ_d (see the module docstring).

    Parameters
    ----------
    axes : task coordinate names, length m.
    x : task coordinates, shape (m,) or (N, m).
    x_desired : desired task coordinates, same shape as ``x``.
    """
    x = np.asarray(x, dtype=float)
    x_desired = np.asarray(x_desired, dtype=float)
    error = x - x_desired
    columns = rotation_columns(axes)
    if columns is None:
        return error
    phi = np.ascontiguousarray(x[..., columns].reshape(-1, 3))
    phi_desired = np.ascontiguousarray(x_desired[..., columns].reshape(-1, 3))
    rotation_error = np.empty_like(phi)
    scratch = np.empty((3, 9))
    for row in range(len(phi)):
        rotation_error_into(phi[row], phi_desired[row], scratch, rotation_error[row])
    error[..., columns] = rotation_error.reshape(error[..., columns].shape)
    return error


def rotation_columns(axes: Sequence[str]) -> list[int] | None:
    """Columns of ``rx, ry, rz`` in ``axes`` when all three are selected, else None.

    Only then is the orientation error the SO(3) log; otherwise it is x − x_d on every row.
    """
    columns = [list(axes).index(axis) for axis in ORIENTATION_AXES if axis in axes]
    return columns if len(columns) == 3 else None


@kernel(inline=True)
def task_error_into(x, x_d, rows, log_error, phi, phi_desired, rotation_error, scratch, out):
    """x̃ = x − x_d, on the orientation rows of a full orientation task the SO(3) log.

    The kernel form of :meth:`TaskSpace.error`, which every controller's step uses;
    ``phi``, ``phi_desired``, ``rotation_error`` (3 each) and ``scratch`` (3, 9) are scratch.
    """
    m = x.size
    for i in range(m):
        out[i] = x[i] - x_d[i]
    if log_error != 0.0:
        for i in range(m):
            if rows[i] >= 3:
                phi[rows[i] - 3], phi_desired[rows[i] - 3] = x[i], x_d[i]
        rotation_error_into(phi, phi_desired, scratch, rotation_error)
        for i in range(m):
            if rows[i] >= 3:
                out[i] = rotation_error[rows[i] - 3]


class TaskSpace:
    """The task frame and the task axes: x ∈ R^m are selected world coordinates of the frame.

    Parameters
    ----------
    robot : the robot model the frame belongs to.
    frame : name of the task frame (the end effector / tool tip).
    axes : selected coordinates among ``x, y, z, rx, ry, rz`` (see the module docstring).
    orientation_origin : R_o, the rotation the orientation coordinates are measured from,
        shape (3, 3); identity if None.
    frame_type : the frame's type (``body``, ``joint``...) where several frames share its
        name (see :meth:`RobotModel.frame_id`).
    """

    def __init__(
        self,
        robot: RobotModel,
        frame: str,
        axes: Sequence[str],
        orientation_origin: np.ndarray | None = None,
        frame_type: str | None = None,
    ) -> None:
        axes = list(axes)
        if not axes:
            raise ConfigError("robot.task_axes", "at least one task axis is needed")
        for axis in axes:
            if axis not in AXIS_ROWS:
                raise ConfigError(
                    "robot.task_axes",
                    f"'{axis}' is not a task axis (allowed: {', '.join(AXIS_ROWS)})",
                )
        if len(set(axes)) != len(axes):
            raise ConfigError("robot.task_axes", f"axes {axes} repeat an axis")
        if len(axes) > robot.nq:
            raise ConfigError(
                "robot.task_axes",
                f"{len(axes)} task axes exceed the robot's {robot.nq} joints",
            )
        self.frame = frame
        self.frame_type = frame_type
        self.frame_id = robot.frame_id(frame, frame_type)
        self.axes = tuple(axes)
        self.rows = np.array([AXIS_ROWS[axis] for axis in axes], dtype=int)
        self.has_orientation = any(axis in ORIENTATION_AXES for axis in axes)
        #: whether the orientation error is the SO(3) log (all of rx, ry, rz selected)
        self.uses_log_error = rotation_columns(axes) is not None
        #: task rows that select a linear (position) coordinate, for 3D world vectors
        self._linear = self.rows < 3
        self._linear_rows = self.rows[self._linear]
        origin = np.eye(3) if orientation_origin is None else np.array(orientation_origin)
        if origin.shape != (3, 3) or not np.allclose(origin @ origin.T, np.eye(3), atol=1e-9):
            raise ConfigError(
                "robot.task_axes", f"orientation origin {origin.tolist()} is not a rotation"
            )
        self.orientation_origin = origin

    @classmethod
    def at_configuration(
        cls,
        robot: RobotModel,
        frame: str,
        axes: Sequence[str],
        q: np.ndarray,
        frame_type: str | None = None,
    ) -> TaskSpace:
        """Task space whose orientation origin is the frame's orientation at ``q`` [rad]."""
        frame_id = robot.frame_id(frame, frame_type)
        configuration = robot.configuration(np.asarray(q, dtype=float))
        pin.framesForwardKinematics(robot.model, robot.data, configuration)
        rotation = np.array(robot.data.oMf[frame_id].rotation)
        return cls(robot, frame, axes, rotation, frame_type)

    @property
    def m(self) -> int:
        """Number of task coordinates m."""
        return len(self.axes)

    def coordinates(self, position_world: np.ndarray, rotation_world: np.ndarray) -> np.ndarray:
        """Task coordinates x of a frame pose: position [m] and rotation vector [rad], (m,)."""
        pose = np.empty(6)
        pose[:3] = position_world
        if self.has_orientation:
            pose[3:] = self.rotation_vector(rotation_world)
        else:
            pose[3:] = 0.0
        return pose[self.rows]

    def rotation_vector(self, rotation_world: np.ndarray) -> np.ndarray:
        """φ = log₃(R R_oᵀ) of a frame orientation R [rad], shape (3,) (module docstring)."""
        out = np.empty(3)
        rotation = np.ascontiguousarray(rotation_world, dtype=float)
        rotation_vector_into(rotation, self.orientation_origin, np.empty((3, 3)), out)
        return out

    def from_world(self, vector_world: np.ndarray) -> np.ndarray:
        """Select the task coordinates of a world vector.

        ``vector_world`` is 6D [linear; angular] (a twist), or 3D linear (a force direction,
        a velocity) whose angular part is zero.
        """
        vector_world = np.asarray(vector_world)
        if vector_world.shape == (3,):
            selected = np.zeros(self.m, dtype=vector_world.dtype)
            selected[self._linear] = vector_world[self._linear_rows]
            return selected
        if vector_world.shape[-1] == 3:
            vector_world = np.concatenate(
                [vector_world, np.zeros((*vector_world.shape[:-1], 3))], axis=-1
            )
        return vector_world[..., self.rows]

    def error(self, x: np.ndarray, x_desired: np.ndarray) -> np.ndarray:
        """Task error x̃ [m, rad], shape (m,): the one definition every controller uses.

        Position rows x − x_d; orientation rows from the SO(3) log (see :func:`task_error`).
        """
        if not self.uses_log_error:  # every row is x − x_d (see task_error)
            return np.asarray(x, dtype=float) - np.asarray(x_desired, dtype=float)
        return task_error(self.axes, x, x_desired)

    def to_world(self, vector_task: np.ndarray) -> np.ndarray:
        """Embed the position rows of task coordinates into a world 3D vector.

        Unselected entries are zero; orientation rows are dropped.
        """
        world = np.zeros(6)
        world[self.rows] = vector_task
        return world[:3]
