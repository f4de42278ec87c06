"""The examples run as scripts."""

from __future__ import annotations

import subprocess
import sys

import pytest

from afsmc_pin.experiments.config import PROJECT_ROOT


def test_nominal_two_link_example_runs_and_plots(tmp_path):
    script = PROJECT_ROOT / "examples" / "nominal_two_link.py"
    out = tmp_path / "plot.png"
    process = subprocess.run(
        [sys.executable, str(script), "--duration", "0.3", "--out", str(out)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert process.returncode == 0, process.stderr
    assert process.stdout.startswith("completed: F(end) = ")
    assert out.stat().st_size > 1000


def test_mujoco_stiffness_example_measures_k_within_5_percent():
    pytest.importorskip("mujoco")
    script = PROJECT_ROOT / "examples" / "mujoco_stiffness_two_link.py"
    process = subprocess.run(
        [sys.executable, str(script), "--settle", "0.4", "--stiffness", "1e4", "--push", "20"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert process.returncode == 0, process.stderr
    row = process.stdout.strip().splitlines()[-1].strip("|").split("|")
    assert float(row[0]) == 1e4 and abs(float(row[-1])) < 5.0


def test_joint_friction_example_prints_both_plants_beside_the_exact_motion():
    pytest.importorskip("mujoco")
    script = PROJECT_ROOT / "examples" / "joint_friction_two_link.py"
    process = subprocess.run(
        [sys.executable, str(script), "--step", "5e-4"], capture_output=True, text=True,
        check=False,
    )  # fmt: skip
    assert process.returncode == 0, process.stderr
    rows = [line.strip("|").split("|") for line in process.stdout.splitlines()
            if line.startswith("| 1 |")]  # fmt: skip
    assert len(rows) == 6
    for _, _, exact, pinocchio, mujoco in rows:
        scale = max(float(exact), 1e-3)
        assert abs(float(pinocchio) - float(exact)) < 0.02 * scale
        assert abs(float(mujoco) - float(exact)) < 0.02 * scale
