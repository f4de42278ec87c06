"""The arm configs of ``configs/arms/`` run from ``afsmc-pin run``; bad arm input exits 2."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.simulation import load_log

ARMS = PROJECT_ROOT / "configs" / "arms"
#: config → (joints n, task axes, horizon of the smoke run [s])
CONFIGS = {
    "planar3_wall": (3, ["x", "z"], 0.5),
    "ur5_wall": (6, ["x", "y", "z", "rx", "ry", "rz"], 0.5),
    "ur5_ball_circle": (6, ["x", "y", "z", "rx", "ry", "rz"], 0.5),
    "panda_table_circle": (7, ["x", "y", "z", "rx", "ry", "rz"], 0.3),
    "ur5_ball_stroke": (6, ["x", "y", "z", "rx", "ry", "rz"], 0.5),
    "panda_cylinder_circle": (7, ["x", "y", "z", "rx", "ry", "rz"], 0.3),
}


@pytest.mark.parametrize("name", CONFIGS)
def test_arm_config_runs_from_the_cli_and_stays_on_the_surface(name, tmp_path, capsys):
    n, axes, horizon = CONFIGS[name]
    code = main(["run", str(ARMS / f"{name}.yaml"), "--set", f"simulation.duration={horizon}",
                 "--quiet", "--no-plots", "--out", str(tmp_path)])  # fmt: skip
    # A horizon of a few tenths of a second may be too short for the task (exit 3, task
    # missed, with the force still rising) or not; the run itself completes either way.
    assert code in (0, EXIT_TASK_MISSED), capsys.readouterr().err
    arrays, meta = load_log(tmp_path / "log.npz")
    assert meta["status"] == "completed" and meta["axes"] == axes
    assert arrays["q"].shape[1] == n and arrays["x"].shape[1] == len(axes)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["contact_loss_time_s"] is None
    assert arrays["in_contact"][len(arrays["t"]) // 2 :].all()
    assert 0.0 < metrics["force_max_N"] < 3.0 * np.max(arrays["F_d"])
    assert metrics["joint_limit_violations"] == []
    # The tool stays on its path in the tangent directions, orientation held.
    error = np.abs(arrays["x"] - arrays["x_d"])
    normal_axis = {"planar3_wall": 0, "ur5_wall": 0, "ur5_ball_circle": 2,
                   "panda_table_circle": 2, "ur5_ball_stroke": 2, "panda_cylinder_circle": 2}  # fmt: skip
    error[:, normal_axis[name]] = 0.0
    assert np.max(error) < 0.01


def test_ur5_presses_15_n_on_the_wall_within_2_percent_after_2_s():
    config, base_dir = load_config(ARMS / "ur5_wall.yaml", ["simulation.duration=2.0"])
    result = run_experiment(config, base_dir, plots=False)
    t, F = result.arrays["t"], result.arrays["F"][:, 0]
    assert np.all(np.abs(F[t >= 1.8] - 15.0) < 0.3)
    assert result.metrics["torque_saturated_fraction"] == 0.0


def test_per_joint_initial_gains_reach_the_controller_and_a_scalar_is_broadcast():
    from afsmc_pin.experiments.runs.build import build_experiment

    gains = ["controller.K_P0=[569, 101, 9.92]", "controller.K_I0=[5690, 1010, 99.2]"]
    experiment = build_experiment(*load_config(ARMS / "planar3_wall.yaml", gains))
    np.testing.assert_array_equal(experiment.controller.K_P, [569.0, 101.0, 9.92])
    np.testing.assert_array_equal(experiment.controller.K_I, [5690.0, 1010.0, 99.2])
    scalar = build_experiment(*load_config(ARMS / "planar3_wall.yaml", ["controller.K_P0=50"]))
    np.testing.assert_array_equal(scalar.controller.K_P, [50.0, 50.0, 50.0])


PANDA = str(ARMS / "panda_table_circle.yaml")


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("robot.frame=hand", r"robot.frame: frame 'hand' is not in the model \(frames: .*"
         r"panda_hand_tcp"),
        ("robot.task_axes=[x, pitch]", r"robot.task_axes: 'pitch' is not a task axis \(allowed: "
         r"x, y, z, rx, ry, rz\)"),
        ("references.posture={type: constant, value: [0, 0, 0]}",
         r"references.posture.value: value has 3 entries, 7 needed"),
        ("environment.surface.normal=[0, 0, 0]",
         r"environment.surface.normal: .*normal \[0.0, 0.0, 0.0\] has zero length"),
        ("estimates.surface={type: plane, point: [0, 0, 0.4], normal: [0, 0, 0]}",
         r"estimates.surface.normal: .*zero length"),
        ("controller.K_P0=[1, 2]", r"controller.K_P0: K_P0 has 2 entries, 7 needed"),
        ("controller.K_I0=-1", r"controller.K_I0: .*gains must be finite and >= 0"),
        ("robot.locked_joints=[elbow]", r"robot.locked_joints: 'elbow' is not a movable joint"),
        ("initial.q=[0, 0, 0]", r"initial.q: q has 3 entries, 7 needed"),
        # Union-typed keys: the key names the bad entry, not pydantic's branch names.
        ("robot.locked_joints={panda_finger_joint1: wide}",
         r"robot.locked_joints.panda_finger_joint1: Input should be a valid number"),
        ("robot.locked_joints=[1]", r"robot.locked_joints.0: Input should be a valid string"),
        ("estimates.robot.mass_scale=heavy", r"estimates.robot.mass_scale: Input should be a "
         r"valid number"),
    ],
)  # fmt: skip
def test_bad_arm_input_exits_2_with_one_line(override, message, capsys):
    assert main(["run", PANDA, "--set", override, "--quiet", "--no-plots"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert err.startswith("afsmc-pin: error: ")
    assert re.search(message, err), err
