"""Where the time of a run goes: loop, controller and plant steps, jitter, start-up.

The controller and plant steps are timed beside the bare Pinocchio calls each needs, the
jitter of ``compute_torque`` over many calls, and the start-up of a fresh process.

The *bare calls* are a minimal Python loop of only the Pinocchio functions a step needs, on
the same model: the floor any implementation on Pinocchio pays from Python.

- controller step: ``computeAllTerms`` (FK, J, M, C, G), the frame Jacobian and the frame
  classical acceleration J̇q̇, on the controller's estimated model;
- plant step (RK4): four times forward kinematics, the contact frame's placement and
  velocity, and ABA with the contact force as an external force (the plant's own calls).
"""

from __future__ import annotations

import functools
import subprocess
import sys
import time
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from afsmc_pin.controllers.sensing import TaskMeasurement
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.runs.build import Experiment

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


#: Timed runs of a benchmark's whole loop, after one warm-up run (their median is reported).
TIMED_RUNS = 3


class BenchmarkResult(NamedTuple):
    """Timings of one experiment (medians unless said otherwise).

    Attributes
    ----------
    name : experiment name.
    n_joints : n.
    wall_time_per_simulated_second : the whole loop of a run [s/s], the median of
        :data:`TIMED_RUNS` runs after a warm-up run (which loads the compiled kernels from
        the disk cache: that cost is the start-up's).
    cpu_time_per_simulated_second : CPU time of this process over the same runs [s/s] (less
        sensitive than the wall time to other work on a shared machine).
    controller_step_us : one ``compute_torque`` call [µs].
    controller_bare_us : the bare Pinocchio calls a controller step needs [µs].
    plant_step_us : one plant step (one RK4 step by default) [µs].
    plant_bare_us : the bare Pinocchio calls of that plant step [µs].
    torque_percentiles_us : p50, p99 and max of ``compute_torque`` over ``calls`` calls along
        the logged states of the timed run [µs].
    calls : number of ``compute_torque`` calls of the percentiles.
    startup_s : a fresh process from launch to the end of the first control step [s], or
        None when not measured.
    plant_steps_us : one step of each registered plant built for this experiment [µs], by
        plant name; None for a plant that cannot be built here (the mujoco extra missing).
    control_period : the controller's period [s].
    substeps : plant steps per control period.
    checked_us, unchecked_us : one ``compute_torque`` call and one call of the same step
        without the boundary's checks (``control_step`` on the already checked inputs),
        measured alternately [µs] (:func:`boundary_cost_us`).
    compile_s : wall time this process spent compiling kernels while benchmarking [s]
        (0 with a warm disk cache); left out of every other timing (the warm-up run pays it).
    """

    name: str
    n_joints: int
    wall_time_per_simulated_second: float
    cpu_time_per_simulated_second: float
    controller_step_us: float
    controller_bare_us: float
    plant_step_us: float
    plant_bare_us: float
    torque_percentiles_us: tuple[float, float, float]
    calls: int
    startup_s: float | None
    plant_steps_us: dict[str, float | None]
    control_period: float
    substeps: int
    checked_us: float = float("nan")
    unchecked_us: float = float("nan")
    compile_s: float = 0.0

    @property
    def boundary_us(self) -> float:
        """What the boundary's checks add to a call [µs]."""
        return self.checked_us - self.unchecked_us

    @property
    def boundary_ratio(self) -> float:
        """A checked call over an unchecked one."""
        return self.checked_us / self.unchecked_us

    @property
    def bare_per_simulated_second(self) -> float:
        """The bare Pinocchio calls alone of one simulated second [s/s]: the floor of a run."""
        per_step_us = self.controller_bare_us + self.substeps * self.plant_bare_us
        return per_step_us * 1e-6 / self.control_period

    @property
    def controller_ratio(self) -> float:
        """Controller step over its bare Pinocchio calls."""
        return self.controller_step_us / self.controller_bare_us

    @property
    def plant_ratio(self) -> float:
        """Plant step over its bare Pinocchio calls."""
        return self.plant_step_us / self.plant_bare_us


def _samples_seconds(call: Callable[[], object], repeats: int) -> np.ndarray:
    samples = np.empty(repeats)
    clock = time.perf_counter
    for index in range(repeats):
        start = clock()
        call()
        samples[index] = clock() - start
    return samples


def _median_microseconds(call: Callable[[], object], repeats: int) -> float:
    return float(np.median(_samples_seconds(call, repeats)) * 1e6)


def boundary_cost_us(
    controller, q: np.ndarray, v: np.ndarray, wrench: np.ndarray, repeats: int
) -> tuple[float, float]:
    """Medians [µs] of a checked call and of the same step unchecked, sampled alternately.

    Checked: ``compute_torque`` (the boundary's checks and staging, the step). Unchecked:
    ``control_step`` on the inputs the last checked call staged (the step alone), at the
    same t; t advances by one period a pair, as in a loop. The state is reset after.
    """
    clock, period = time.perf_counter, controller.period
    inputs, measured = controller.inputs, None
    checked, unchecked = np.empty(repeats), np.empty(repeats)
    controller.reset()
    for index in range(repeats):
        t = index * period
        start = clock()
        controller.compute_torque(t, q, v, wrench)
        checked[index] = clock() - start
        start = clock()
        controller.control_step(t, inputs.q, inputs.v, inputs.force, measured)
        unchecked[index] = clock() - start
    controller.reset()
    return float(np.median(checked) * 1e6), float(np.median(unchecked) * 1e6)


def controller_bare_calls(experiment: Experiment, q: np.ndarray, v: np.ndarray) -> Callable:
    """The Pinocchio calls of one controller step at (q, v), as a callable."""
    robot, frame_id = experiment.estimated_robot, experiment.estimated_task.frame_id
    model, data = robot.model, robot.model.createData()
    configuration = robot.configuration(q)

    def calls() -> None:
        pin.computeAllTerms(model, data, configuration, v)
        pin.getFrameJacobian(model, data, frame_id, _LWA)
        pin.getFrameClassicalAcceleration(model, data, frame_id, _LWA)

    return calls


def plant_bare_calls(experiment: Experiment, q: np.ndarray, v: np.ndarray) -> Callable:
    """The Pinocchio calls of one RK4 plant step at (q, v), as a callable."""
    robot, frame_id = experiment.robot, experiment.plant.frame_id
    model, data = robot.model, robot.model.createData()
    configuration = robot.configuration(q)
    tau = np.zeros(model.nv)
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())

    def calls() -> None:
        for _ in range(4):
            pin.forwardKinematics(model, data, configuration, v)
            pin.updateFramePlacement(model, data, frame_id)
            pin.getFrameVelocity(model, data, frame_id, _LWA)
            pin.aba(model, data, configuration, v, tau, fext)

    return calls


def startup_seconds(config: str | None, overrides: list[str]) -> float:
    """Wall time of a fresh process from launch to the end of its first control step [s].

    The process imports the package, loads ``config`` with ``overrides``, builds the
    experiment and runs one controller step and one plant step (its exit is included).
    """
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", _first_step_code(), config or "", *overrides], check=True)
    return time.perf_counter() - start


def _first_step_code() -> str:
    return (
        "import sys\n"
        "from afsmc_pin.controllers.sensing import TaskMeasurement\n"
        "from afsmc_pin.experiments import load_config\n"
        "from afsmc_pin.experiments.runs.build import build_experiment\n"
        "config, base = load_config(sys.argv[1] or None, sys.argv[2:])\n"
        "experiment = build_experiment(config, base)\n"
        "q, v = experiment.q0, experiment.v0\n"
        "contact = experiment.plant.contact_state(q, v)\n"
        "measured = TaskMeasurement(contact.position_world, contact.velocity_world)\n"
        "tau = experiment.controller.compute_torque(0.0, q, v, "
        "contact.contact.force_on_environment, measured)\n"
        "experiment.plant.step(q, v, tau, config.simulation.step, contact)\n"
    )


def benchmark_experiment(
    experiment: Experiment,
    simulated_time: float,
    repeats: int = 2000,
    calls: int = 100_000,
    startup: tuple[str | None, list[str]] | None = None,
) -> BenchmarkResult:
    """Time a short run of ``experiment`` and its per-step pieces.

    Parameters
    ----------
    experiment : a built experiment (its controller state is reset before and after).
    simulated_time : horizon of the timed run [s].
    repeats : samples of each per-step median.
    calls : ``compute_torque`` calls of the p50/p99/max (cycling over the logged states).
    startup : (config path, overrides) to time a fresh process to its first step, or None.
    """
    from afsmc_pin.compiled import compile_seconds
    from afsmc_pin.simulation.simulator import Simulator

    compiled_before = compile_seconds()
    options = experiment.config.simulation.model_copy(update={"duration": simulated_time})
    simulator = Simulator(
        experiment.plant, experiment.controller, experiment.references, experiment.task, options
    )
    controller = experiment.controller
    walls, cpus = [], []
    for run in range(TIMED_RUNS + 1):  # run 0 warms up
        controller.reset()
        start, cpu_start = time.perf_counter(), time.process_time()
        log = simulator.run(experiment.q0, experiment.v0).arrays
        if run:
            walls.append(time.perf_counter() - start)
            cpus.append(time.process_time() - cpu_start)
    wall, cpu = float(np.median(walls)), float(np.median(cpus))

    q, v = experiment.q0, experiment.v0 + 1e-3
    wrench, measured = _measurement(experiment, q, v)
    controller.reset()
    ticks = iter(range(10**12))  # t advances by one period a call, as in a loop
    period = controller.period
    controller_us = _median_microseconds(
        lambda: controller.compute_torque(next(ticks) * period, q, v, wrench, measured), repeats
    )
    controller_bare_us = _median_microseconds(controller_bare_calls(experiment, q, v), repeats)
    tau = np.zeros(experiment.robot.nq)
    step = options.step
    plant_us = _median_microseconds(lambda: experiment.plant.step(q, v, tau, step), repeats)
    plant_bare_us = _median_microseconds(plant_bare_calls(experiment, q, v), repeats)
    percentiles = _torque_percentiles(experiment, log, calls)
    controller.reset()
    checked_us, unchecked_us = (
        boundary_cost_us(controller, q, v, np.asarray(wrench, dtype=float), repeats)
        if experiment.config.sensing.position != "measured"
        else (float("nan"), float("nan"))
    )
    startup_s = None if startup is None else startup_seconds(*startup)
    return BenchmarkResult(
        experiment.config.name, experiment.robot.nq, wall / simulated_time, cpu / simulated_time,
        controller_us, controller_bare_us, plant_us, plant_bare_us,
        percentiles, calls, startup_s, _plant_steps_us(experiment, q, v, tau, repeats),
        controller.period, simulator.substeps, checked_us, unchecked_us,
        compile_seconds() - compiled_before,
    )  # fmt: skip


def _plant_steps_us(
    experiment: Experiment, q: np.ndarray, v: np.ndarray, tau: np.ndarray, repeats: int
) -> dict[str, float | None]:
    """One step of each registered plant (pinocchio, mujoco) on this experiment [µs]."""
    from afsmc_pin.simulation.plant import PLANTS

    options = experiment.config.simulation
    steps: dict[str, float | None] = {}
    for name in PLANTS.names():
        try:
            plant = PLANTS.get(name).from_options(
                experiment.robot, experiment.task.frame_id, experiment.contact_model, options
            )
        except ConfigError:
            steps[name] = None
            continue
        plant.contact_state(q, v)  # a native contact measures with the last torque held
        steps[name] = _median_microseconds(
            functools.partial(plant.step, q, v, tau, options.step), repeats
        )
    return steps


def _measurement(
    experiment: Experiment, q: np.ndarray, v: np.ndarray
) -> tuple[np.ndarray, TaskMeasurement]:
    """What the simulator hands the controller at (q, v): F̄ and the task-frame measurement."""
    contact = experiment.plant.contact_state(q, v)
    measured = TaskMeasurement(contact.position_world, contact.velocity_world)
    return contact.contact.force_on_environment, measured


def _torque_percentiles(
    experiment: Experiment, log: dict[str, np.ndarray], calls: int
) -> tuple[float, float, float]:
    """p50, p99, max [µs] of ``compute_torque`` replaying the logged (t, q, q̇) rows."""
    controller = experiment.controller
    t, q, v = log["t"], log["q"], log["v"]
    measurements = [_measurement(experiment, q[row], v[row]) for row in range(len(t))]
    samples = np.empty(calls)
    clock = time.perf_counter
    for index in range(calls):
        row = index % len(t)
        if row == 0:
            controller.reset()
        wrench, measured = measurements[row]
        start = clock()
        controller.compute_torque(t[row], q[row], v[row], wrench, measured)
        samples[index] = clock() - start
    p50, p99, peak = np.percentile(samples, [50, 99, 100]) * 1e6
    return float(p50), float(p99), float(peak)
