"""What every controller derives from one measurement: x, ẋ, the force directions and F."""

from __future__ import annotations

import numpy as np

from afsmc_pin.controllers.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.sensing import SensingOptions, TaskMeasurement
from afsmc_pin.exceptions import DimensionError
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.robot_state import RobotState
from afsmc_pin.robot.task_space import TaskSpace


class Feedback:
    """The controller's view of the task at one control instant, refilled by :meth:`measure`.

    One object per controller: its arrays are overwritten at the next measurement (copy
    what you keep). Shapes: n joints, m task coordinates, l force directions.

    x and ẋ come from forward kinematics of the estimated model (``sensing.position ==
    'estimated_fk'``) or from the external measurement (``'measured'``); the environment
    estimate first observes (x, ẋ, F̄_measured) (an online estimate learns from it, once per
    control step); K̂ and d̂ come from the estimate at that position; F = d̂ · F̄_measured.

    Parameters
    ----------
    robot, task : the controller's estimated robot model and its task space.
    environment : the controller's estimated surface and stiffness.
    sensing : how x is obtained.

    Attributes
    ----------
    state : kinematics and dynamics of the controller's *estimated* model at the measured
        (q, q̇).
    position_world : task frame position the controller believes [m], shape (3,).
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
    ) -> None:
        self.task = task
        self.environment = environment
        self.sensing = sensing
        zeros = np.zeros(robot.nq)
        self.state = RobotState(robot, task, zeros, zeros)
        self.wrench_world = np.zeros(3)
        self.force = np.zeros(1)
        self._measured_position = sensing.position == "measured"
        self._use_state_kinematics()

    def _use_state_kinematics(self) -> None:
        state = self.state
        self.position_world, self.x, self.xdot = state.position_world, state.x, state.xdot
        self.velocity_world = state.velocity_world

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
        state.update(q, v)
        if self._measured_position:
            if measured_task is None:
                raise DimensionError(
                    "sensing.position is 'measured' but no task measurement was given"
                )
            # The external measurement gives the frame's position; orientation rows (if any)
            # keep the estimated model's forward kinematics.
            self.position_world = np.asarray(measured_task.position_world, dtype=float)
            self.x = self.task.coordinates(self.position_world, state.rotation_world)
            self.velocity_world = np.asarray(measured_task.velocity_world, dtype=float)
            self.xdot = self.task.from_world(
                np.concatenate([self.velocity_world, state.angular_velocity_world])
            )
        wrench = self.wrench_world
        wrench[:] = measured_wrench
        environment = self.environment
        environment.observe(self.position_world, self.velocity_world, wrench)
        directions = environment.force_directions(self.position_world, self.task)
        self.force_direction_world, self.K_hat = directions.direction_world, directions.K_hat
        np.dot(self.force_direction_world, wrench, out=self.force)
        return self

