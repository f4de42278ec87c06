"""The simulation loop.

The plant runs at its step, the controller at its period (zero-order hold); the loop logs,
guards against divergence and watches for contact loss.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import Controller
from afsmc_pin.controllers.force_sensor import ForceSensor
from afsmc_pin.controllers.sensing import TaskMeasurement
from afsmc_pin.exceptions import ConfigError, ImplausibleForce, SimulationDiverged
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.simulation.event_schedule import EventSchedule
from afsmc_pin.simulation.log import Log
from afsmc_pin.simulation.log_writer import LogWriter
from afsmc_pin.simulation.log_writer import load_kernels as load_row_kernel
from afsmc_pin.simulation.options import SimulationOptions
from afsmc_pin.simulation.plant import FORCE, FRAME_ROWS, POSITION, STATUS, Plant

#: Most control steps (log rows) one run may have: 2000 s at the paper's 0.2 ms period, a
#: log of about 1 GB for a 7-joint arm. Longer runs are split or run at a longer period.
MAX_CONTROL_STEPS = 10_000_000
#: Most plant steps per control period (``controller.period / simulation.step``).
MAX_SUBSTEPS = 10_000


class SimulationResult(NamedTuple):
    """Outcome of a run.

    Attributes
    ----------
    arrays : the log fields (see :data:`LOG_FIELDS`) and ``ctrl_*`` controller signals.
    status : ``completed``, ``contact_lost``, ``diverged`` or ``interrupted``.
    message : human-readable reason for a status other than ``completed``.
    contact_loss_time : time contact was lost [s], or None.
    """

    arrays: dict[str, np.ndarray]
    status: str
    message: str
    contact_loss_time: float | None


@dataclass
class _ContactMonitor:
    """Detects loss of an established contact, with a debounce time."""

    debounce: float
    established: bool = False
    free_since: float | None = None
    loss_time: float | None = field(default=None)

    def update(self, t: float, in_contact: bool) -> bool:
        """Feed one sample; True when a loss is confirmed at this sample."""
        if in_contact:
            self.established = True
            self.free_since = None
            return False
        if not self.established or self.loss_time is not None:
            return False
        if self.free_since is None:
            self.free_since = t
        if t - self.free_since >= self.debounce:
            self.loss_time = self.free_since
            return True
        return False


class Simulator:
    """Run a controller against a plant.

    At each control instant t_k = k·period the controller gets (t, q, q̇, measured F̄) and
    returns τ, held for ``period/step`` plant steps. One log row per control instant. With
    ``sensing.force_sensor`` the controller gets that sensor's reading of F̄ instead (its
    frame, sign, bias and tool weight, on the true robot's kinematics); a controller that
    finds it implausible stops the run (status ``diverged``).

    Parameters
    ----------
    plant : the true robot and environment.
    controller : the controller under test.
    references : desired trajectories (logged beside the measurements).
    task : task axes of the true robot (for the logged x).
    options : duration, step, integrator, contact-loss policy, guards.
    force_noise_std : white noise on each measured force component [N].
    seed : seed of the sensor noise.
    events : scheduled events on the environment, the sensor and the plant (none by default).
    """

    def __init__(
        self,
        plant: Plant,
        controller: Controller,
        references: ReferenceSet,
        task: TaskSpace,
        options: SimulationOptions,
        force_noise_std: float = 0.0,
        seed: int = 0,
        events: EventSchedule | None = None,
    ) -> None:
        ratio = controller.period / options.step
        if ratio > MAX_SUBSTEPS:
            raise ConfigError(
                "simulation.step",
                f"{options.step:g} s gives {ratio:.3g} plant steps per control period of "
                f"{controller.period:g} s; at most {MAX_SUBSTEPS} are allowed (make the step "
                "longer)",
            )
        self.substeps = int(round(ratio))
        if self.substeps < 1 or abs(self.substeps - ratio) > 1e-6:
            raise ConfigError(
                "controller.period",
                f"{controller.period} s must be a whole multiple of simulation.step = "
                f"{options.step} s",
            )
        control_steps = options.duration / controller.period
        if control_steps < 1.0:
            raise ConfigError(
                "simulation.duration",
                f"{options.duration:g} s is shorter than one control period "
                f"(controller.period = {controller.period:g} s): give at least one period",
            )
        if control_steps > MAX_CONTROL_STEPS:
            raise ConfigError(
                "simulation.duration",
                f"{options.duration:g} s at a control period of {controller.period:g} s is "
                f"{control_steps:.3g} control steps; at most {MAX_CONTROL_STEPS:.0e} are "
                "allowed (the log keeps one row per step)",
            )
        self.plant = plant
        self.controller = controller
        self.references = references
        self.task = task
        self.options = options
        self.force_noise_std = float(force_noise_std)
        self.seed = int(seed)
        self.events = events if events is not None else EventSchedule()
        #: effort limits applied to the commanded torque [N·m], or None
        self.torque_limit: np.ndarray | None = None
        if options.torque_limits == "urdf":
            limit = plant.robot.effort_limit
            missing = [
                name
                for name, value in zip(plant.robot.joint_names, limit, strict=True)
                if not value > 0
            ]
            if missing:
                raise ConfigError(
                    "simulation.torque_limits",
                    f"'urdf' needs an effort limit > 0 for every joint; {missing} have none "
                    "(effort='0' in the URDF): give them limits, or torque_limits: none",
                )
            self.torque_limit = np.array(limit, dtype=float)
        self._tau_applied = np.zeros(plant.robot.nq)
        self._saturated = np.zeros(plant.robot.nq, dtype=bool)
        robot = plant.robot
        #: joint range checked by ``joint_limits: stop`` [rad or m], (n,) each
        self.joint_lower = robot.lower_position_limit
        self.joint_upper = robot.upper_position_limit
        # The range the state guard checks: none with ``joint_limits: warn``.
        checked = options.joint_limits == "stop"
        unbounded = np.full(robot.nq, np.inf)
        self._guard_lower = np.array(self.joint_lower if checked else -unbounded, dtype=float)
        self._guard_upper = np.array(self.joint_upper if checked else unbounded, dtype=float)
        sensor_options = controller.context.sensing.force_sensor
        #: the wrist sensor whose readings the controller gets (``sensing.force_sensor``)
        self.force_sensor = (
            None
            if sensor_options is None
            else ForceSensor(robot, plant.frame_id, sensor_options, controller.period)
        )
        self._load_kernels()

    def _load_kernels(self) -> None:
        """Load the loop's compiled kernels now rather than in the first control steps.

        numba loads a kernel from its disk cache at its first call (milliseconds each: a
        late first step in a real-time loop); called here on zeros, their results dropped.
        """
        n = self.plant.robot.nq
        zeros = np.zeros(n)
        frame, limits = np.zeros((FRAME_ROWS, 3)), self._guard_limits(np.zeros(3))
        first_broken_state_guard(zeros, zeros, frame, limits)
        first_broken_torque_guard(zeros, 1.0)
        if self.torque_limit is not None:
            _clip_torque(zeros, self.torque_limit, self._tau_applied, self._saturated)
        load_row_kernel(n)

    def run(
        self,
        q0: np.ndarray,
        v0: np.ndarray,
        progress: Callable[[float], None] | None = None,
        on_step: Callable[[dict[str, Any]], None] | None = None,
        stop: Callable[[], bool] | None = None,
    ) -> SimulationResult:
        """Simulate from (q0, q̇0); the log is kept whatever stops the run.

        Parameters
        ----------
        q0 : initial joint positions [rad].
        v0 : initial joint velocities [rad/s].
        progress : called with the simulated time [s] about every 1 % of the run.
        on_step : called with the row just logged (field name -> value, the fields of
            ``log.npz``) at every control instant (live viewers).
        stop : asked after every logged row; True ends the run there with status
            ``interrupted`` and the rows logged so far (a signal handler sets it).
        """
        options, period, events = self.options, self.controller.period, self.events
        n_steps = int(round(options.duration / period))
        h = period / self.substeps
        rng = np.random.default_rng(self.seed)
        log = Log(n_steps + 1)
        writer = LogWriter(log, self.task, self.references, self.controller, period)
        monitor = _ContactMonitor(options.contact_loss_debounce)
        q, v = np.array(q0, dtype=float), np.array(v0, dtype=float)
        # A copy: a plant may hand out views of buffers its next call overwrites.
        start = np.array(self.plant.contact_state(q, v).position_world)
        status, message = "completed", ""
        report_every = max(n_steps // 100, 1)
        events.reset()
        # What this run does at each instant, decided once: a run without events, noise or
        # motion capture pays nothing for them.
        environment_events = bool(events.environment_events)
        sensor_faults = bool(events.sensor_faults)
        pushes = bool(events.disturbances)
        noise = self.force_noise_std > 0
        measures_task = self.controller.context.sensing.position == "measured"
        later_substeps = range(self.substeps - 1)
        plant, controller, write = self.plant, self.controller, writer.write
        limits = self._guard_limits(start)
        max_torque = options.guards.max_torque
        limited = self.torque_limit is not None
        surface = plant.contact_model.surface
        for k in range(n_steps + 1):
            t = k * period
            try:
                if environment_events and (environment := events.update(t)) is not None:
                    plant.contact_model = environment
                    surface = plant.contact_model.surface
                contact = plant.contact_state(q, v)
                frame = contact.frame
                if first_broken_state_guard(q, v, frame, limits) != _OK:
                    self._raise_state_guard(t, q, v, frame, start)
                wrench = frame[FORCE]
                if noise:
                    wrench = wrench + rng.normal(0.0, self.force_noise_std, 3)
                if sensor_faults:
                    wrench = events.measure(t, wrench)
                reading = (
                    wrench if self.force_sensor is None else self.force_sensor.reading(q, wrench)
                )
                # The task frame measured from outside (motion capture), if the controller uses it.
                measured_task = (
                    TaskMeasurement(contact.position_world, contact.velocity_world)
                    if measures_task
                    else None
                )
                tau_command = np.asarray(
                    controller.compute_torque(t, q, v, reading, measured_task), dtype=float
                )
                tau, saturated = self._saturate(tau_command) if limited else (tau_command, None)
                write(q, v, tau, saturated, wrench, contact, surface)
                if first_broken_torque_guard(tau_command, max_torque) != _OK:
                    self._raise_torque_guard(t, tau_command)
            except (SimulationDiverged, ImplausibleForce) as diverged:
                status, message = "diverged", str(diverged)
                break
            except (FloatingPointError, np.linalg.LinAlgError) as error:
                status, message = "diverged", f"simulation diverged at t = {t:.4f} s: {error}"
                break
            if on_step is not None:
                writer.derive(k, k + 1)
                on_step(log.row(k))
            if progress is not None and k % report_every == 0:
                progress(t)
            if monitor.update(t, frame[STATUS, 1] != 0.0) and options.on_contact_loss == "stop":
                status = "contact_lost"
                message = (
                    f"contact lost at t = {monitor.loss_time:.4f} s; run stopped "
                    "(simulation.on_contact_loss = stop)"
                )
                break
            if k == n_steps:
                break
            if stop is not None and stop():
                status, message = "interrupted", f"run interrupted at t = {t:.4f} s"
                break
            tau_plant = tau + events.external_torque(t, q) if pushes else tau  # events: pushes
            # The first substep starts from the state just measured: reuse its contact state.
            q, v = plant.step(q, v, tau_plant, h, contact)
            for _ in later_substeps:
                q, v = plant.step(q, v, tau_plant, h)
        writer.derive(0, log.rows)
        return SimulationResult(log.arrays(), status, message, monitor.loss_time)

    def _saturate(self, tau_command: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Applied torque (clipped at the effort limits, if any) and which joints were clipped.

        Without limits the torque is applied as commanded and no joint is clipped (None).
        With limits both are written into the simulator's buffers, valid until the next call.
        """
        if self.torque_limit is None:
            return tau_command, None
        _clip_torque(tau_command, self.torque_limit, self._tau_applied, self._saturated)
        return self._tau_applied, self._saturated

    def _guard_limits(self, start: np.ndarray) -> np.ndarray:
        """What :func:`first_broken_state_guard` checks the state against, in one vector.

        (max |q̇_i| [rad/s], max δ [m], max distance [m], the contact point's start [m] (3),
        the joints' lower bounds (n), upper bounds (n)); ±inf bounds with ``joint_limits:
        warn``.
        """
        guards = self.options.guards
        maxima = (guards.max_joint_velocity, guards.max_penetration, guards.max_distance)
        return np.concatenate((maxima, start, self._guard_lower, self._guard_upper))

    def _raise_state_guard(
        self, t: float, q: np.ndarray, v: np.ndarray, frame: np.ndarray, start: np.ndarray
    ) -> None:
        """Raise :class:`SimulationDiverged` for the first guard the state breaks, if any.

        ``frame`` is the contact state's (:data:`~afsmc_pin.simulation.plant.FRAME_ROWS`).
        """
        guards = self.options.guards
        broken = first_broken_state_guard(q, v, frame, self._guard_limits(start))
        if broken == _OK:
            return
        if broken == _NOT_FINITE:
            raise SimulationDiverged(t, "non-finite joint state")
        if broken == _JOINT_LIMIT:
            j = int(np.flatnonzero((q < self.joint_lower) | (q > self.joint_upper))[0])
            name = self.plant.robot.joint_names[j]
            raise SimulationDiverged(
                t,
                f"joint {name} at {q[j]:.4g} left its URDF range [{self.joint_lower[j]:.4g}, "
                f"{self.joint_upper[j]:.4g}] (simulation.joint_limits = stop; 'warn' goes on)",
            )
        if broken == _SPEED:
            raise SimulationDiverged(
                t,
                f"|q̇| = {float(np.abs(v).max()):.3g} rad/s > guards.max_joint_velocity = "
                f"{guards.max_joint_velocity}",
            )
        if broken == _PENETRATION:
            raise SimulationDiverged(
                t,
                f"penetration {float(frame[STATUS, 0]):.3g} m > guards.max_penetration = "
                f"{guards.max_penetration}",
            )
        offset = frame[POSITION] - start
        raise SimulationDiverged(
            t,
            f"task frame moved {math.sqrt(offset @ offset):.3g} m from its start > "
            f"guards.max_distance = {guards.max_distance}",
        )

    def _raise_torque_guard(self, t: float, tau: np.ndarray) -> None:
        """Raise :class:`SimulationDiverged` for a non-finite or too large commanded torque."""
        max_torque = self.options.guards.max_torque
        broken = first_broken_torque_guard(tau, max_torque)
        if broken == _NOT_FINITE:
            raise SimulationDiverged(t, "non-finite torque from the controller")
        if broken == _TORQUE:
            raise SimulationDiverged(
                t, f"|τ| = {float(np.abs(tau).max()):.3g} N·m > guards.max_torque = {max_torque}"
            )


#: Which guard a state or a torque breaks (the first, in the order they are checked).
_OK, _NOT_FINITE, _JOINT_LIMIT, _SPEED, _PENETRATION, _DISTANCE, _TORQUE = range(7)


@kernel
def first_broken_state_guard(
    q: np.ndarray, v: np.ndarray, frame: np.ndarray, limits: np.ndarray
) -> int:
    """The first guard (q, q̇) and its contact point break, or ``_OK``.

    In order: q and q̇ finite, lower ≤ q ≤ upper, |q̇_i| ≤ max speed, the penetration δ ≤
    max penetration, the distance of the contact point from its start ≤ max distance.

    Parameters
    ----------
    q, v : joint state [rad], [rad/s], shape (n,).
    frame : the contact state's frame (x in row 0, δ at [6, 0]; see
        :data:`~afsmc_pin.simulation.plant.FRAME_ROWS`).
    limits : as :meth:`Simulator._guard_limits` lays them out, shape (6 + 2n,).
    """
    n = q.shape[0]
    for i in range(n):
        if not (np.isfinite(q[i]) and np.isfinite(v[i])):
            return _NOT_FINITE
    for i in range(n):
        if q[i] < limits[6 + i] or q[i] > limits[6 + n + i]:
            return _JOINT_LIMIT
    for i in range(n):
        if abs(v[i]) > limits[0]:
            return _SPEED
    if frame[STATUS, 0] > limits[1]:
        return _PENETRATION
    squared = 0.0
    for i in range(3):
        squared += (frame[POSITION, i] - limits[3 + i]) ** 2
    if math.sqrt(squared) > limits[2]:
        return _DISTANCE
    return _OK


@kernel
def first_broken_torque_guard(tau: np.ndarray, max_torque: float) -> int:
    """``_NOT_FINITE`` or ``_TORQUE`` (some |τ_i| > max_torque) for a commanded τ, or ``_OK``."""
    for i in range(tau.shape[0]):
        if not np.isfinite(tau[i]):
            return _NOT_FINITE
    for i in range(tau.shape[0]):
        if abs(tau[i]) > max_torque:
            return _TORQUE
    return _OK


@kernel
def _clip_torque(
    tau_command: np.ndarray, limit: np.ndarray, tau: np.ndarray, saturated: np.ndarray
) -> None:
    """τ = clip(τ_c, −limit, limit) and saturated = |τ_c| > limit, written in place."""
    for i in range(tau_command.shape[0]):
        command = tau_command[i]
        saturated[i] = abs(command) > limit[i]
        if command > limit[i]:
            tau[i] = limit[i]
        elif command < -limit[i]:
            tau[i] = -limit[i]
        else:
            tau[i] = command  # NaN too, as np.clip
