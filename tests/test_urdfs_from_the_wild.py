"""URDFs as other projects ship them (tests/data/wild, unedited) load, warn and meet a task."""

from __future__ import annotations

import warnings

import pytest

from afsmc_pin.experiments.config import PROJECT_ROOT, load_config
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.experiments.runs.run import simulate_experiment
from afsmc_pin.robot.inertial_check import InertialWarning
from afsmc_pin.robot.robot_model import RobotModel

WILD = PROJECT_ROOT / "tests" / "data" / "wild"


@pytest.mark.parametrize(
    ("config", "warned"),
    [
        ("kuka_iiwa_press", []),
        ("franka_panda_press", ["panda_link8", "panda_grasptarget"]),
        ("xarm6_press", ["link2", "link3"]),
    ],  # fmt: skip
)
def test_the_pybullet_arms_run_from_their_unedited_urdfs_and_meet_the_task(config, warned):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        loaded, base_dir = load_config(WILD / f"{config}.yaml")
        experiment = build_experiment(loaded, base_dir)
    messages = [str(w.message) for w in caught if issubclass(w.category, InertialWarning)]
    if warned:
        (message,) = messages  # one warning for the plant, none for the controller's copy
        assert all(f"link '{link}'" in message for link in warned)
    else:
        assert messages == []
    result = simulate_experiment(experiment, plots=False)
    assert result.status == "completed", result.message
    assert result.metrics["task"] == "met", result.metrics["task_reasons"]


def test_a_ros_industrial_urdf_without_effort_limits_loads_and_says_so():
    robot = RobotModel.from_urdf(WILD / "rtb_data" / "kuka_kr16" / "kr16_2.urdf")
    assert robot.nq == 6
    assert robot.effort_limit.tolist() == [0.0] * 6
