"""Controller interface: measurements in, joint torques out, at the controller's own rate."""

from __future__ import annotations

import math
from abc import abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import fixed_signature, jit_disabled
from afsmc_pin.controllers.estimation.environment_estimate import EnvironmentEstimate
from afsmc_pin.controllers.measurement.force_sensor import ForceSensor
from afsmc_pin.controllers.measurement.measurement_inputs import (
    ACCEPTED,
    LIMIT_MARGIN,
    MeasurementInputs,
    step_signature,
)
from afsmc_pin.controllers.measurement.sensing import SensingOptions, TaskMeasurement
from afsmc_pin.exceptions import ImplausibleForce
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.registry import Plugin, Registry
from afsmc_pin.robot.robot_model import RobotModel
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.sensing_options import ForceSensorOptions
from afsmc_pin.validation import StrictModel
from afsmc_pin.workspace import numpy_view

#: The pull check's defaults without a force sensor: the sensor adapter's
#: (``sensing.force_sensor.pull_limit`` [N], ``pull_time`` [s]).
PULL_LIMIT_N = ForceSensorOptions.model_fields["pull_limit"].default
PULL_TIME_S = ForceSensorOptions.model_fields["pull_time"].default


@dataclass(frozen=True)
class ControllerContext:
    """Everything a controller may know: its own estimated models, never the plant's.

    Attributes
    ----------
    robot : the controller's estimated robot model.
    task : task frame and axes on the estimated model.
    environment : estimated surface and stiffness.
    references : desired force, position and posture trajectories.
    period : control period [s]; the torque is held between updates.
    sensing : how x and Ḟ are obtained.
    initial_q : the measured joint angles at start [rad], (n,): gains a config leaves out are
        derived from the estimated model there (:mod:`~afsmc_pin.controllers.gains.model_gains`).
    """

    robot: RobotModel
    task: TaskSpace
    environment: EnvironmentEstimate
    references: ReferenceSet
    period: float
    sensing: SensingOptions
    initial_q: np.ndarray | None = None


class Controller(Plugin):
    """A hybrid force/position controller.

    :meth:`compute_torque` is called once per control period with what a real robot
    measures; the controller keeps its own state (integrals, adapted parameters) between
    calls, so the same object runs in a real 1 kHz loop. It checks what it is handed
    (:mod:`~afsmc_pin.controllers.measurement.measurement_inputs`), converts a force/torque
    sensor's reading when ``sensing.force_sensor`` is set
    (:mod:`~afsmc_pin.controllers.measurement.force_sensor`)
    and hands a subclass's :meth:`control_step` the checked measurement. A law's one step
    kernel checks the inputs itself where it may (:meth:`use_step`): a call is then one
    compiled call, checks included.

    Before a real-time loop starts, :meth:`warm_up` loads every compiled kernel the calls
    need: after it, the first call costs what the hundredth does.

    Parameters
    ----------
    context : estimated models, references, period and sensing options.

    Attributes
    ----------
    inputs : the checked measurement of the current call.
    force_sensor : the sensor adapter (``sensing.force_sensor``), or None.
    """

    #: the controller's measurement (x, ẋ, d̂, K̂, F), set by a subclass
    feedback: Any
    #: the joint torque buffer :meth:`compute_torque` returns [N·m] (n,), set by a subclass
    _tau: np.ndarray
    #: what the last step computed (for the log and :meth:`diagnostics`), or None
    last: Any = None
    #: the joint friction compensation a subclass adds to τ (:meth:`compensate_friction`)
    friction_compensation: Any = None
    #: the law's step kernel where :meth:`compute_torque` calls it with its checks, or None
    #: (:meth:`use_step`)
    _checked_step: Callable[..., int] | None = None

    def __init__(self, context: ControllerContext) -> None:
        self.context = context
        self.robot = context.robot
        self.task = context.task
        self.period = float(context.period)
        self.inputs = MeasurementInputs(self.robot.joint_names, self.period)
        options = context.sensing.force_sensor
        self.force_sensor = (
            None
            if options is None
            else ForceSensor(self.robot, self.task.frame_id, options, self.period)
        )
        self._stopped: ImplausibleForce | None = None

    @classmethod
    def from_params(cls, params: Any, **context: Any) -> Any:
        """Build from validated parameters and ``context['context']``.

        Every registered controller takes ``(context, params)``; one without parameters
        overrides this.
        """
        return cls(context["context"], params)  # type: ignore[call-arg]

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """``params`` with every gain left out (None) derived from the estimated model.

        Called by the constructors of controllers whose gains have model-derived defaults;
        a subclass fills its own fields after ``super().with_model_gains`` (see
        :mod:`~afsmc_pin.controllers.gains.model_gains`). The default derives nothing.
        """
        return params

    def compute_torque(
        self,
        t: float,
        q: Any,
        v: Any,
        measured_wrench: Any,
        measured_task: TaskMeasurement | None = None,
    ) -> np.ndarray:
        """Joint torques for one control period.

        Parameters
        ----------
        t : time since the controller started [s]; any t works (off the grid k·period the
            references are read by a second-order expansion from the nearest instant), but
            the integrals and the adaptation advance by ``period`` at every call: call once
            per period (a mean spacing more than 20 % off the period warns once).
        q : measured joint positions [rad], (n,), in the order of the model's joints.
        v : measured joint velocities [rad/s], (n,).
        measured_wrench : without ``sensing.force_sensor``: the force the tool exerts ON the
            environment at the task frame, world (URDF root) axes [N], (3,), or a wrench
            (force [N], torque [N·m]) (6,) whose torque the laws do not use. With
            ``sensing.force_sensor``: the sensor's reading, (3,) or (6,), in its own frame
            and sign (its bias and the tool's weight are taken out).
        measured_task : external measurement of the task frame, used when
            ``sensing.position == 'measured'``.

        Arrays of any float dtype and layout, and sequences of numbers, are accepted
        (float64 C-contiguous writeable arrays without a copy). A wrong shape, dtype or a
        non-finite value raises :class:`~afsmc_pin.exceptions.MeasurementError` (a
        ``ValueError``) and leaves the controller's state unchanged.

        Returns
        -------
        Joint torques τ [N·m], (n,): the controller's own buffer, overwritten by the next
        call (``tau.copy()`` to keep it; write it to the robot before the next call).

        Raises
        ------
        MeasurementError
            Bad input (above).
        ImplausibleForce
            The sensor's force has pulled out of the material for
            ``sensing.force_sensor.pull_time`` (or, without a sensor, once :meth:`guard`
            armed it, the force on the environment for its ``pull_time``): a sign, frame,
            tare or tool error. Stop the robot; the controller refuses every call until
            :meth:`reset`.
        """
        inputs = self.inputs
        step = self._checked_step
        if step is not None and not inputs.converts_first:
            # One compiled call (use_step): the step kernel checks, stages and steps.
            try:
                self._update_state(q, v, False)  # Pinocchio on the caller's q, q̇
                time = float(t)
                row = self._reference_row(time)
                code = step(t, q, v, measured_wrench, row, True, *self._checked_arrays)
            except (TypeError, ValueError, ArithmeticError):
                pass  # what it cannot take (types, a size Pinocchio refuses): accept() says why
            else:
                if code != ACCEPTED:  # refused (nothing staged nor stepped): raises; or warns
                    inputs.report(code, t, q, v, measured_wrench, stacklevel=3)
                last = self.last = self._step_record
                last.t, last.row = time, row
                if self.friction_compensation is not None:
                    self.compensate_friction()
                return self._tau
        if inputs.pull_guarded:  # (never with a sensor adapter: guard() leaves it off)
            inputs.guard_direction(self.feedback.force_direction_world[0])  # d̂ may move
        if self._stopped is not None:  # latched by the sensor's pull check until reset()
            raise self._stopped
        inputs.accept(t, q, v, measured_wrench)
        t = float(t)  # a NumPy scalar (a driver's buffer) costs 3 µs of scalar arithmetic below
        force = inputs.force
        if self.force_sensor is not None:
            try:
                force = self.force_sensor.on_environment(
                    t, inputs.q, inputs.wrench, self.feedback.force_direction_world
                )
            except ImplausibleForce as error:
                self._stopped = error
                raise
        return self.control_step(t, inputs.q, inputs.v, force, measured_task)

    def guard(
        self,
        limit_margin: float = LIMIT_MARGIN,
        pull_limit: float = PULL_LIMIT_N,
        pull_time: float = PULL_TIME_S,
    ) -> None:
        """Arm a driver's checks of every call (``load_controller`` does; a simulation not).

        A q more than ``limit_margin`` [rad or m] outside the URDF limits is refused
        (:class:`~afsmc_pin.exceptions.MeasurementError`): an encoder offset or another
        joint order. Without ``sensing.force_sensor``, a force ON the environment that pulls
        along d̂ by more than ``pull_limit`` [N] for ``pull_time`` [s] (a flipped sign) stops
        the controller (:class:`~afsmc_pin.exceptions.ImplausibleForce`) until :meth:`reset`;
        the sensor adapter checks its own reading the same way.
        """
        for name, value in (("limit_margin", limit_margin), ("pull_limit", pull_limit),
                            ("pull_time", pull_time)):  # fmt: skip
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"guard: {name} is {value!r}; expected a finite value ≥ 0")
        direction = (
            None if self.force_sensor is not None else self.feedback.force_direction_world[0]
        )
        steps = max(1, math.ceil(pull_time / self.period - 1e-9))
        self.inputs.guard(
            self.robot.lower_position_limit, self.robot.upper_position_limit, limit_margin,
            direction, pull_limit, steps,
        )  # fmt: skip

    def use_step(
        self,
        step: Callable[..., int],
        step_arrays: tuple[np.ndarray, ...],
        measures: bool,
        record: Any,
        update_state: Callable[[np.ndarray, np.ndarray, bool], None],
        reference_row: Callable[[float], int],
    ) -> None:
        """Compile the law's one step kernel now; let :meth:`compute_torque` call it checked.

        ``step(t, q, q̇, wrench, row, checks, *step_arrays)`` is the law's step, the
        boundary's checks at its top
        (:func:`~afsmc_pin.controllers.measurement.measurement_inputs.step_inputs`): with
        ``checks`` it checks the caller's (t, q, q̇, wrench), stages them into the ``inputs``
        part of the workspace ``step_arrays[0]`` (where :attr:`inputs` keeps them:
        :meth:`~afsmc_pin.controllers.measurement.measurement_inputs.MeasurementInputs.use_buffer`)
        and steps on that copy only if it accepted them; without, it steps on inputs checked
        in Python (:meth:`control_step`). It returns the checks' code. Its one signature
        (:func:`~afsmc_pin.controllers.measurement.measurement_inputs.step_signature`) is
        compiled now from the arrays, whatever the path: numba's dispatch is the type gate,
        and :meth:`control_step`'s calls on the controller's buffers convert to it, so a law
        compiles its step once and a converted call loads nothing.

        Where the kernel ``measures`` too (d̂, K̂ fixed) and :meth:`checks_in_step`,
        :meth:`compute_torque` makes one compiled call, checks included, where the boundary
        made two (``stage_inputs``, then the step: 0.5 µs more,
        ``docs/developer/performance.md``): ``update_state(q, q̇, False)`` makes the step's
        Pinocchio calls, ``reference_row(t)`` gives the reference row; after an accepted
        step :attr:`last` is ``record``, its ``t`` and ``row`` set, and
        :meth:`compensate_friction` runs if the law compensates friction.

        The Pinocchio calls read the caller's q, q̇ before the kernel checks them. That is
        safe where nothing else reads them first (:meth:`checks_in_step`): a refused call
        then overwrote only Pinocchio's data, which the next update rewrites. Elsewhere
        nothing changes: :meth:`compute_torque` checks, then calls :meth:`control_step`.
        """
        fixed_signature(step, step_signature(*step_arrays))
        if not (measures and self.checks_in_step()):
            return
        inputs = self.inputs
        if not np.shares_memory(inputs.buffer, step_arrays[0]):
            raise TypeError(
                f"{type(self).__name__}: the inputs buffer is not a part of the step's workspace "
                "(inputs.use_buffer(its inputs part) before use_step)"
            )
        self._checked_step, self._checked_arrays = step, step_arrays
        self._step_record = record
        self._update_state, self._reference_row = update_state, reference_row

    def checks_in_step(self) -> bool:
        """Whether the boundary's checks may run inside the law's step (:meth:`use_step`).

        No force sensor adapter (it reads the staged wrench in Python), every joint with one
        coordinate (q is then Pinocchio's configuration as given), compiled kernels (numba's
        dispatch is the type gate). A subclass asks only where its kernel measures too.
        """
        return (
            self.force_sensor is None
            and not self.robot.joint_coordinates.has_continuous
            and not jit_disabled()
        )

    def compensate_friction(self) -> None:
        """Add :attr:`friction_compensation` to τ after a step, at the law's velocity.

        Called after a checked step (:meth:`use_step`) of a law that compensates
        friction; a subclass that does overrides it.
        """
        raise NotImplementedError(f"{type(self).__name__} compensates no friction")

    @abstractmethod
    def control_step(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        force_world: np.ndarray,
        measured_task: TaskMeasurement | None,
    ) -> np.ndarray:
        """One control period on a checked measurement; returns τ [N·m] (n,), own buffer.

        ``q``, ``v`` (n,) and ``force_world`` (3,), the force on the environment in world
        axes, are float64 C-contiguous buffers of the controller, finite: kernels may trust
        them. Called by :meth:`compute_torque` only.
        """

    @abstractmethod
    def reset(self) -> None:
        """Return to the initial internal state (integrals, adapted parameters).

        A subclass resets its own state and calls ``super().reset()``, which restarts the
        calls' clock, the sensor's plausibility count and an online environment estimate.
        """
        self.inputs.reset()
        self._stopped = None
        if self.force_sensor is not None:
            self.force_sensor.reset()
        estimator = getattr(self.context.environment, "estimator", None)
        if estimator is not None:
            estimator.reset()
            self.context.environment.stiffness = estimator.stiffness

    def warm_up(self, q: Any = None) -> None:
        """Make every call of a real-time loop cost what the hundredth does; then :meth:`reset`.

        Three calls at the start pose ``q`` (default: ``initial_q`` of the context) at
        rest without contact, at t = 0, ½ period (off the grid) and one period: they load
        the compiled kernels from the disk cache (24-100 ms, minutes on a machine that has
        never compiled them) and fill the first block of the references. The controller is
        then reset: its state is that of a fresh controller.
        """
        n = self.robot.nq
        start = self.context.initial_q if q is None else q
        q0 = np.zeros(n) if start is None else np.array(start, dtype=float)
        v0 = np.zeros(n)
        wrench = np.zeros(6)
        if self.force_sensor is not None:
            wrench = self.force_sensor.reading(q0, np.zeros(3))
        measured = None
        if self.context.sensing.position == "measured":  # motion capture sees it at rest
            position = self.robot.frame_position(q0, self.task.frame_id)
            measured = TaskMeasurement(position, np.zeros(3))
        for t in (0.0, 0.5 * self.period, self.period):
            self.compute_torque(t, q0, v0, wrench, measured)
        self.reset()

    @abstractmethod
    def diagnostics(self) -> dict[str, np.ndarray]:
        """Internal signals of the last step (sliding variables, adapted parameters) to log.

        The arrays may be views of the controller's buffers, overwritten by the next
        :meth:`compute_torque`: copy what you keep.
        """

    def workspace_views(self, workspace: np.ndarray, **arrays: np.ndarray) -> dict[str, np.ndarray]:
        """``arrays`` as NumPy views of ``workspace`` (their ``base``), made once each.

        For :meth:`diagnostics` of a controller whose buffers are parts of one array: the
        same views at every call, and a reader can tell which buffer they belong to (an
        array not in ``workspace`` is given as it is).
        """
        cache = self.__dict__.setdefault("_workspace_views", {})
        out = {}
        for name, array in arrays.items():
            cached = cache.get(name)
            if cached is None or cached[0] is not array:
                view = array
                if np.shares_memory(array, workspace):
                    view = numpy_view(workspace, array)
                cached = cache[name] = (array, view)
            out[name] = cached[1]
        return out


class ControllerParams(StrictModel):
    """Parameters every controller has: the control period [s] and the task bandwidth.

    ``bandwidth`` ω_b [1/s] (default 10) is the one knob of the gains a config leaves out:
    force and position errors are meant to decay as e^(−ω_b t); every gain not given is
    derived from it and the estimated model (:mod:`~afsmc_pin.controllers.gains.model_gains`).
    ``friction_compensation`` (off by default) adds the joint friction of the controller's
    model (``estimates.robot.friction``) to the torque, F̂_c tanh(w/v_s) + b̂ w, at the
    reference velocity q̇_r (sliding-mode family) or the joint velocity the references plan,
    J⁺ẋ_d + (I − J⁺J) q̇_d (task-space laws: at the measured q̇ it was a stiction their
    integrals hunted on); ``friction_velocity`` is the smooth zone v_s [rad/s]
    (:mod:`~afsmc_pin.controllers.friction_compensation`).
    """

    period: float = pydantic.Field(1e-3, gt=0, description="control period [s]")
    bandwidth: float = pydantic.Field(
        10.0, gt=0, description="task bandwidth ω_b of the derived gains [1/s]"
    )
    friction_compensation: bool = pydantic.Field(
        False, description="add the model's joint friction (estimates.robot.friction)"
    )
    friction_velocity: float = pydantic.Field(
        0.01, gt=0, description="smooth zone v_s of the friction compensation [rad/s]"
    )


CONTROLLERS: Registry[type[Controller]] = Registry("controller", Controller)
