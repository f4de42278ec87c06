"""One RobotState per control step: kinematics and dynamics computed once and handed on."""

from __future__ import annotations

from functools import cached_property

import numpy as np
import pinocchio as pin

from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.task_space import TaskSpace

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class RobotState:
    """Kinematics and dynamics of a robot at (q, v), each computed at most once.

    Kinematics (x, ẋ, J, J̇q̇) are computed on construction; J̇, M, C, G on first access.
    All arrays are copies: later Pinocchio calls on the same data do not change them.

    Parameters
    ----------
    robot : the robot model (its Pinocchio data is used as scratch space).
    task : task frame and axes.
    q : joint angles [rad] or positions [m], shape (n,).
    v : joint velocities [rad/s or m/s], shape (n,).
    """

    def __init__(self, robot: RobotModel, task: TaskSpace, q: np.ndarray, v: np.ndarray) -> None:
        self.robot = robot
        self.task = task
        self.q = np.array(q, dtype=float)
        self.v = np.array(v, dtype=float)
        self.q.flags.writeable = False
        self.v.flags.writeable = False
        model, data = robot.model, robot.data
        #: Pinocchio's configuration vector of q (continuous joints as cos/sin)
        self.configuration = robot.configuration(self.q)
        pin.forwardKinematics(model, data, self.configuration, self.v, np.zeros(model.nv))
        pin.computeJointJacobians(model, data)
        placement = pin.updateFramePlacement(model, data, task.frame_id)
        #: world position of the task frame [m]
        self.position_world = np.array(placement.translation)
        #: world orientation of the task frame
        self.rotation_world = np.array(placement.rotation)
        #: frame Jacobian, world-aligned [linear; angular], shape (6, n)
        self.jacobian_world_aligned = pin.getFrameJacobian(model, data, task.frame_id, _LWA)
        #: world-aligned twist of the frame [linear m/s; angular rad/s], shape (6,)
        self.twist_world = np.array(pin.getFrameVelocity(model, data, task.frame_id, _LWA).vector)
        #: world-aligned linear velocity of the frame origin [m/s]
        self.velocity_world = self.twist_world[:3]
        #: world angular velocity of the frame ω [rad/s]
        self.angular_velocity_world = self.twist_world[3:]
        #: world-aligned J̇ q̇ of the frame [linear m/s^2; angular rad/s^2], shape (6,)
        self.jdot_v_world_aligned = np.array(
            pin.getFrameClassicalAcceleration(model, data, task.frame_id, _LWA).vector
        )
        #: world-aligned J̇ q̇ of the frame origin [m/s^2]
        self.jdot_v_world = self.jdot_v_world_aligned[:3]
        #: angular part of J̇ q̇, world frame [rad/s^2]
        self.angular_jdot_v_world = self.jdot_v_world_aligned[3:]

    # Task-space quantities (eq. 2 and eq. 9).
    @cached_property
    def x(self) -> np.ndarray:
        """Task coordinates x [m, rad], shape (m,) (orientation rows: see :mod:`task_space`)."""
        return self.task.coordinates(self.position_world, self.rotation_world)

    @cached_property
    def xdot(self) -> np.ndarray:
        """Task velocity ẋ = J q̇ [m/s, rad/s], shape (m,) (eq. 2); ω on orientation rows."""
        return self.task.from_world(self.twist_world)

    @cached_property
    def J(self) -> np.ndarray:
        """Task Jacobian J [m/rad; -], shape (m, n): world-aligned linear and angular rows."""
        return self.jacobian_world_aligned[self.task.rows]

    @cached_property
    def Jdot_v(self) -> np.ndarray:
        """Drift term J̇ q̇ [m/s^2, rad/s^2], shape (m,) (eq. 9)."""
        return self.task.from_world(self.jdot_v_world_aligned)

    @cached_property
    def jacobian_rate_world_aligned(self) -> np.ndarray:
        """Time derivative J̇ of :attr:`jacobian_world_aligned` at (q, q̇) [1/s], shape (6, n)."""
        model, data = self.robot.model, self.robot.data
        pin.computeJointJacobiansTimeVariation(model, data, self.configuration, self.v)
        return np.array(pin.getFrameJacobianTimeVariation(model, data, self.task.frame_id, _LWA))

    @cached_property
    def Jdot(self) -> np.ndarray:
        """Time derivative of the task Jacobian J̇ [m/(rad·s)], shape (m, n)."""
        return self.jacobian_rate_world_aligned[self.task.rows]

    # Joint-space dynamics of eq. (1).
    @cached_property
    def M(self) -> np.ndarray:
        """Joint-space inertia matrix M(q) [kg·m^2], shape (n, n), symmetric."""
        M = np.array(pin.crba(self.robot.model, self.robot.data, self.configuration))
        return np.triu(M) + np.triu(M, 1).T

    @cached_property
    def C(self) -> np.ndarray:
        """Coriolis matrix C(q, q̇) with Ṁ − 2C skew-symmetric [kg·m^2/s], shape (n, n)."""
        return np.array(
            pin.computeCoriolisMatrix(self.robot.model, self.robot.data, self.configuration, self.v)
        )

    @cached_property
    def G(self) -> np.ndarray:
        """Generalized gravity G(q) [N·m], shape (n,)."""
        return np.array(
            pin.computeGeneralizedGravity(self.robot.model, self.robot.data, self.configuration)
        )
