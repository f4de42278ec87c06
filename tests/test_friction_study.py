"""The joint-friction study: its overrides, its verdict, its cells and the command."""

from __future__ import annotations

import pytest

from afsmc_pin.cli import main
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.studies.friction_study import (
    JointDynamics,
    replace_block,
    stick_slip_note,
    study_overrides,
    study_verdict,
)
from afsmc_pin.experiments.studies.sweep import SweepCase
from afsmc_pin.experiments.studies.sweep_case import CaseResult

CASE = SweepCase(0, {"controller.type": "afsmc"})
NOMINAL = str(PROJECT_ROOT / "configs" / "paper" / "nominal.yaml")


def metrics(**changes):
    base = {
        "task": "met",
        "task_force_error_max_N": 0.2,
        "task_force_tolerance_N": 1.0,
        "force_final_N": 20.0,
        "force_desired_final_N": 20.0,
        "force_steady_mean_abs_error_N": 0.2,
        "position_max_abs_error_after_3s_m": {"x": 1e-3, "z": 0.0},
        "contact_loss_time_s": None,
        "first_contact_time_s": 0.0,
        "joint_limit_violations": [],
        "stick_slip_force_range_N": [17.5, 22.25],
        "stick_slip_amplitude_N": 2.375,
        "stick_slip_frequency_Hz": 0.6,
        "joint_stuck_fraction": [0.46, 0.92, 0.1, 0.5],
    }
    return {**base, **changes}


def test_the_overrides_put_the_joints_on_the_plant_and_tell_the_controller_if_known():
    dynamics = JointDynamics(coulomb=1.0, static=1.5, viscous=0.1, armature=0.2)
    unknown = study_overrides(dynamics, 10.0, known=False)
    assert unknown == {
        "simulation.duration": 10.0,
        "robot.friction": {"coulomb": 1.0, "viscous": 0.1, "static": 1.5},
        "robot.armature": 0.2,
        "controller.friction_compensation": False,
    }
    known = study_overrides(dynamics, 10.0, known=True)
    assert known["estimates.robot.friction"] == unknown["robot.friction"]
    assert known["estimates.robot.armature"] == 0.2
    assert known["controller.friction_compensation"] is True


def test_a_run_that_misses_its_task_fails_though_its_mean_error_passes():
    """A stick-slip cycle averages out in the mean error but not in max |F − F_d|."""
    passing = study_verdict(CaseResult(CASE, "completed", "", metrics(), None))
    assert passing.passed
    missed = metrics(task="missed", task_force_error_max_N=2.5)
    verdict = study_verdict(CaseResult(CASE, "completed", "", missed, None))
    assert not verdict.passed and verdict.failures == ("max |F − F_d| 2.5 N > 1 N",)
    lost = study_verdict(CaseResult(CASE, "contact_lost", "at 1 s", metrics(task="missed"), None))
    assert lost.failures == ("contact_lost: at 1 s",)


def test_a_failing_cell_says_how_the_force_sticks_and_slips():
    note = stick_slip_note(metrics())
    assert note == "F 17.5–22.2 N (±2.4 N at 0.6 Hz), j1–2, j4 stuck 46–92 %"
    assert stick_slip_note(metrics(joint_stuck_fraction=[0.0, 0.3])) == (
        "F 17.5–22.2 N (±2.4 N at 0.6 Hz), j2 stuck 30 %"
    )
    assert stick_slip_note({}) == ""


def test_a_block_of_a_document_is_replaced_and_a_missing_one_is_an_error():
    text = "a\n<!-- friction-study -->\nold\n<!-- /friction-study -->\nb\n"
    assert replace_block(text, "friction-study", "new\n") == (
        "a\n<!-- friction-study -->\nnew\n<!-- /friction-study -->\nb\n"
    )
    with pytest.raises(ConfigError, match=r"^--readme: has no block '<!-- friction-study-known"):
        replace_block(text, "friction-study-known", "new")


def test_the_command_writes_the_table_and_the_readme_block(tmp_path, capsys):
    readme = tmp_path / "README.md"
    readme.write_text("intro\n<!-- friction-study -->\n<!-- /friction-study -->\nend\n")
    out = tmp_path / "study"
    code = main([
        "friction", NOMINAL, "--controllers", "hybrid_pid", "--duration", "0.3",
        "--coulomb", "2", "--out", str(out), "--readme", str(readme), "--quiet",
    ])  # fmt: skip
    printed = capsys.readouterr().out
    assert code == 1  # 0.3 s cannot meet the acceptance criteria (no path after 3 s, ...)
    assert "| nominal | ✗" in printed
    assert "Coulomb 2 N·m, viscous 0.1 N·m·s/rad, armature 0.1 kg·m² on every joint" in printed
    table = (out / "friction.md").read_text()
    # The line beside the numbers makes them again: configs, options and --set overrides.
    assert table.startswith(f"`afsmc-pin friction {NOMINAL} --coulomb 2 --duration 0.3 "
                            "--controllers hybrid_pid`")  # fmt: skip
    assert table in readme.read_text() and readme.read_text().endswith("end\n")
    assert (out / "nominal" / "results.csv").is_file()
    assert main(["friction", NOMINAL, "--coulomb", "-1", "--out", str(out), "--quiet"]) == 2
    assert "--coulomb: must be >= 0 (got -1.0)" in capsys.readouterr().err
