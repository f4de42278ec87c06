"""One RobotState per controller: kinematics and dynamics at (q, v), computed once per step.

The state owns its arrays (buffers made once); :meth:`RobotState.update` refills them in
place at a new (q, q̇), so a control loop allocates nothing per step. Kinematics (x, ẋ, J)
come from two Pinocchio calls (joint Jacobians with forward kinematics, the frame
placement) and one compiled kernel, :func:`frame_kinematics`; J̇q̇, J̇, M, C and G are
computed on first access after an update. A controller whose every step needs M, C, G or J̇
asks for them once (:meth:`RobotState.prefetch`): each update then makes those Pinocchio
calls, and its kernels read Pinocchio's arrays through :attr:`RobotState.dynamics_views`
(J̇ by :func:`frame_jacobian_rate`).
"""

from __future__ import annotations

from collections.abc import Callable, Set
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from afsmc_pin.compiled import kernel, layout
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.so3 import rotation_vector_into
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.workspace import (
    copy_matrix,
    copy_vector,
    fill_vector,
    matrix_part,
    own_workspace,
    vector_part,
)

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class Kinematics(NamedTuple):
    """The named views of a kinematics buffer pair (:func:`kinematics_views`)."""

    q: Any
    v: Any
    position: Any
    rotation_vector: Any
    twist: Any
    x: Any
    xdot: Any
    rotation: Any
    scratch: Any
    jacobian_world: Any
    J: Any


class JacobianRates(NamedTuple):
    """J̇ world-aligned (6, n) and of the task rows (m, n) (:func:`rate_views`)."""

    world: Any
    task: Any


@layout
def kinematics_views(vectors, matrices, n, m):
    """The named arrays of a kinematics buffer pair of n joints and m task coordinates.

    Returns q (n), v (n), position (3), rotation vector (3), world-aligned twist (6), x (m),
    ẋ (m) — views of ``vectors`` (``2n + 12 + 2m`` floats) — and rotation (3, 3), a scratch
    (3, 3), world-aligned frame Jacobian (6, n), task Jacobian J (m, n) — views of
    ``matrices`` (6, 6 + 2n). The same function lays the buffers out for Python
    (:class:`RobotState`) and for the kernels.
    """
    a = 2 * n + 12
    return Kinematics(
        vectors[0:n],
        vectors[n : 2 * n],
        vectors[2 * n : 2 * n + 3],
        vectors[2 * n + 3 : 2 * n + 6],
        vectors[2 * n + 6 : a],
        vectors[a : a + m],
        vectors[a + m : a + 2 * m],
        matrices[0:3, 0:3],
        matrices[0:3, 3:6],
        matrices[:, 6 : 6 + n],
        matrices[0:m, 6 + n : 6 + 2 * n],
    )


@layout
def state_size(n, m):
    """Floats of a robot state's buffers (:func:`state_parts`) for n joints, m task axes."""
    return (2 * n + 12 + 2 * m) + 6 * (6 + 2 * n) + 6 * 2 * n + 9


@layout
def state_parts(workspace, start, n, m):
    """A robot state's buffers in a workspace from ``start``, and the offset after them.

    The kinematics vectors and matrices (:func:`kinematics_views`), J̇ (:func:`rate_views`)
    and R_o of the orientation coordinates (3, 3), ``state_size(n, m)`` floats in all.
    """
    vectors, at = vector_part(workspace, start, 2 * n + 12 + 2 * m)
    matrices, at = matrix_part(workspace, at, 6, 6 + 2 * n)
    rate_matrices, at = matrix_part(workspace, at, 6, 2 * n)
    orientation_origin, at = matrix_part(workspace, at, 3, 3)
    return vectors, matrices, rate_matrices, orientation_origin, at


@kernel(inline=True)
def frame_kinematics(
    vectors,
    matrices,
    q,
    v,
    joint_jacobians,
    frame_translation,
    frame_rotation,
    columns,
    rows,
    orientation_origin,
):
    """Fill a kinematics buffer from Pinocchio's joint Jacobians and frame placement.

    The world-aligned Jacobian of a frame at world position p, from the world joint
    Jacobians [v_O; ω] (the velocity of the point at the world origin and the angular
    velocity per joint): J_lin = v_O − p × ω on the columns of the joints that move the
    frame, J_ang = ω (eq. 2: ẋ = J q̇). The task rows are then selected: J, x (position,
    and the rotation vector φ = log₃(R R_oᵀ) on orientation rows), ẋ = J q̇.

    Parameters
    ----------
    vectors, matrices : kinematics buffers (:func:`kinematics_views`).
    q, v : joint angles [rad] and velocities [rad/s], copied into the buffer.
    joint_jacobians : Pinocchio's ``data.J`` after ``computeJointJacobians``, (6, n).
    frame_translation, frame_rotation : the frame's world placement (``data.oMf``).
    columns : velocity indices of the joints that move the frame.
    rows : task rows of the 6 world-aligned coordinates [x, y, z, rx, ry, rz].
    orientation_origin : R_o of the orientation coordinates (3, 3).
    """
    n, m = q.size, rows.size
    q_out, v_out, position, rotation_vector, twist, x, xdot, rotation, scratch, jacobian, J = (
        kinematics_views(vectors, matrices, n, m)
    )
    copy_vector(q_out, q)
    copy_vector(v_out, v)
    copy_vector(position, frame_translation)
    copy_matrix(rotation, frame_rotation)
    for i in range(m):
        if rows[i] >= 3:  # an orientation coordinate
            rotation_vector_into(rotation, orientation_origin, scratch, rotation_vector)
            break
    for row in range(6):
        fill_vector(jacobian[row], 0.0)
    for column in columns:
        linear = joint_jacobians[0:3, column]
        angular = joint_jacobians[3:6, column]
        jacobian[0, column] = linear[0] - (position[1] * angular[2] - position[2] * angular[1])
        jacobian[1, column] = linear[1] - (position[2] * angular[0] - position[0] * angular[2])
        jacobian[2, column] = linear[2] - (position[0] * angular[1] - position[1] * angular[0])
        for k in range(3):
            jacobian[3 + k, column] = angular[k]
    for row in range(6):
        total = 0.0
        for column in range(n):
            total += jacobian[row, column] * v[column]
        twist[row] = total
    for i in range(m):
        row = rows[i]
        copy_vector(J[i], jacobian[row])
        x[i] = position[row] if row < 3 else rotation_vector[row - 3]
        xdot[i] = twist[row]


@layout
def rate_views(matrices, m):
    """J̇ world-aligned (6, n) and J̇ of the task rows (m, n): views of a (6, 2n) buffer."""
    n = matrices.shape[1] // 2
    return JacobianRates(matrices[:, 0:n], matrices[0:m, n : 2 * n])


@kernel(inline=True)
def frame_jacobian_rate(
    rate_matrices, kinematics, kinematic_matrices, joint_jacobians, joint_jacobian_rates,
    columns, rows,
):  # fmt: skip
    """J̇ of the frame, world-aligned and on the task rows, into ``rate_matrices``.

    The time derivative of the columns of :func:`frame_kinematics`: with Pinocchio's
    ``data.dJ`` = d/dt [v_O; ω] per joint (after ``computeCoriolisMatrix`` or
    ``computeJointJacobiansTimeVariation``), the frame's position p and velocity ṗ,
    J̇_lin = v̇_O − ṗ × ω − p × ω̇ and J̇_ang = ω̇ (what ``getFrameJacobianTimeVariation``
    gives in LOCAL_WORLD_ALIGNED).

    Parameters
    ----------
    rate_matrices : J̇ buffer (:func:`rate_views`), (6, 2n).
    kinematics, kinematic_matrices : kinematics buffers filled at the same (q, q̇)
        (:func:`kinematics_views`).
    joint_jacobians, joint_jacobian_rates : Pinocchio's ``data.J`` and ``data.dJ``, (6, n).
    columns, rows : the frame's support columns and the task rows.
    """
    n, m = joint_jacobians.shape[1], rows.size
    _, _, position, _, twist, _, _, _, _, _, _ = kinematics_views(
        kinematics, kinematic_matrices, n, m
    )
    rate, task_rate = rate_views(rate_matrices, m)
    for row in range(6):
        fill_vector(rate[row], 0.0)
    for column in columns:
        angular = joint_jacobians[3:6, column]
        linear_rate = joint_jacobian_rates[0:3, column]
        angular_rate = joint_jacobian_rates[3:6, column]
        rate[0, column] = (
            linear_rate[0]
            - (twist[1] * angular[2] - twist[2] * angular[1])
            - (position[1] * angular_rate[2] - position[2] * angular_rate[1])
        )
        rate[1, column] = (
            linear_rate[1]
            - (twist[2] * angular[0] - twist[0] * angular[2])
            - (position[2] * angular_rate[0] - position[0] * angular_rate[2])
        )
        rate[2, column] = (
            linear_rate[2]
            - (twist[0] * angular[1] - twist[1] * angular[0])
            - (position[0] * angular_rate[1] - position[1] * angular_rate[0])
        )
        for k in range(3):
            rate[3 + k, column] = angular_rate[k]
    for i in range(m):
        copy_vector(task_rate[i], rate[rows[i]])


@kernel
def jacobian_rate_into(
    rate_matrices, kinematics, kinematic_matrices, joint_jacobians, joint_jacobian_rates,
    columns, rows,
):  # fmt: skip
    """:func:`frame_jacobian_rate` called from Python."""
    frame_jacobian_rate(
        rate_matrices, kinematics, kinematic_matrices, joint_jacobians, joint_jacobian_rates,
        columns, rows,
    )  # fmt: skip


def frame_columns(model: pin.Model, frame_id: int) -> np.ndarray:
    """Velocity indices of the joints that move frame ``frame_id`` (its support)."""
    parent = model.frames[frame_id].parentJoint
    columns = [
        model.joints[joint].idx_v + k
        for joint in model.supports[parent]
        if joint > 0
        for k in range(model.joints[joint].nv)
    ]
    return np.array(sorted(columns), dtype=np.int64)


class RobotState:
    """Kinematics and dynamics of a robot at (q, v), each computed at most once per update.

    Kinematics (x, ẋ, J) are computed by :meth:`update` (and on construction); J̇q̇, J̇, M,
    C, G on first access after it. The arrays are the state's own buffers: the next
    :meth:`update` overwrites them (copy what you keep); Pinocchio's data is only scratch.

    Parameters
    ----------
    robot : the robot model (its Pinocchio data is used as scratch space).
    task : task frame and axes.
    q : joint angles [rad] or positions [m], shape (n,).
    v : joint velocities [rad/s or m/s], shape (n,).
    workspace : ``state_size(n, m)`` floats to hold the state's buffers (a part of a
        controller's workspace, :func:`state_parts`), or None for arrays of its own.
    """

    def __init__(
        self,
        robot: RobotModel,
        task: TaskSpace,
        q: np.ndarray,
        v: np.ndarray,
        workspace: np.ndarray | None = None,
    ) -> None:
        self.robot = robot
        self.task = task
        model, data = robot.model, robot.data
        n, m = robot.nq, task.m
        workspace = own_workspace(workspace, state_size(n, m), "a robot state")
        #: the kinematics buffers (:func:`kinematics_views`), J̇ (:func:`rate_views`) and R_o
        #: as parts of one array (:func:`state_parts`)
        self.workspace = workspace
        self.vectors, self.matrices, self.rate_matrices, self.orientation_origin, _ = state_parts(
            workspace, 0, n, m
        )
        self.orientation_origin[:] = task.orientation_origin
        (
            self.q,
            self.v,
            self.position_world,
            self._rotation_vector,
            self.twist_world,
            self.x,
            self.xdot,
            self.rotation_world,
            _,
            self.jacobian_world_aligned,
            self.J,
        ) = kinematics_views(self.vectors, self.matrices, n, m)
        # Left writeable: numba dispatches read-only arrays at twice the cost (measured).
        #: world-aligned linear velocity of the frame origin [m/s] (a view of the twist)
        self.velocity_world = self.twist_world[:3]
        #: world angular velocity of the frame ω [rad/s]
        self.angular_velocity_world = self.twist_world[3:]
        self._columns = frame_columns(model, task.frame_id)
        # Pinocchio's arrays, read in place after each call (they share its memory).
        self._joint_jacobians = data.J
        self._frame_translation = data.oMf[task.frame_id].translation
        self._frame_rotation = data.oMf[task.frame_id].rotation
        self._model, self._data, self._frame_id = model, data, task.frame_id
        self._plain_joints = not robot.joint_coordinates.has_continuous
        self._pinocchio_views = (
            self._joint_jacobians,
            self._frame_translation,
            self._frame_rotation,
            self._columns,
        )
        self._dynamics_views = (data.M, data.C, data.g, data.dJ)
        self._inertia_each_update = self._gravity_each_update = False
        self._rates_each_update = False
        self._lazy: dict[str, np.ndarray] = {}
        self.update(np.asarray(q, dtype=float), np.asarray(v, dtype=float))

    def prefetch(self, terms: Set[str]) -> None:
        """Make the Pinocchio calls of ``terms`` ⊂ {'M', 'C', 'G', 'Jdot'} at every update.

        For a controller whose every step needs them: after :meth:`update` its kernels read
        :attr:`dynamics_views`. ``computeCoriolisMatrix`` (C) also fills the joint Jacobians
        and their rates (J̇), so with C or J̇ it replaces ``computeJointJacobians``.
        """
        unknown = set(terms) - {"M", "C", "G", "Jdot"}
        if unknown:
            raise ValueError(f"unknown dynamics terms {sorted(unknown)}")
        self._inertia_each_update = "M" in terms
        self._gravity_each_update = "G" in terms
        self._rates_each_update = "C" in terms or "Jdot" in terms

    @property
    def dynamics_views(self) -> tuple[np.ndarray, ...]:
        """Pinocchio's ``data.M`` (upper triangle), ``data.C``, ``data.g``, ``data.dJ``.

        Its own memory, taken once: valid after an :meth:`update` that made the calls
        (:meth:`prefetch`).
        """
        return self._dynamics_views

    @property
    def columns(self) -> np.ndarray:
        """Velocity indices of the joints that move the task frame (:func:`frame_columns`)."""
        return self._columns

    @property
    def pinocchio_views(self) -> tuple[np.ndarray, ...]:
        """What :func:`frame_kinematics` reads.

        The joint Jacobians, frame translation and rotation that Pinocchio updated (its own
        memory), and the frame's support columns.
        """
        return self._pinocchio_views

    def update(self, q: np.ndarray, v: np.ndarray, kinematics: bool = True) -> None:
        """Recompute the kinematics at (q [rad], q̇ [rad/s]); forget M, C, G, J̇ of before.

        ``kinematics=False`` makes only the Pinocchio calls: the caller runs
        :func:`frame_kinematics` (inside its own kernel) on :attr:`pinocchio_views`.
        """
        task = self.task
        model, data = self._model, self._data
        if self._plain_joints:
            configuration = q
            #: Pinocchio's configuration vector of q (continuous joints as cos/sin); the
            #: state's own q when every joint has one coordinate
            self.configuration = self.q
        else:
            configuration = self.configuration = self.robot.configuration(q)
        if self._inertia_each_update:
            pin.crba(model, data, configuration)
        if self._gravity_each_update:
            pin.computeGeneralizedGravity(model, data, configuration)
        if self._rates_each_update:  # C, and the joint Jacobians with their rates
            pin.computeCoriolisMatrix(model, data, configuration, v)
        else:
            pin.computeJointJacobians(model, data, configuration)
        pin.updateFramePlacement(model, data, self._frame_id)
        if kinematics:
            frame_kinematics(
                self.vectors, self.matrices, q, v, *self._pinocchio_views, task.rows,
                self.orientation_origin,
            )  # fmt: skip
        if self._lazy:
            self._lazy.clear()

    def _computed(self, name: str, compute: Callable[[], Any]) -> np.ndarray:
        """``compute()`` once per update."""
        value = self._lazy.get(name)
        if value is None:
            value = self._lazy[name] = compute()
        return value

    # Drift terms (eq. 9).
    @property
    def jdot_v_world_aligned(self) -> np.ndarray:
        """World-aligned J̇ q̇ of the frame [linear m/s^2; angular rad/s^2], shape (6,)."""
        return self._computed("jdot_v", self._classical_acceleration)

    def _classical_acceleration(self) -> np.ndarray:
        model, data = self.robot.model, self.robot.data
        pin.forwardKinematics(model, data, self.configuration, self.v, np.zeros(model.nv))
        return np.array(
            pin.getFrameClassicalAcceleration(model, data, self.task.frame_id, _LWA).vector
        )

    @property
    def jdot_v_world(self) -> np.ndarray:
        """World-aligned J̇ q̇ of the frame origin [m/s^2]."""
        return self.jdot_v_world_aligned[:3]

    @property
    def angular_jdot_v_world(self) -> np.ndarray:
        """Angular part of J̇ q̇, world frame [rad/s^2]."""
        return self.jdot_v_world_aligned[3:]

    @property
    def Jdot_v(self) -> np.ndarray:
        """Drift term J̇ q̇ [m/s^2, rad/s^2], shape (m,) (eq. 9)."""
        return self._computed("Jdot_v", lambda: self.task.from_world(self.jdot_v_world_aligned))

    @property
    def jacobian_rate_world_aligned(self) -> np.ndarray:
        """Time derivative J̇ of :attr:`jacobian_world_aligned` at (q, q̇) [1/s], shape (6, n)."""
        return self._computed("Jdot_world", self._jacobian_rate)

    def _jacobian_rate(self) -> np.ndarray:
        model, data = self.robot.model, self.robot.data
        pin.computeJointJacobiansTimeVariation(model, data, self.configuration, self.v)
        jacobian_rate_into(
            self.rate_matrices, self.vectors, self.matrices, data.J, data.dJ, self._columns,
            self.task.rows,
        )  # fmt: skip
        return rate_views(self.rate_matrices, self.task.m)[0]

    @property
    def Jdot(self) -> np.ndarray:
        """Time derivative of the task Jacobian J̇ [m/(rad·s)], shape (m, n).

        A view of the state's buffer (:func:`frame_jacobian_rate`), as are the world-aligned
        rates.
        """
        return self._computed("Jdot", self._task_jacobian_rate)

    def _task_jacobian_rate(self) -> np.ndarray:
        self.jacobian_rate_world_aligned  # fills the buffer  # noqa: B018
        return rate_views(self.rate_matrices, self.task.m)[1]

    # Joint-space dynamics of eq. (1).
    @property
    def M(self) -> np.ndarray:
        """Joint-space inertia matrix M(q) [kg·m^2], shape (n, n), symmetric."""
        return self._computed("M", self._inertia)

    def _inertia(self) -> np.ndarray:
        M = pin.crba(self.robot.model, self.robot.data, self.configuration)
        return np.triu(M) + np.triu(M, 1).T

    @property
    def C(self) -> np.ndarray:
        """Coriolis matrix C(q, q̇) with Ṁ − 2C skew-symmetric [kg·m^2/s], shape (n, n)."""
        return self._computed(
            "C",
            lambda: np.array(
                pin.computeCoriolisMatrix(
                    self.robot.model, self.robot.data, self.configuration, self.v
                )
            ),
        )

    @property
    def G(self) -> np.ndarray:
        """Generalized gravity G(q) [N·m], shape (n,)."""
        return self._computed(
            "G",
            lambda: np.array(
                pin.computeGeneralizedGravity(self.robot.model, self.robot.data, self.configuration)
            ),
        )
