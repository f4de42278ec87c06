"""``afsmc-pin run``: outputs, exit codes, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.simulation import LOG_FIELDS, load_log

SHORT = ["--set", "simulation.duration=0.2", "--quiet"]


def test_run_writes_log_metrics_config_and_plots(tmp_path, capsys):
    # 0.2 s of a 20 N task: the force is still rising, so the task is missed (exit 3).
    assert main(["run", *SHORT, "--out", str(tmp_path)]) == EXIT_TASK_MISSED
    out = capsys.readouterr().out
    assert "running 'paper_nominal'" in out
    assert "force_final_N" in out
    arrays, meta = load_log(tmp_path / "log.npz")
    assert set(LOG_FIELDS) <= set(arrays)
    n_rows = int(round(0.2 / 2e-4)) + 1
    assert arrays["t"].shape == (n_rows,)
    assert arrays["q"].shape == arrays["tau"].shape == arrays["s"].shape == (n_rows, 2)
    assert arrays["x"].shape == arrays["x_d"].shape == (n_rows, 2)
    assert arrays["F"].shape == arrays["F_d"].shape == (n_rows, 1)
    assert meta["axes"] == ["x", "z"] and meta["status"] == "completed"
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    for key in (
        "force_overshoot_percent", "force_settling_time_s", "force_steady_mean_abs_error_N",
        "force_max_N", "position_max_abs_error_after_3s_m", "torque_max_abs_Nm",
        "torque_total_variation_after_0.1s_Nm_per_s", "contact_loss_time_s", "wall_time_s",
        "simulated_time_s",
    ):  # fmt: skip
        assert key in metrics
    assert metrics["force_max_N"] == pytest.approx(float(np.max(arrays["F"])))
    resolved = yaml.safe_load((tmp_path / "config.yaml").read_text())
    assert resolved["simulation"]["duration"] == 0.2
    assert resolved["controller"]["K_P0"] == 1000.0
    for plot in ("force", "position", "torques", "joints", "sliding", "adaptation"):
        assert (tmp_path / f"{plot}.png").stat().st_size > 1000


def test_resolved_config_reruns_to_the_same_log(tmp_path):
    assert main(["run", *SHORT, "--no-plots", "--out", str(tmp_path / "a")]) == EXIT_TASK_MISSED
    assert main(["run", str(tmp_path / "a" / "config.yaml"), "--quiet", "--no-plots",
                 "--out", str(tmp_path / "b")]) == EXIT_TASK_MISSED  # fmt: skip
    first, _ = load_log(tmp_path / "a" / "log.npz")
    second, _ = load_log(tmp_path / "b" / "log.npz")
    for key in first:
        np.testing.assert_array_equal(first[key], second[key], err_msg=key)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "controller.typo=1"], "controller.typo: unknown key"),
        (["missing.yaml"], "config: file 'missing.yaml' does not exist"),
        (["--set", "robot.frame=hand"], "robot.frame: frame 'hand' is not in the model"),
        (["--set", "controller.type=nope"], "unknown controller 'nope' (known: "),
        (["--set", "initial.q=[1]"], "initial.q: q has 1 entries, 2 needed"),
    ],
)
def test_bad_input_exits_2_with_one_line(args, message, capsys):
    assert main(["run", *args, "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("afsmc-pin: error: ")
    assert message in err
    assert len(err.splitlines()) == 1


def test_bad_input_from_a_shell_has_no_traceback(tmp_path):
    process = subprocess.run(
        [sys.executable, "-m", "afsmc_pin.cli", "run", "--set", "environment.contact.stiffness=-5"],
        capture_output=True, text=True, cwd=tmp_path, check=False,
    )  # fmt: skip
    assert process.returncode == 2
    assert "Traceback" not in process.stderr
    assert process.stderr.strip().splitlines() == [
        "afsmc-pin: error: environment.contact.stiffness: Input should be greater than 0 (got -5)"
    ]


def test_usage_error_exits_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["run", "--no-such-flag"])
    assert info.value.code == 2


def test_diverged_run_exits_1_and_keeps_the_log(tmp_path, capsys):
    code = main(["run", "--set", "controller.sign=-1", "--set", "simulation.duration=0.5",
                 "--quiet", "--no-plots", "--out", str(tmp_path)])  # fmt: skip
    assert code == 1
    assert "simulation diverged at t =" in capsys.readouterr().err
    arrays, meta = load_log(tmp_path / "log.npz")
    assert meta["status"] == "diverged" and arrays["t"].size > 10


def test_closed_output_pipe_stops_quietly(tmp_path):
    """``afsmc-pin run | head -1``: the reader leaves early; no BrokenPipeError traceback."""
    command = [sys.executable, "-m", "afsmc_pin.cli", "run", "--out", str(tmp_path)]
    command += ["--set", "simulation.duration=0.05", "--quiet", "--no-plots"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # the reader is gone before the first line is written
    stderr = process.stderr.read().decode()
    assert process.wait(timeout=120) == 0, stderr
    assert "Traceback" not in stderr


def test_a_run_that_never_touches_the_surface_warns(tmp_path, capsys):
    overrides = ["environment.surface.point=[1.5, 0, 0]", "simulation.duration=0.05"]
    args = ["run", "--out", str(tmp_path), "--quiet", "--no-plots"]
    assert main(args + [item for o in overrides for item in ("--set", o)]) == EXIT_TASK_MISSED
    assert "warning: the tool never touched the surface" in capsys.readouterr().err
    assert json.loads((tmp_path / "metrics.json").read_text())["first_contact_time_s"] is None


@pytest.mark.parametrize(
    "command",
    [
        ["compare"],
        ["reproduce", "--quick"],
        ["sweep", str(PROJECT_ROOT / "configs" / "paper" / "fig06_stiffness.yaml")],
    ],
)
def test_zero_workers_is_a_one_line_error(command, tmp_path, capsys):
    assert main([*command, "--workers", "0", "--out", str(tmp_path)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    (line,) = err.strip().splitlines()
    assert line.startswith("afsmc-pin: error: --workers: must be at least 1 and at most ")
    assert line.endswith("got 0)")
