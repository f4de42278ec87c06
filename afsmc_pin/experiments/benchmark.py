"""Speed of one experiment: wall time per simulated second and per-step costs."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from afsmc_pin.experiments.build import Experiment


class BenchmarkResult(NamedTuple):
    """Timings of one experiment.

    Attributes
    ----------
    name : experiment name.
    n_joints : n.
    wall_time_per_simulated_second : whole loop [s/s].
    controller_step_us : one ``compute_torque`` call [µs] (median).
    plant_step_us : one plant integration step [µs] (median).
    robot_state_us : one controller-side RobotState (kinematics) [µs] (median).
    """

    name: str
    n_joints: int
    wall_time_per_simulated_second: float
    controller_step_us: float
    plant_step_us: float
    robot_state_us: float


def _median_microseconds(call: Callable[[], object], repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        samples.append(time.perf_counter() - start)
    return float(np.median(samples) * 1e6)


def benchmark_experiment(
    experiment: Experiment, simulated_time: float, repeats: int = 2000
) -> BenchmarkResult:
    """Time a short run of ``experiment`` and its per-step pieces.

    Parameters
    ----------
    experiment : a built experiment (its controller state is reset before and after).
    simulated_time : horizon of the timed run [s].
    repeats : samples of each per-step timing.
    """
    from afsmc_pin.robot.robot_state import RobotState
    from afsmc_pin.simulation.simulator import Simulator

    options = experiment.config.simulation.model_copy(update={"duration": simulated_time})
    simulator = Simulator(
        experiment.plant, experiment.controller, experiment.references, experiment.task, options
    )
    experiment.controller.reset()
    start = time.perf_counter()
    simulator.run(experiment.q0, experiment.v0)
    wall = time.perf_counter() - start

    q, v = experiment.q0, experiment.v0 + 1e-3
    wrench = experiment.plant.contact_state(q, v).contact.force_on_environment
    experiment.controller.reset()
    controller_us = _median_microseconds(
        lambda: experiment.controller.compute_torque(0.0, q, v, wrench), repeats
    )
    experiment.controller.reset()
    tau = np.zeros(experiment.robot.nq)
    step = options.step
    plant_us = _median_microseconds(lambda: experiment.plant.step(q, v, tau, step), repeats)
    state_us = _median_microseconds(
        lambda: RobotState(experiment.estimated_robot, experiment.estimated_task, q, v), repeats
    )
    return BenchmarkResult(
        experiment.config.name,
        experiment.robot.nq,
        wall / simulated_time,
        controller_us,
        plant_us,
        state_us,
    )
