"""What every controller derives from one measurement: x, ẋ, the force directions and F."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from afsmc_pin.controllers.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.sensing import SensingOptions, TaskMeasurement
from afsmc_pin.exceptions import DimensionError
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.robot_state import RobotState
from afsmc_pin.robot.task_space import TaskSpace


class Feedback(NamedTuple):
    """The controller's view of the task at one control instant.

    Shapes: n joints, m task coordinates, l force directions.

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

    state: RobotState
    position_world: np.ndarray
    x: np.ndarray
    xdot: np.ndarray
    force_direction_world: np.ndarray
    K_hat: np.ndarray
    force: np.ndarray
    wrench_world: np.ndarray


def measure_feedback(
    robot: RobotModel,
    task: TaskSpace,
    environment: EnvironmentEstimate,
    sensing: SensingOptions,
    q: np.ndarray,
    v: np.ndarray,
    measured_wrench: np.ndarray,
    measured_task: TaskMeasurement | None = None,
) -> Feedback:
    """Build the :class:`RobotState` of the estimated model and read x, ẋ, K̂ and F.

    x and ẋ come from forward kinematics of the estimated model (``sensing.position ==
    'estimated_fk'``) or from the external measurement (``'measured'``); the environment
    estimate first observes (x, ẋ, F̄_measured) (an online estimate learns from it, once per
    control step); K̂ and d̂ come from the estimate at that position; F = d̂ · F̄_measured.

    Parameters
    ----------
    robot, task : the controller's estimated robot model and its task space.
    environment : the controller's estimated surface and stiffness.
    sensing : how x is obtained.
    q : measured joint positions [rad], shape (n,).
    v : measured joint velocities [rad/s], shape (n,).
    measured_wrench : force the end effector exerts on the environment, world [N], (3,).
    measured_task : external measurement of the task frame (``sensing.position ==
        'measured'``).
    """
    state = RobotState(robot, task, q, v)
    if sensing.position == "measured":
        if measured_task is None:
            raise DimensionError("sensing.position is 'measured' but no task measurement was given")
        # The external measurement gives the frame's position; orientation rows (if any)
        # keep the estimated model's forward kinematics.
        position_world = np.asarray(measured_task.position_world, dtype=float)
        x = task.coordinates(position_world, state.rotation_world)
        linear = np.asarray(measured_task.velocity_world, dtype=float)
        xdot = task.from_world(np.concatenate([linear, state.angular_velocity_world]))
    else:
        position_world, x, xdot = state.position_world, state.x, state.xdot
        linear = state.velocity_world
    wrench = np.array(measured_wrench, dtype=float)
    environment.observe(position_world, linear, wrench)
    directions = environment.force_directions(position_world, task)
    force = directions.direction_world @ wrench
    return Feedback(
        state, position_world, x, xdot, directions.direction_world, directions.K_hat, force, wrench
    )
