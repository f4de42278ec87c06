"""The examples run as scripts."""

from __future__ import annotations

import re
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


def test_realtime_loop_runs_the_panda_in_another_process_and_reports_its_timing():
    pytest.importorskip("mujoco")
    script = PROJECT_ROOT / "examples" / "realtime_loop.py"
    process = subprocess.run(
        [sys.executable, str(script), "--duration", "0.5"],
        capture_output=True, text=True, check=False, timeout=600,
    )  # fmt: skip
    assert process.returncode == 0, process.stderr
    lines = process.stdout.splitlines()
    assert lines[0] == "500 ticks at 1000 Hz wall clock, 0.5 s"
    missed, of = re.fullmatch(r"deadline misses: (\d+) of (\d+)", lines[1]).groups()
    assert int(of) == 500 and int(missed) <= 500
    for name in ("compute_torque", "controller cycle", "robot round trip"):
        row = next(line for line in lines if line.startswith(f"| {name}"))
        p50, p99, peak = map(float, row.rsplit("|", 2)[1].split("/"))
        assert 0 < p50 <= p99 <= peak
    assert lines[-1] == "task: not judged (a run shorter than 3 s)"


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
