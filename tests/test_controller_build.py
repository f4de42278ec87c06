"""The controller built from its config alone, as it goes to a real robot."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from afsmc_pin import load_controller
from afsmc_pin.exceptions import AfsmcWarning, ConfigError, ImplausibleForce, MeasurementError
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.safe_yaml import read_yaml

PANDA = PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "panda.yaml"
BELIEFS = [
    "estimates.stiffness=1.0e4",
    "estimates.surface={type: plane, point: [0.18259, -0.027103, 0.552951], "
    "normal: [0.0646, 0.114, 0.9914]}",
]


def controller_only():
    """The Panda config without its bench: no environment, simulation or events."""
    data = read_yaml(PANDA)
    for key in ("environment", "simulation", "events", "task", "seed"):
        data.pop(key, None)
    return data


def test_a_controller_config_gives_a_controller_and_what_a_driver_needs():
    setup = load_controller(controller_only(), BELIEFS, base_dir=PANDA.parent, warm_up=False)
    assert setup.joints.names == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert dict(setup.joints.locked) == {"panda_finger_joint1": 0.02, "panda_finger_joint2": 0.02}
    assert setup.period == 1e-3 and setup.task_frame == "panda_hand_tcp"
    assert setup.sensor_frame is None and setup.sensor_convention is None
    assert setup.urdf is not None and setup.urdf.name.endswith(".urdf")
    np.testing.assert_allclose(setup.joints.effort, [87, 87, 87, 87, 12, 12, 12])
    assert np.all(setup.joints.lower < setup.joints.upper)
    assert np.all(setup.joints.velocity > 0)


def test_it_is_the_controller_an_experiment_runs():
    config, base_dir = load_config(PANDA)
    experiment = build_experiment(config, base_dir)
    setup = load_controller(PANDA, BELIEFS, warm_up=False)
    np.testing.assert_array_equal(setup.q0, experiment.q0)
    q, v = experiment.q0 + 0.01, np.full(7, 0.02)
    for k in range(20):
        wrench = np.array([0.0, 0.0, -0.5 * k])
        np.testing.assert_array_equal(
            setup.controller.compute_torque(k * 1e-3, q, v, wrench),
            experiment.controller.compute_torque(k * 1e-3, q, v, wrench),
        )


def test_the_start_pose_given_is_where_the_references_start():
    q0 = np.array([-0.3, -1.0, 0.1, -2.2, 0.0, 1.2, -0.7])
    setup = load_controller(controller_only(), BELIEFS, q0=q0, base_dir=PANDA.parent)
    np.testing.assert_array_equal(setup.q0, q0)
    posture = setup.references.posture.sample(0.0).value
    np.testing.assert_array_equal(posture, q0)


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        (BELIEFS[1:], "estimates.stiffness"),
        (BELIEFS[:1], "estimates.surface"),
        ([*BELIEFS, "sensing.force_sensor={frame: nowhere}"], "sensing.force_sensor.frame"),
    ],
)
def test_a_missing_belief_is_named(overrides, key):
    with pytest.raises(ConfigError) as raised:
        load_controller(controller_only(), overrides, base_dir=PANDA.parent, warm_up=False)
    assert raised.value.key == key


def test_an_experiment_file_is_validated_whole():
    with pytest.raises(ConfigError, match="simulation.stepp"):
        load_controller(PANDA, [*BELIEFS, "simulation.stepp=1"], warm_up=False)


def test_a_wrong_start_pose_is_named():
    with pytest.raises(ConfigError, match="q0"):
        load_controller(controller_only(), BELIEFS, q0=np.zeros(6), base_dir=PANDA.parent)


START = [3.0e-05, 0.05238, 0.471949, 1.848017, 1.128699, 0.983777, 0.5]


@pytest.mark.parametrize("q0", [START[:6], [np.nan, *START[1:]]])
def test_a_start_pose_error_is_one_line(q0):
    # NumPy wraps the repr of an array in scientific notation: the error quotes it on one line
    with pytest.raises(ConfigError, match="q0") as raised:
        load_controller(controller_only(), BELIEFS, q0=np.array(q0), base_dir=PANDA.parent)
    assert "\n" not in str(raised.value)


WARM_CALLS = """
import sys, numba, numpy as np
from afsmc_pin import load_controller
overrides = sys.argv[2:]
setup = load_controller(sys.argv[1], overrides)
fresh = load_controller(sys.argv[1], overrides, warm_up=False).controller

def loaded():
    return {
        (name, attribute): len(value.signatures)
        for name, module in list(sys.modules.items()) if name.startswith("afsmc_pin.")
        for attribute, value in vars(module).items()
        if isinstance(value, numba.core.registry.CPUDispatcher)
    }

controller = setup.controller
before = loaded()
q, v = setup.q0, np.zeros(len(setup.q0))
calls = [(k * setup.period + 1e-5 * k, q + 0.01 * k, v, wrench)
         for k, wrench in enumerate([np.zeros(3), np.zeros(6), [0.0, 0.0, -1.0], np.ones(3)])]
torques = [controller.compute_torque(*call).copy() for call in calls]
assert loaded() == before, set(loaded().items()) - set(before.items())
print("no kernel loaded by the calls")
for call, tau in zip(calls, torques):  # warm_up left the state of a fresh controller
    assert np.array_equal(fresh.compute_torque(*call), tau)
"""


@pytest.mark.parametrize("controller_type", ["afsmc", "ideal", "hybrid_pid"])
def test_after_warm_up_the_calls_load_no_kernel(controller_type):
    process = subprocess.run(
        [sys.executable, "-c", WARM_CALLS, str(PANDA), *BELIEFS,
         f"controller.type={controller_type}"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert process.returncode == 0, process.stderr
    assert "no kernel loaded by the calls" in process.stdout


@pytest.mark.parametrize(
    "overrides",
    [["sensing.position=measured"], ["estimates.online={type: rls}"],
     ["sensing.force_rate=filtered_derivative"]],
)  # fmt: skip
def test_warm_up_leaves_every_kind_of_controller_as_built(overrides):
    setup = load_controller(controller_only(), [*BELIEFS, *overrides], base_dir=PANDA.parent)
    fresh = load_controller(
        controller_only(), [*BELIEFS, *overrides], base_dir=PANDA.parent, warm_up=False
    )
    q, v = setup.q0 + 0.01, np.full(7, 0.01)
    measured = None
    if "sensing.position=measured" in overrides:
        from afsmc_pin.controllers.measurement.sensing import TaskMeasurement

        measured = TaskMeasurement(np.array([0.18, -0.03, 0.553]), np.zeros(3))
    for k in range(5):
        wrench = np.array([0.0, 0.0, -2.0 * k])
        np.testing.assert_array_equal(
            setup.controller.compute_torque(k * 1e-3, q, v, wrench, measured),
            fresh.controller.compute_torque(k * 1e-3, q, v, wrench, measured),
        )


def test_effort_limits_of_0_are_inf_for_a_driver_with_a_warning(tmp_path):
    """ROS-Industrial's KR16 gives effort="0" on every joint: clipping τ at 0 would let it fall."""
    wild = PROJECT_ROOT / "tests" / "data" / "wild"
    data = read_yaml(wild / "xarm6_press.yaml")
    data["robot"].update(urdf=str(wild / "rtb_data/kuka_kr16/kr16_2.urdf"), frame="tool0")
    data["initial"]["q"] = [0.0, -1.2, 1.9, 0.0, 0.9, 0.0]
    for key in ("environment", "simulation"):
        data.pop(key)
    beliefs = [
        "estimates.stiffness=1.0e4",
        "estimates.surface={type: plane, point: [0.9917, 0, 0.6924], normal: [0.0292, 0, 0.9996]}",
    ]
    with pytest.warns(AfsmcWarning, match=r"effort limits are 0 .* joint_a1, joint_a2.*inf"):
        setup = load_controller(data, beliefs, base_dir=tmp_path, warm_up=False)
    assert np.all(setup.joints.effort == np.inf)
    q0 = setup.q0
    tau = setup.controller.compute_torque(0.0, q0, np.zeros(6), np.zeros(3))
    assert np.all(np.clip(tau, -setup.joints.effort, setup.joints.effort) == tau)
    assert np.abs(tau).max() > 10.0  # it holds the arm against gravity


def guarded_panda():
    return load_controller(controller_only(), BELIEFS, base_dir=PANDA.parent, warm_up=False)


def test_a_clock_that_goes_back_is_refused_and_reset_restarts_it():
    controller = guarded_panda().controller
    q, v = guarded_panda().q0, np.zeros(7)
    controller.compute_torque(0.010, q, v, np.zeros(3))
    controller.compute_torque(0.010, q, v, np.zeros(3))  # a repeated t is taken
    with pytest.raises(MeasurementError, match=r"t = 0.005 s is before the previous call's 0.01 s"):
        controller.compute_torque(0.005, q, v, np.zeros(3))
    controller.compute_torque(0.011, q, v, np.zeros(3))
    controller.reset()
    controller.compute_torque(0.0, q, v, np.zeros(3))


def test_a_driver_s_q_outside_the_urdf_limits_is_refused_and_changes_nothing():
    setup = guarded_panda()
    controller, joints = setup.controller, setup.joints
    q = setup.q0.copy()
    controller.compute_torque(0.0, q, np.zeros(7), np.zeros(3))
    before = controller.inputs.buffer.copy()
    q[3] = joints.upper[3] + 0.06  # beyond the 0.05 margin
    with pytest.raises(MeasurementError, match=r"q\[3\] \(panda_joint4\) is .* outside its URDF"):
        controller.compute_torque(0.001, q, np.zeros(7), np.zeros(3))
    np.testing.assert_array_equal(controller.inputs.buffer, before)
    q[3] = joints.upper[3] + 0.04  # at a hard stop, within the margin
    controller.compute_torque(0.001, q, np.zeros(7), np.zeros(3))


@pytest.mark.parametrize("as_list", [False, True], ids=["one call", "converted"])
def test_a_flipped_force_sign_without_a_sensor_stops_the_guarded_controller(as_list):
    """The believed table's normal is near +z: the force ON it is along −z; +30 N pulls."""
    setup = guarded_panda()
    controller, q, v = setup.controller, setup.q0, np.zeros(7)
    pulling = [0.0, 0.0, 30.0] if as_list else np.array([0.0, 0.0, 30.0])  # a list converts
    steps = int(np.ceil(0.02 / controller.period))
    for k in range(steps - 1):
        controller.compute_torque(k * controller.period, q, v, pulling)
    with pytest.raises(ImplausibleForce, match=r"-29.7 N along the force direction \(pulling\)"):
        controller.compute_torque(steps * controller.period, q, v, pulling)
    with pytest.raises(ImplausibleForce, match="-29.7 N"):  # latched, whatever comes next
        controller.compute_torque(1.0, q, v, np.array([0.0, 0.0, -10.0]))
    controller.reset()
    controller.compute_torque(0.0, q, v, np.array([0.0, 0.0, -10.0]))


def test_a_simulation_s_controller_is_not_guarded():
    """Its plant may leave the joint ranges (joint_limits: warn), its events fake sensor faults."""
    config, base_dir = load_config(PANDA)
    controller = build_experiment(config, base_dir).controller
    q = controller.context.initial_q + 0.0
    q[3] += 10.0
    controller.compute_torque(0.0, q, np.zeros(7), np.array([0.0, 0.0, 30.0]))
