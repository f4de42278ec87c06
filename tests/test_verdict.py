"""The task verdict (``task: met | missed``) and the true contact force it judges."""

from __future__ import annotations

import json

import numpy as np
import pytest

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.experiments.config import DEFAULT_CONFIG, TaskCriteria, load_config
from afsmc_pin.experiments.runs.run import run_experiment
from afsmc_pin.experiments.runs.verdict import judge_task
from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.experiments.studies.sweep_runner import run_sweep

#: The paper's arm stretched almost straight against a wall at x1 = 0.8635 m (issue 13).
STRETCHED = [
    "initial.task_position=[0.8635, 0.0]",
    "environment.surface.point=[0.8635, 0, 0]",
    "references.position.initial=[0.8635, 0]",
    "references.position.final=[0.8635, 0]",
    "simulation.duration=1.0",
]


def _log(F, F_d, x_error=0.0, duration=2.0):
    t = np.linspace(0.0, duration, len(F))
    arrays = {"t": t, "F": np.c_[F], "F_d": np.c_[F_d]}
    return arrays, np.c_[np.full(len(t), x_error), np.zeros(len(t))]


def test_a_force_within_its_band_at_the_end_meets_the_task():
    F = np.r_[np.zeros(50), np.full(51, 19.8)]  # far off early, within 5 % of 20 N late
    arrays, error = _log(F, np.full(101, 20.0))
    verdict = judge_task(arrays, ["x", "z"], error, "completed", TaskCriteria())
    assert verdict.met and verdict.reasons == []
    assert verdict.force_tolerance == pytest.approx(1.0)  # 5 % of 20 N
    assert verdict.force_error_max == pytest.approx(0.2)
    assert verdict.window_start == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("F_late", "x_error", "status", "reason"),
    [
        (18.5, 0.0, "completed", "|F - F_d| reached 1.5 N"),
        (20.0, 0.02, "completed", "tangential position error reached 0.02 m"),
        (20.0, 0.0, "diverged", "did not complete (status diverged)"),
    ],
)
def test_force_position_or_status_outside_the_criteria_misses_the_task(
    F_late, x_error, status, reason
):
    arrays, error = _log(np.full(101, F_late), np.full(101, 20.0), x_error)
    verdict = judge_task(arrays, ["x", "z"], error, status, TaskCriteria())
    assert not verdict.met
    assert any(reason in text for text in verdict.reasons), verdict.reasons
    assert verdict.as_metrics()["task"] == "missed"


def test_stated_criteria_replace_the_defaults():
    arrays, error = _log(np.full(101, 18.5), np.full(101, 20.0))
    loose = TaskCriteria(force_tolerance=2.0)
    assert judge_task(arrays, ["x", "z"], error, "completed", loose).met
    # A 1 N set-point: the default tolerance is the 0.5 N floor, a stated one replaces it.
    arrays, error = _log(np.full(101, 1.3), np.full(101, 1.0))
    assert judge_task(arrays, ["x", "z"], error, "completed", TaskCriteria()).met
    tight = TaskCriteria(force_tolerance=0.2)
    assert not judge_task(arrays, ["x", "z"], error, "completed", tight).met


def test_the_stretched_arm_stuck_at_5_N_of_20_N_misses_its_task(tmp_path, capsys):
    args = ["run", "--quiet", "--no-plots", "--out", str(tmp_path)]
    code = main([*args, *(item for o in STRETCHED for item in ("--set", o))])
    err = capsys.readouterr().err
    assert code == EXIT_TASK_MISSED == 3
    assert "afsmc-pin: task missed: |F - F_d| reached" in err
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["status"] == "completed" and metrics["task"] == "missed"
    assert metrics["force_final_N"] < 6.0  # the force never gets near 20 N
    assert metrics["task_force_error_max_N"] > 14.0


def test_task_metrics_use_the_true_force_not_the_noisy_measurement():
    config, base_dir = load_config(
        None, ["simulation.duration=0.3", "sensing.force_noise_std=1.0", "seed=3"]
    )
    result = run_experiment(config, base_dir, plots=False)
    F, F_measured = result.arrays["F"][:, 0], result.arrays["F_measured"][:, 0]
    noise = F_measured - F
    assert np.std(noise) == pytest.approx(1.0, rel=0.1)  # σ = 1 N on the sensor only
    metrics, F_d = result.metrics, result.arrays["F_d"][:, 0]
    assert metrics["force_final_N"] == F[-1] != F_measured[-1]
    assert metrics["force_max_N"] == pytest.approx(float(np.max(F)))
    assert metrics["force_steady_mean_abs_error_N"] == pytest.approx(np.mean(np.abs(F - F_d)))
    assert metrics["force_steady_mean_abs_error_measured_N"] == pytest.approx(
        np.mean(np.abs(F_measured - F_d))
    )
    assert metrics["task_force_error_max_N"] == pytest.approx(np.max(np.abs(F - F_d)), rel=1e-12)


def test_without_noise_the_true_and_measured_force_are_equal():
    config, base_dir = load_config(None, ["simulation.duration=0.05"])
    arrays = run_experiment(config, base_dir, plots=False).arrays
    np.testing.assert_array_equal(arrays["F"], arrays["F_measured"])


def test_sweep_rows_carry_the_verdict(tmp_path):
    overrides = {"simulation.duration": 0.02}
    grid = {"task.force_tolerance": [1.0, 30.0]}  # 20 ms: the force is near 0 of 20 N
    sweep = Sweep(DEFAULT_CONFIG, grid=grid, overrides=overrides)
    table = run_sweep(sweep, workers=1, out_dir=tmp_path, progress=False, log_selection=None)
    assert table.column("task") == ["missed", "met"]
    assert "task" in (tmp_path / "results.csv").read_text().splitlines()[0].split(",")


def test_a_run_stopped_before_its_first_row_misses_its_task_without_a_traceback(tmp_path, capsys):
    overrides = ["simulation.guards.max_penetration=1e-6", "initial.task_position=[0.62, 0]"]
    args = ["run", "--quiet", "--no-plots", "--out", str(tmp_path)]
    assert main([*args, *(item for o in overrides for item in ("--set", o))]) == 1
    assert "diverged at t = 0.0000 s" in capsys.readouterr().err
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["task"] == "missed" and "nothing was logged" in metrics["task_reasons"]
