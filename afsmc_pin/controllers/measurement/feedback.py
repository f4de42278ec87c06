"""What every controller derives from one measurement: x, ẋ, the force directions and F."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from afsmc_pin.compiled import kernel, layout
from afsmc_pin.controllers.estimation.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.measurement.sensing import SensingOptions, TaskMeasurement
from afsmc_pin.exceptions import DimensionError
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.robot_state import (
    RobotState,
    frame_kinematics,
    kinematics_views,
    state_parts,
)
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.workspace import Dims, carve, copy_vector, layout_size


class FeedbackBuffers(NamedTuple):
    """The layout of a feedback's buffers (:func:`~afsmc_pin.workspace.carve`).

    d̂ and K̂ are copies of the estimate's where they cannot change
    (:attr:`Feedback.directions_fixed`).
    """

    position_world: Any = "3"
    velocity_world: Any = "3"
    x: Any = "m"
    xdot: Any = "m"
    wrench_world: Any = "3"
    force: Any = "l"
    direction: Any = ("l", "3")
    K_hat: Any = ("l", "m")


#: Entries before the support columns in an index array (:func:`index_views`).
INDEX_HEADER = 6


class Indices(NamedTuple):
    """The integers a step kernel needs (:func:`index_views`)."""

    dims: Dims
    columns: Any
    rows: Any
    measure: Any  # 1 where the step kernel measures (d̂, K̂ known before the measurement)


@layout
def index_views(indices):
    """The :class:`~afsmc_pin.workspace.Dims`, support columns and task rows of an index array.

    One int64 array (:meth:`Feedback.indices`): n, m, l, the number of support columns, the
    controller's own size (its number of fuzzy rules, say), whether the step kernel measures,
    the columns, the rows.
    """
    n, m, l, count = indices[0], indices[1], indices[2], indices[3]
    start = INDEX_HEADER + count
    return Indices(
        Dims(n, m, l, indices[4]), indices[INDEX_HEADER:start], indices[start : start + m],
        indices[5],
    )  # fmt: skip


class StateViews(NamedTuple):
    """What a step kernel reads of the robot state's buffers (:func:`state_views`)."""

    q: Any
    v: Any
    J: Any
    jacobian_world: Any
    kinematics: Any
    kinematic_matrices: Any
    rate_matrices: Any
    orientation_origin: Any


@layout
def state_views(state, n, m):
    """The robot state's buffers in its workspace part, by name (:func:`state_parts`)."""
    kinematics, kinematic_matrices, rate_matrices, orientation_origin, _ = state_parts(
        state, 0, n, m
    )
    views = kinematics_views(kinematics, kinematic_matrices, n, m)
    return StateViews(
        views.q, views.v, views.J, views.jacobian_world, kinematics, kinematic_matrices,
        rate_matrices, orientation_origin,
    )  # fmt: skip


@kernel(inline=True)
def project_force(direction, wrench, force):
    """F = d̂ · F̄: the measured force along each unit direction into the material (l,)."""
    for i in range(direction.shape[0]):
        force[i] = (
            direction[i, 0] * wrench[0] + direction[i, 1] * wrench[1] + direction[i, 2] * wrench[2]
        )


@kernel(inline=True)
def measure_on_fixed_surface(
    feedback, kinematics, kinematic_matrices, q, v, joint_jacobians, frame_translation,
    frame_rotation, columns, rows, orientation_origin, measured_wrench,
):  # fmt: skip
    """A whole measurement when d̂ is known before it.

    The estimated model's kinematics (:func:`frame_kinematics`), x and ẋ from them, the
    wrench and F = d̂ · F̄, into the :class:`FeedbackBuffers` ``feedback``.
    """
    frame_kinematics(
        kinematics, kinematic_matrices, q, v, joint_jacobians, frame_translation,
        frame_rotation, columns, rows, orientation_origin,
    )  # fmt: skip
    fk = kinematics_views(kinematics, kinematic_matrices, q.size, rows.size)
    copy_vector(feedback.position_world, fk.position)
    copy_vector(feedback.velocity_world, fk.twist[0:3])
    copy_vector(feedback.x, fk.x)
    copy_vector(feedback.xdot, fk.xdot)
    copy_vector(feedback.wrench_world, measured_wrench)
    project_force(feedback.direction, feedback.wrench_world, feedback.force)


class Feedback:
    """The controller's view of the task at one control instant, refilled by :meth:`measure`.

    One object per controller: its arrays are views of one buffer that the next measurement
    overwrites (copy what you keep). Shapes: n joints, m task coordinates, l force
    directions.

    x and ẋ come from forward kinematics of the estimated model (``sensing.position ==
    'estimated_fk'``) or from the external measurement (``'measured'``); the environment
    estimate first observes (x, ẋ, F̄_measured) (an online estimate learns from it, once per
    control step); K̂ and d̂ come from the estimate at that position; F = d̂ · F̄_measured.
    When d̂ cannot change (fixed beliefs about a flat surface, FK sensing) the measurement
    is one kernel, :func:`measure_on_fixed_surface`.

    Parameters
    ----------
    robot, task : the controller's estimated robot model and its task space.
    environment : the controller's estimated surface and stiffness.
    sensing : how x is obtained.
    buffers : the views of :class:`FeedbackBuffers` (a part of a controller's workspace), or
        None for buffers of its own.
    state_workspace : the same for its robot state
        (:func:`~afsmc_pin.robot.robot_state.state_parts`).

    Attributes
    ----------
    state : kinematics and dynamics of the controller's *estimated* model at the measured
        (q, q̇).
    position_world : task frame position the controller believes [m], shape (3,).
    velocity_world : its linear velocity [m/s], shape (3,).
    x : task coordinates [m], shape (m,).
    xdot : task velocity [m/s], shape (m,).
    force_direction_world : unit force directions d̂ into the material, world frame, (l, 3).
    K_hat : stiffness estimate K̂ = k̂ d̂ᵀ in task coordinates [N/m], shape (l, m) (eq. 4).
    force : measured force along d̂ [N], shape (l,).
    wrench_world : the measured force on the environment, world frame [N], shape (3,).
    """

    def __init__(
        self,
        robot: RobotModel,
        task: TaskSpace,
        environment: EnvironmentEstimate,
        sensing: SensingOptions,
        buffers: FeedbackBuffers | None = None,
        state_workspace: np.ndarray | None = None,
    ) -> None:
        self.task = task
        self.environment = environment
        self.sensing = sensing
        zeros = np.zeros(robot.nq)
        self.state = RobotState(robot, task, zeros, zeros, state_workspace)
        directions = environment.force_directions(self.state.position_world, task)
        m, l = task.m, directions.K_hat.shape[0]
        dims = Dims(robot.nq, m, l)
        if buffers is None:
            buffers = carve(FeedbackBuffers, np.zeros(layout_size(FeedbackBuffers, dims)), 0, dims)[
                0
            ]
        #: the feedback's buffers (:class:`FeedbackBuffers`)
        self.buffers = buffers
        buffers.direction[:], buffers.K_hat[:] = directions.direction_world, directions.K_hat
        self.force_direction_world, self.K_hat = buffers.direction, buffers.K_hat
        self.position_world, self.velocity_world = buffers.position_world, buffers.velocity_world
        self.x, self.xdot, self.wrench_world = buffers.x, buffers.xdot, buffers.wrench_world
        self.force = buffers.force
        self._measured_position = sensing.position == "measured"
        #: whether d̂ and K̂ are the same at every measurement (one kernel measures)
        self.directions_fixed = not self._measured_position and (
            environment.force_directions(self.state.position_world, task) is directions
        )

    def indices(self, own_size: int = 0, measure: bool = False) -> np.ndarray:
        """The int64 array of :func:`index_views`: sizes, support columns, task rows.

        ``measure``: the step kernel measures (:func:`measure_on_fixed_surface`) before its law.
        """
        state, rows = self.state, self.task.rows
        n, m, l = state.robot.nq, rows.size, self.K_hat.shape[0]
        header = [n, m, l, state.columns.size, own_size, int(measure)]
        return np.array([*header, *state.columns, *rows], dtype=np.int64)

    def measure(
        self,
        q: np.ndarray,
        v: np.ndarray,
        measured_wrench: np.ndarray,
        measured_task: TaskMeasurement | None = None,
    ) -> Feedback:
        """Update every attribute from one measurement; returns ``self``.

        Parameters
        ----------
        q : measured joint positions [rad], shape (n,).
        v : measured joint velocities [rad/s], shape (n,).
        measured_wrench : force the end effector exerts on the environment, world [N], (3,).
        measured_task : external measurement of the task frame (``sensing.position ==
            'measured'``).
        """
        state = self.state
        if self.directions_fixed:
            state.update(q, v, kinematics=False)  # the kernel below does the kinematics
            measure_on_fixed_surface(
                self.buffers, state.vectors, state.matrices, q, v, *state.pinocchio_views,
                self.task.rows, state.orientation_origin, measured_wrench,
            )  # fmt: skip
            return self
        state.update(q, v)
        if self._measured_position:
            if measured_task is None:
                raise DimensionError(
                    "sensing.position is 'measured' but no task measurement was given"
                )
            # The external measurement gives the frame's position; orientation rows (if any)
            # keep the estimated model's forward kinematics.
            self.position_world[:] = measured_task.position_world
            self.x[:] = self.task.coordinates(self.position_world, state.rotation_world)
            self.velocity_world[:] = measured_task.velocity_world
            self.xdot[:] = self.task.from_world(
                np.concatenate([self.velocity_world, state.angular_velocity_world])
            )
        else:
            self.position_world[:] = state.position_world
            self.velocity_world[:] = state.velocity_world
            self.x[:] = state.x
            self.xdot[:] = state.xdot
        wrench = self.wrench_world
        wrench[:] = measured_wrench
        environment = self.environment
        environment.observe(self.position_world, self.velocity_world, wrench)
        directions = environment.force_directions(self.position_world, self.task)
        self.force_direction_world, self.K_hat = directions.direction_world, directions.K_hat
        project_force(self.force_direction_world, wrench, self.force)
        return self
