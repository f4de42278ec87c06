"""What every controller derives from one measurement: x, ẋ, the force directions and F."""

from __future__ import annotations

import numpy as np

from afsmc_pin.compiled import (
    copy_vector,
    kernel,
    layout,
    matrix_part,
    own_workspace,
    vector_part,
)
from afsmc_pin.controllers.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.sensing import SensingOptions, TaskMeasurement
from afsmc_pin.exceptions import DimensionError
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.robot_state import RobotState, frame_kinematics, kinematics_views
from afsmc_pin.robot.task_space import TaskSpace


@layout
def feedback_views(vectors, m):
    """The named arrays of a feedback buffer of ``9 + 2m + l`` floats (:class:`Feedback`).

    Position (3), linear velocity (3), x (m), ẋ (m), measured wrench (3) and F (the rest).
    """
    return (
        vectors[0:3],
        vectors[3:6],
        vectors[6 : 6 + m],
        vectors[6 + m : 6 + 2 * m],
        vectors[6 + 2 * m : 9 + 2 * m],
        vectors[9 + 2 * m :],
    )


@layout
def feedback_size(m, l):
    """Floats of a feedback's buffers (:func:`feedback_parts`), m task axes, l forces."""
    return 9 + 2 * m + l + 3 * l + l * m


@layout
def feedback_parts(workspace, start, m, l):
    """A feedback's buffers in a workspace from ``start``, and the offset after them.

    Its vector buffer (:func:`feedback_views`), d̂ (l, 3) and K̂ (l, m) (copies of the
    estimate's where they cannot change, :attr:`Feedback.directions_fixed`).
    """
    vectors, at = vector_part(workspace, start, 9 + 2 * m + l)
    direction, at = matrix_part(workspace, at, l, 3)
    K_hat, at = matrix_part(workspace, at, l, m)
    return vectors, direction, K_hat, at


#: Entries before the support columns in an index array (:func:`index_views`).
INDEX_HEADER = 5


@layout
def index_views(indices):
    """n, m, l, a controller's own size, the frame's support columns and the task rows.

    The integers a step kernel needs, in one int64 array (:meth:`Feedback.indices`): n, m,
    l, the number of support columns, the controller's own size (its number of fuzzy rules,
    say), the columns, the rows.
    """
    n, m, l, count = indices[0], indices[1], indices[2], indices[3]
    start = INDEX_HEADER + count
    return n, m, l, indices[4], indices[INDEX_HEADER:start], indices[start : start + m]


@kernel(inline=True)
def project_force(direction, wrench, force):
    """F = d̂ · F̄: the measured force along each unit direction into the material (l,)."""
    for i in range(direction.shape[0]):
        force[i] = (
            direction[i, 0] * wrench[0] + direction[i, 1] * wrench[1] + direction[i, 2] * wrench[2]
        )


@kernel(inline=True)
def measure_on_fixed_surface(
    vectors, kinematics, kinematic_matrices, q, v, joint_jacobians, frame_translation,
    frame_rotation, columns, rows, orientation_origin, measured_wrench, direction,
):  # fmt: skip
    """A whole measurement when d̂ is known before it.

    The estimated model's kinematics (:func:`frame_kinematics`), x and ẋ from them, the
    wrench and F = d̂ · F̄.
    """
    frame_kinematics(
        kinematics, kinematic_matrices, q, v, joint_jacobians, frame_translation,
        frame_rotation, columns, rows, orientation_origin,
    )  # fmt: skip
    m = rows.size
    _, _, position_fk, _, twist, x_fk, xdot_fk, _, _, _, _ = kinematics_views(
        kinematics, kinematic_matrices, q.size, m
    )
    position, velocity, x, xdot, wrench, force = feedback_views(vectors, m)
    copy_vector(position, position_fk)
    copy_vector(velocity, twist[0:3])
    copy_vector(x, x_fk)
    copy_vector(xdot, xdot_fk)
    copy_vector(wrench, measured_wrench)
    project_force(direction, wrench, force)


@layout
def measured_views(vectors, kinematics, kinematic_matrices, n, m):
    """What a step kernel reads of a measurement, as views of its two buffers.

    The state's q, q̇, J and the feedback's x, ẋ, wrench and F.
    """
    own_q, own_v, _, _, _, _, _, _, _, _, J = kinematics_views(kinematics, kinematic_matrices, n, m)
    _, _, x, xdot, wrench, force = feedback_views(vectors, m)
    return own_q, own_v, J, x, xdot, wrench, force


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
    workspace : ``feedback_size(m, l)`` floats to hold the feedback's buffers
        (:func:`feedback_parts`), or None for an array of its own.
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
        workspace: np.ndarray | None = None,
        state_workspace: np.ndarray | None = None,
    ) -> None:
        self.task = task
        self.environment = environment
        self.sensing = sensing
        zeros = np.zeros(robot.nq)
        self.state = RobotState(robot, task, zeros, zeros, state_workspace)
        directions = environment.force_directions(self.state.position_world, task)
        m, l = task.m, directions.K_hat.shape[0]
        workspace = own_workspace(workspace, feedback_size(m, l), "a feedback")
        #: the feedback buffer (:func:`feedback_views`), d̂ and K̂ (:func:`feedback_parts`)
        self.workspace = workspace
        self.vectors, direction, K_hat, _ = feedback_parts(workspace, 0, m, l)
        direction[:], K_hat[:] = directions.direction_world, directions.K_hat
        self.force_direction_world, self.K_hat = direction, K_hat
        (
            self.position_world, self.velocity_world, self.x, self.xdot, self.wrench_world,
            self.force,
        ) = feedback_views(self.vectors, m)  # fmt: skip
        self._measured_position = sensing.position == "measured"
        #: whether d̂ and K̂ are the same at every measurement (one kernel measures)
        self.directions_fixed = not self._measured_position and (
            environment.force_directions(self.state.position_world, task) is directions
        )

    def indices(self, own_size: int = 0) -> np.ndarray:
        """The int64 array of :func:`index_views`: sizes, support columns, task rows."""
        state, rows = self.state, self.task.rows
        n, m, l = state.robot.nq, rows.size, self.K_hat.shape[0]
        header = [n, m, l, state.columns.size, own_size]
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
                self.vectors, state.vectors, state.matrices, q, v, *state.pinocchio_views,
                self.task.rows, state.orientation_origin, measured_wrench,
                self.force_direction_world,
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
