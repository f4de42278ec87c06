"""Robot models: URDF loading, task space, per-step state, estimated models."""

from afsmc_pin.robot.estimated_model import estimated_robot, scale_urdf
from afsmc_pin.robot.inverse_kinematics import solve_position_ik
from afsmc_pin.robot.robot_model import RobotModel, RobotSource
from afsmc_pin.robot.robot_state import RobotState
from afsmc_pin.robot.task_space import TaskSpace

__all__ = [
    "RobotModel",
    "RobotSource",
    "RobotState",
    "TaskSpace",
    "estimated_robot",
    "scale_urdf",
    "solve_position_ik",
]
