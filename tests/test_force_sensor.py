"""A wrist force/torque sensor: readings in its frame and sign, tare, tool weight."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.controllers.measurement.force_sensor import ForceSensor
from afsmc_pin.controllers.measurement.sensing import ForceSensorOptions, ToolLoad
from afsmc_pin.exceptions import ConfigError, ImplausibleForce
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment

PANDA = PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "panda.yaml"
SENSOR = {
    "frame": "panda_link8",
    "convention": "on_robot",
    "bias": [1.5, -2.0, 0.7, 0.05, -0.02, 0.01],
    "tool": {"mass": 0.73, "com": [0.0, 0.0, 0.06]},
}


def panda(*overrides):
    config, base_dir = load_config(PANDA, list(overrides))
    return build_experiment(config, base_dir)


@pytest.mark.parametrize("convention", ["on_robot", "on_environment"])
def test_a_reading_of_a_wrench_converts_back_to_it(convention):
    experiment = panda()
    options = ForceSensorOptions(**{**SENSOR, "convention": convention})
    robot, frame_id = experiment.estimated_robot, experiment.estimated_task.frame_id
    sensor = ForceSensor(robot, frame_id, options, 1e-3)
    rng = np.random.default_rng(3)
    direction = np.array([[0.0, 0.0, -1.0]])
    for _ in range(5):
        q = experiment.q0 + rng.uniform(-0.3, 0.3, robot.nq)
        wrench = rng.uniform(-20.0, 20.0, 6)
        reading = sensor.reading(q, wrench)
        np.testing.assert_allclose(
            sensor.on_environment(0.0, q, reading, direction), wrench[:3], atol=1e-12
        )
        np.testing.assert_allclose(sensor.wrench_world[3:], wrench[3:], atol=1e-12)


def test_without_contact_the_reading_is_the_tare_and_the_tool_weight_in_sensor_axes():
    experiment = panda()
    robot, frame_id = experiment.estimated_robot, experiment.estimated_task.frame_id
    options = ForceSensorOptions(**SENSOR)
    sensor = ForceSensor(robot, frame_id, options, 1e-3)
    q = experiment.q0
    reading = sensor.reading(q, np.zeros(3))
    data = robot.model.createData()
    import pinocchio as pin

    pin.framesForwardKinematics(robot.model, data, q)
    rotation = data.oMf[robot.frame_id("panda_link8")].rotation
    weight = rotation.T @ (0.73 * robot.model.gravity.linear)  # the tool pulls on the sensor
    np.testing.assert_allclose(reading[:3], weight + SENSOR["bias"][:3], atol=1e-12)
    np.testing.assert_allclose(
        reading[3:], np.cross(SENSOR["tool"]["com"], weight) + SENSOR["bias"][3:], atol=1e-12
    )


def test_a_run_through_the_sensor_is_the_run_without_it():
    duration = "simulation.duration=1.0"
    experiment = panda(duration)
    with_sensor = panda(duration, f"sensing.force_sensor={SENSOR}")
    assert with_sensor.simulator.force_sensor is not None
    direct = experiment.simulator.run(experiment.q0, experiment.v0)
    through = with_sensor.simulator.run(with_sensor.q0, with_sensor.v0)
    assert direct.status == through.status == "completed"
    assert direct.arrays["F"].max() > 9.0  # in contact
    np.testing.assert_allclose(through.arrays["tau"], direct.arrays["tau"], rtol=1e-7, atol=1e-7)
    np.testing.assert_allclose(through.arrays["F"], direct.arrays["F"], rtol=1e-7, atol=1e-7)


def test_a_flipped_sign_stops_the_controller_before_the_force_runs_away():
    # A tared sensor with a light tool (its weight taken out): the flip is what is wrong.
    sensor = {**SENSOR, "tool": {"mass": 0.0}}
    told = {**sensor, "convention": "on_environment"}  # what the controller is told
    experiment = panda("simulation.duration=2.0", f"sensing.force_sensor={told}")
    simulator = experiment.simulator
    # The sensor itself reads on_robot.
    simulator.force_sensor = ForceSensor(
        experiment.robot, experiment.task.frame_id, ForceSensorOptions(**sensor),
        experiment.controller.period,
    )  # fmt: skip
    result = simulator.run(experiment.q0, experiment.v0)
    assert result.status == "diverged"
    assert "measured force implausible" in result.message
    assert "sensing.force_sensor.convention (now 'on_environment')" in result.message
    assert result.arrays["t"][-1] < 1.0
    assert np.abs(result.arrays["F"]).max() < 60.0  # stopped before the force ran away


def test_the_controller_stays_stopped_until_reset():
    experiment = panda(f"sensing.force_sensor={SENSOR}")
    controller = experiment.controller
    q, v = experiment.q0, np.zeros(controller.robot.nq)
    pulling = controller.force_sensor.reading(q, np.array([0.0, 0.0, 30.0]))  # tool pulled up
    steps = int(np.ceil(0.02 / controller.period))
    with pytest.raises(ImplausibleForce, match="pulling"):
        for k in range(steps + 1):
            controller.compute_torque(k * controller.period, q, v, pulling)
    pressing = controller.force_sensor.reading(q, np.array([0.0, 0.0, -5.0]))
    with pytest.raises(ImplausibleForce):
        controller.compute_torque(0.0, q, v, pressing)  # latched
    controller.reset()
    controller.compute_torque(0.0, q, v, pressing)


def test_an_unknown_sensor_frame_lists_the_frames():
    with pytest.raises(ConfigError, match="sensing.force_sensor.frame: frame 'panda_link88'"):
        panda("sensing.force_sensor={frame: panda_link88}")


def test_tool_load_defaults_to_nothing():
    assert ToolLoad().mass == 0.0
    assert ForceSensorOptions(frame="f").convention == "on_robot"
