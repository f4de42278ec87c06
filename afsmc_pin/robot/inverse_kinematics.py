"""Task-space inverse kinematics, used to place the arm at a given task position at t = 0."""

from __future__ import annotations

import numpy as np

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.robot_state import RobotState
from afsmc_pin.robot.task_space import TaskSpace


def solve_position_ik(
    robot: RobotModel,
    task: TaskSpace,
    target: np.ndarray,
    q_seed: np.ndarray,
    tolerance: float = 1e-12,
    max_iterations: int = 200,
    damping: float = 1e-6,
) -> np.ndarray:
    """Joint positions q near ``q_seed`` with task coordinates x(q) = ``target``.

    Damped least squares (Levenberg-Marquardt) on the task coordinates only (orientation rows
    through the SO(3) log of :meth:`TaskSpace.error`); for a redundant arm the null-space
    motion is kept small by starting from the seed.

    Parameters
    ----------
    robot : robot model.
    task : task frame and axes.
    target : desired task coordinates [m, rad], shape (m,).
    q_seed : initial guess [rad], shape (n,).
    tolerance : stop when ||x(q) − target|| is below this [m].
    max_iterations : iteration budget.
    damping : Levenberg-Marquardt damping [m^2].
    """
    q = np.array(q_seed, dtype=float)
    target = np.asarray(target, dtype=float)
    zeros = np.zeros(robot.nq)
    for _ in range(max_iterations):
        state = RobotState(robot, task, q, zeros)
        error = task.error(state.x, target)
        if np.linalg.norm(error) < tolerance:
            return q
        J = state.J
        q = q - J.T @ np.linalg.solve(J @ J.T + damping * np.eye(task.m), error)
    raise ConfigError(
        "initial.task_position",
        f"no configuration reaches {target.tolist()} from q = {np.asarray(q_seed).tolist()} "
        f"(residual {np.linalg.norm(error):.3g} m)",
    )
