"""Limits from the URDF: torque saturation at the effort limits, joint-limit violations."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.metrics import arm_metrics, joint_limit_violation
from afsmc_pin.robot import RobotModel, TaskSpace

PLANAR3 = PROJECT_ROOT / "configs" / "arms" / "planar3_wall.yaml"
EFFORT = np.array([200.0, 120.0, 60.0])  # planar3.urdf
JOINTS = ["joint1", "joint2", "joint3"]
#: One gain for every joint, as for the paper's heavy arm: far too much for the wrist, so
#: the commanded torque exceeds the effort limits.
STIFF = ["simulation.duration=0.05", "controller.K_P0=1000", "controller.K_I0=10000"]


def run(*overrides: str):
    config, base_dir = load_config(PLANAR3, list(overrides))
    return run_experiment(config, base_dir, plots=False)


def test_torque_is_clipped_at_the_urdf_effort_limits_and_logged():
    result = run(*STIFF, "simulation.torque_limits=urdf")
    tau, saturated = result.arrays["tau"], result.arrays["saturated"]
    assert np.all(np.abs(tau) <= EFFORT + 1e-12)
    # Every clipped entry sits exactly at its limit; the log says which joint and when.
    assert saturated.any()
    np.testing.assert_allclose(
        np.abs(tau[saturated]), np.broadcast_to(EFFORT, tau.shape)[saturated]
    )
    fraction = float(np.mean(saturated.any(axis=1)))
    assert result.metrics["torque_saturated_fraction"] == pytest.approx(fraction)
    assert fraction > 0.1
    clipped = [name for name, hit in zip(JOINTS, saturated.any(axis=0), strict=True) if hit]
    assert result.metrics["torque_saturated_joints"] == clipped != []


def test_the_run_command_warns_when_the_limits_act(tmp_path, capsys):
    args = ["run", str(PLANAR3), "--quiet", "--no-plots", "--out", str(tmp_path)]
    for override in STIFF:
        args += ["--set", override]
    assert main(args) == EXIT_TASK_MISSED  # 0.05 s: the force has not settled yet
    err = capsys.readouterr().err
    assert "warning: torque clipped at the URDF effort limits in " in err
    assert "% of the control steps, more than simulation.max_saturated_fraction = 5 %" in err
    assert "(joints: joint1" in err
    assert (
        main([*args, "--set", "simulation.duration=0.002", "--set", "controller.K_P0=1"])
        == EXIT_TASK_MISSED
    )
    assert "torque clipped" not in capsys.readouterr().err


def test_without_limits_the_commanded_torque_is_applied():
    result = run(*STIFF, "simulation.torque_limits=none", "simulation.duration=0.002")
    assert np.any(np.abs(result.arrays["tau"]) > EFFORT)
    assert not result.arrays["saturated"].any()
    assert result.metrics["torque_saturated_fraction"] == 0.0


def test_urdf_limits_need_an_effort_limit_for_every_joint(tmp_path):
    urdf = (PROJECT_ROOT / "urdf" / "planar3.urdf").read_text().replace('effort="60"', 'effort="0"')
    (tmp_path / "planar3.urdf").write_text(urdf)
    with pytest.raises(ConfigError, match=r"simulation.torque_limits: .*\['joint3'\] have none"):
        run("simulation.torque_limits=urdf", f"robot.urdf={tmp_path / 'planar3.urdf'}")


def test_joint_limit_violation_is_the_largest_excursion_per_joint():
    lower, upper = np.array([-1.0, 0.0]), np.array([1.0, 2.0])
    q = np.array([[0.0, 1.0], [1.3, -0.2], [-1.1, 2.05], [0.5, 1.0]])
    np.testing.assert_allclose(joint_limit_violation(q, lower, upper), [0.3, 0.2])
    np.testing.assert_allclose(joint_limit_violation(q[[0, 3]], lower, upper), [0.0, 0.0])


def test_arm_metrics_name_the_joints_that_left_their_limits():
    robot = RobotModel.from_urdf(PROJECT_ROOT / "urdf" / "planar3.urdf")
    task = TaskSpace(robot, "tool", ["x", "z"])
    q = np.array([[0.1, 0.2, 0.3], [0.1, 3.3, 0.3]])  # joint2 beyond its 3.1416 rad limit
    arrays = {"q": q, "q_d": q.copy(), "saturated": np.zeros((2, 3), dtype=bool)}
    metrics = arm_metrics(arrays, robot, task)
    assert metrics["joint_limit_violations"] == ["joint2"]
    assert metrics["joint_limit_violation_max_rad"] == pytest.approx(3.3 - 3.1416)
    assert metrics["null_space_posture_error_final_rad"] == pytest.approx(0.0, abs=1e-12)


def test_a_joint_beyond_its_urdf_range_stops_the_run_as_diverged(tmp_path):
    """simulation.joint_limits: stop (default); the log so far is kept. 'warn' goes on."""
    from afsmc_pin.experiments.config import load_config
    from afsmc_pin.experiments.runs.build import build_experiment
    from afsmc_pin.experiments.runs.run import simulate_experiment

    # The paper's arm at rest with the wall far away and no torque: it falls through -π.
    overrides = [
        "environment.surface.point=[5.0, 0.0, 0.0]", "initial.task_position=null",
        "initial.q=[-3.0, 0.2]", "simulation.duration=2.0", "simulation.step=1e-3",
        "controller.period=1e-3", "controllers.afsmc.K_P0=0", "controllers.afsmc.K_I0=0",
        "controllers.afsmc.theta0=[0, 0, 0, 0, 0, 0]", "simulation.on_contact_loss=continue",
    ]  # fmt: skip
    config, base = load_config(None, overrides)
    stopped = simulate_experiment(build_experiment(config, base), tmp_path / "stop")
    assert stopped.status == "diverged"
    assert "joint joint2 at -3.142 left its URDF range [-3.142, 3.142]" in stopped.message
    assert (tmp_path / "stop" / "log.npz").is_file()
    assert stopped.metrics["force_overshoot_percent"] is None  # stopped early: no overshoot
    config, base = load_config(None, [*overrides, "simulation.joint_limits=warn"])
    warned = simulate_experiment(build_experiment(config, base))
    assert warned.status == "completed"
    assert "joint2" in warned.metrics["joint_limit_violations"]
    assert any("left their URDF range" in warning for warning in warned.metrics["warnings"])
