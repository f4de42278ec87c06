"""A wrist force/torque sensor: its readings to the wrench on the environment, and back.

Frames: w the world (the URDF root), s the sensor frame (``sensing.force_sensor.frame``),
t the task frame (the contact point). R = R_ws is the sensor's orientation, p_s and p_t the
origins, g the gravity (world). The sensor carries a tool of mass m, centre of mass c
(sensor axes) beyond its measuring side.

A reading r = (r_f, r_τ) in sensor axes, after its tare b and in the ``on_robot`` sign
(σ = +1; ``on_environment`` is σ = −1), is u = σ (r − b): the wrench that the tool side
exerts on the sensor, about p_s. The tool is at rest between the sensor and the contact:
its weight m g acts at c, the environment pushes on it with −F̄, and the sensor holds it
with −u. So the force F̄ and the torque M̄ that the tool exerts on the environment are

    F̄_s = m Rᵀg − u_f,    M̄_s = c × (m Rᵀg) − u_τ          (about p_s, sensor axes)
    F̄ = R F̄_s,            M̄_t = R M̄_s + (p_s − p_t) × F̄   (about p_t, world axes)

(:func:`wrench_on_environment`; the law uses F̄, M̄_t ≈ 0 for a point contact at p_t).
The simulator produces readings by the inverse map (:func:`sensor_reading`), so that the
same conversion is tested end to end.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.measurement.sensing import ForceSensorOptions
from afsmc_pin.exceptions import AmbiguousFrame, ConfigError, FrameNotFound, ImplausibleForce
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.workspace import Dims, carve, layout_size, new_workspace

KEY = "sensing.force_sensor"

#: Entries of a sensor's settings (:class:`SensorBuffers`).
SIGN, MASS, PULL_LIMIT, PULL_STEPS, PULLING = range(5)
SCALARS = 5


class SensorBuffers(NamedTuple):
    """The layout of a sensor's buffer (:func:`~afsmc_pin.workspace.carve`).

    The wrench is the last conversion's (F̄, M̄_t), world axes, at the task frame.
    """

    scalars: Any = "SCALARS"  # the settings (module constants)
    bias: Any = "6"  # tare b
    com: Any = "3"  # tool c
    gravity: Any = "3"
    wrench: Any = "6"


#: The sizes of a sensor's buffer (it has no n, m, l) and its floats.
SENSOR_DIMS = Dims(0, 0, 0)
SENSOR_SIZE = layout_size(SensorBuffers, SENSOR_DIMS)


@kernel(inline=True)
def _weight_in_sensor_axes(rotation, gravity, mass):
    """The tool's weight m Rᵀg in sensor axes [N], three floats."""
    g0 = rotation[0, 0] * gravity[0] + rotation[1, 0] * gravity[1] + rotation[2, 0] * gravity[2]
    g1 = rotation[0, 1] * gravity[0] + rotation[1, 1] * gravity[1] + rotation[2, 1] * gravity[2]
    g2 = rotation[0, 2] * gravity[0] + rotation[1, 2] * gravity[1] + rotation[2, 2] * gravity[2]
    return mass * g0, mass * g1, mass * g2


@kernel
def wrench_on_environment(reading, rotation, sensor_position, task_position, buffer, direction):
    """F̄, M̄_t from a reading (module docstring) into the buffer's wrench; 1 if implausible.

    Plausibility: the count of consecutive calls whose force along d̂ (the first row of
    ``direction``, world) is below −pull limit; 1 once it reaches the pull steps.
    """
    views = carve(SensorBuffers, buffer, 0, Dims(0, 0, 0, 0))[0]
    scalars, bias, com, gravity, wrench = (
        views.scalars, views.bias, views.com, views.gravity, views.wrench,
    )  # fmt: skip
    sign = scalars[SIGN]
    w0, w1, w2 = _weight_in_sensor_axes(rotation, gravity, scalars[MASS])
    f0 = w0 - sign * (reading[0] - bias[0])
    f1 = w1 - sign * (reading[1] - bias[1])
    f2 = w2 - sign * (reading[2] - bias[2])
    m0 = com[1] * w2 - com[2] * w1 - sign * (reading[3] - bias[3])
    m1 = com[2] * w0 - com[0] * w2 - sign * (reading[4] - bias[4])
    m2 = com[0] * w1 - com[1] * w0 - sign * (reading[5] - bias[5])
    for i in range(3):
        wrench[i] = rotation[i, 0] * f0 + rotation[i, 1] * f1 + rotation[i, 2] * f2
        wrench[3 + i] = rotation[i, 0] * m0 + rotation[i, 1] * m1 + rotation[i, 2] * m2
    r0 = sensor_position[0] - task_position[0]
    r1 = sensor_position[1] - task_position[1]
    r2 = sensor_position[2] - task_position[2]
    wrench[3] += r1 * wrench[2] - r2 * wrench[1]
    wrench[4] += r2 * wrench[0] - r0 * wrench[2]
    wrench[5] += r0 * wrench[1] - r1 * wrench[0]
    along = direction[0, 0] * wrench[0] + direction[0, 1] * wrench[1] + direction[0, 2] * wrench[2]
    scalars[PULLING] = scalars[PULLING] + 1.0 if along < -scalars[PULL_LIMIT] else 0.0
    return 1 if scalars[PULLING] >= scalars[PULL_STEPS] else 0


@kernel
def sensor_reading(wrench_world, rotation, sensor_position, task_position, buffer, out):
    """The reading (6,) of a wrench (F̄, M̄_t) on the environment at the task frame (world).

    The inverse of :func:`wrench_on_environment`: u_f = m Rᵀg − Rᵀ F̄,
    u_τ = c × (m Rᵀg) − Rᵀ(M̄_t + (p_t − p_s) × F̄), r = σ u + b.
    """
    views = carve(SensorBuffers, buffer, 0, Dims(0, 0, 0, 0))[0]
    scalars, bias, com, gravity = views.scalars, views.bias, views.com, views.gravity
    sign = scalars[SIGN]
    F0, F1, F2 = wrench_world[0], wrench_world[1], wrench_world[2]
    r0 = task_position[0] - sensor_position[0]
    r1 = task_position[1] - sensor_position[1]
    r2 = task_position[2] - sensor_position[2]
    M0 = wrench_world[3] + r1 * F2 - r2 * F1
    M1 = wrench_world[4] + r2 * F0 - r0 * F2
    M2 = wrench_world[5] + r0 * F1 - r1 * F0
    w0, w1, w2 = _weight_in_sensor_axes(rotation, gravity, scalars[MASS])
    for i in range(3):
        out[i] = -(rotation[0, i] * F0 + rotation[1, i] * F1 + rotation[2, i] * F2)
        out[3 + i] = -(rotation[0, i] * M0 + rotation[1, i] * M1 + rotation[2, i] * M2)
    out[0] += w0
    out[1] += w1
    out[2] += w2
    out[3] += com[1] * w2 - com[2] * w1
    out[4] += com[2] * w0 - com[0] * w2
    out[5] += com[0] * w1 - com[1] * w0
    for i in range(6):
        out[i] = sign * out[i] + bias[i]


def sensor_frame_id(robot: RobotModel, task_frame_id: int, name: str) -> int:
    """The sensor's frame in ``robot``; it must carry the task frame (a ConfigError if not)."""
    try:
        frame_id = robot.frame_id(name)
    except (FrameNotFound, AmbiguousFrame) as error:
        raise ConfigError(f"{KEY}.frame", str(error)) from None
    model = robot.model
    joint = model.frames[frame_id].parentJoint
    task_joint = model.frames[task_frame_id].parentJoint
    if joint not in list(model.supports[task_joint]):
        task = model.frames[task_frame_id].name
        raise ConfigError(
            f"{KEY}.frame",
            f"'{name}' does not carry the task frame '{task}' (a joint between them moves the "
            "task frame but not the sensor): give a frame between the arm and the tool",
        )
    return frame_id


class ForceSensor:
    """A force/torque sensor at a frame of a robot model (module docstring).

    The controller holds one on its estimated model (:meth:`on_environment`); the simulator
    one on the true robot (:meth:`reading`). Each has its own Pinocchio data.

    Parameters
    ----------
    robot : the robot model the sensor's placement is computed on.
    task_frame_id : the task frame (the contact point) of that model.
    options : the ``sensing.force_sensor`` section.
    period : the control period [s] (the plausibility check counts calls).

    Attributes
    ----------
    wrench_world : the last conversion's (F̄ [N], M̄_t [N·m]), world axes, at the task
        frame, (6,): a view of the sensor's buffer.
    force_world : its force part F̄, (3,).
    """

    def __init__(
        self, robot: RobotModel, task_frame_id: int, options: ForceSensorOptions, period: float
    ) -> None:
        self.options = options
        self.robot = robot
        self.frame_id = sensor_frame_id(robot, task_frame_id, options.frame)
        self._model, self._data = robot.model, robot.model.createData()
        self._task_frame_id = task_frame_id
        self.buffer = new_workspace(SENSOR_SIZE)
        views = carve(SensorBuffers, self.buffer, 0, SENSOR_DIMS)[0]
        scalars, bias, com, gravity = views.scalars, views.bias, views.com, views.gravity
        self.wrench_world = views.wrench
        self.force_world = self.wrench_world[0:3]
        scalars[SIGN] = 1.0 if options.convention == "on_robot" else -1.0
        scalars[MASS] = options.tool.mass
        scalars[PULL_LIMIT] = options.pull_limit
        scalars[PULL_STEPS] = max(1.0, math.ceil(options.pull_time / period - 1e-9))
        bias[:], com[:] = options.bias, options.tool.com
        gravity[:] = robot.model.gravity.linear
        self._scalars = scalars
        self._plain_joints = not robot.joint_coordinates.has_continuous
        placement, task = self._data.oMf[self.frame_id], self._data.oMf[task_frame_id]
        # Pinocchio's own arrays, read in place after each placement update.
        self._placement = (placement.rotation, placement.translation, task.translation)
        self._reading = np.zeros(6)

    def reset(self) -> None:
        """Forget the plausibility count."""
        self._scalars[PULLING] = 0.0

    def _update_placements(self, q: np.ndarray) -> None:
        model, data = self._model, self._data
        configuration = q if self._plain_joints else self.robot.configuration(q)
        pin.forwardKinematics(model, data, configuration)
        pin.updateFramePlacement(model, data, self.frame_id)
        pin.updateFramePlacement(model, data, self._task_frame_id)

    def on_environment(self, t: float, q: np.ndarray, reading: np.ndarray, direction: np.ndarray):
        """F̄ (and M̄_t) from a reading at joint angles q; returns :attr:`force_world`.

        Parameters
        ----------
        t : the call's time [s] (named in an error).
        q : joint angles [rad], (n,), float64.
        reading : the sensor's reading (force [N], torque [N·m]), sensor axes and sign, (6,).
        direction : the controller's force directions d̂, world, (l, 3).

        Raises
        ------
        ImplausibleForce
            When the force has pulled along d̂ for ``pull_time`` (class docstring); the
            controller stays stopped until :meth:`reset`.
        """
        self._update_placements(q)
        if wrench_on_environment(reading, *self._placement, self.buffer, direction):
            options = self.options
            along = float(np.dot(direction[0], self.force_world))
            raise ImplausibleForce(
                t,
                f"the measured force is {along:.3g} N along the force direction (pulling) for "
                f"{options.pull_time:g} s, beyond {KEY}.pull_limit = {options.pull_limit:g} N: "
                f"a contact only pushes; check {KEY}.convention (now '{options.convention}'), "
                "frame, bias and tool",
            )
        return self.force_world

    def reading(self, q: np.ndarray, wrench_world: np.ndarray) -> np.ndarray:
        """The sensor's reading (6,) at joint angles q of a wrench on the environment.

        ``wrench_world``: the force F̄ [N] (3,) the tool exerts at the task frame (a point
        contact: M̄_t = 0), or (F̄, M̄_t) (6,), world axes. A new array.
        """
        self._update_placements(np.asarray(q, dtype=float))
        wrench = np.zeros(6)
        wrench[: len(wrench_world)] = wrench_world
        out = np.empty(6)
        sensor_reading(wrench, *self._placement, self.buffer, out)
        return out
