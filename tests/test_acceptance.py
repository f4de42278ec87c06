"""Acceptance of arms × controllers: the criteria and the command."""

from __future__ import annotations

import pytest

from afsmc_pin.cli import main
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.studies.acceptance import judge, verdict_cell
from afsmc_pin.experiments.studies.sweep import SweepCase
from afsmc_pin.experiments.studies.sweep_case import CaseResult

CASE = SweepCase(0, {"controller.type": "afsmc"})


def metrics(**changes):
    base = {
        "force_final_N": 10.0,
        "force_desired_final_N": 10.0,
        "force_steady_mean_abs_error_N": 0.2,
        "position_max_abs_error_after_3s_m": {"x": 1e-3, "y": 2e-3, "z": 0.0, "rx": 0.3},
        "contact_loss_time_s": None,
        "first_contact_time_s": 0.0,
        "joint_limit_violations": [],
    }
    return {**base, **changes}


def test_a_run_passes_with_2_percent_force_error_and_2_mm_path_error():
    verdict = judge(CaseResult(CASE, "completed", "", metrics(), None))
    assert verdict.passed and verdict.failures == ()
    assert verdict.force_error_percent == 2.0 and verdict.tangential_error_mm == 2.0
    assert verdict.orientation_error_deg is None  # no rotation axis measured


def test_the_orientation_is_judged_when_the_task_has_rotation_axes():
    """Within 5° passes and shows in the cell; a task without rotation axes has None."""
    run = metrics(orientation_error_max_after_3s_deg=2.9)
    verdict = judge(CaseResult(CASE, "completed", "", run, None))
    assert verdict.passed and verdict.orientation_error_deg == 2.9
    assert verdict_cell(verdict) == "✓ 2 % / 2 mm / 2.9°"
    assert verdict_cell(judge(CaseResult(CASE, "completed", "", metrics(), None))) == "✓ 2 % / 2 mm"


def test_each_criterion_fails_on_its_own():
    assert judge(CaseResult(CASE, "completed", "", metrics(force_steady_mean_abs_error_N=0.6),
                            None)).failures == ("force error 6 %",)  # fmt: skip
    path = metrics(position_max_abs_error_after_3s_m={"x": 6e-3, "rx": 0.0})
    assert judge(CaseResult(CASE, "completed", "", path, None)).failures == ("path error 6 mm",)
    limits = metrics(joint_limit_violations=["joint2"])
    assert judge(CaseResult(CASE, "completed", "", limits, None)).failures == ("joint limits",)
    rolled = metrics(orientation_error_max_after_3s_deg=67.0)
    assert judge(CaseResult(CASE, "completed", "", rolled, None)).failures == (
        "orientation error 67°",
    )
    lost = judge(CaseResult(CASE, "contact_lost", "contact lost at t = 1 s", metrics(), None))
    assert not lost.passed and lost.failures == ("contact_lost: contact lost at t = 1 s",)


def test_the_force_error_is_judged_against_the_set_point_not_the_force_reached():
    # The same 0.52 N error, F_d = 10 N: 5.2 % whether the force ends at 10.6 N or 10.0 N.
    for final in (10.6, 10.0, 9.5):
        run = metrics(force_final_N=final, force_steady_mean_abs_error_N=0.52)
        verdict = judge(CaseResult(CASE, "completed", "", run, None))
        assert verdict.failures == ("force error 5.2 %",) and verdict.force_error_percent == 5.2
    # ... and 4.7 % of an 11 N set-point passes wherever the force ends.
    for final in (10.6, 11.4):
        run = metrics(force_desired_final_N=11.0, force_final_N=final,
                      force_steady_mean_abs_error_N=0.52)  # fmt: skip
        assert judge(CaseResult(CASE, "completed", "", run, None)).passed


def long_metrics(**changes):
    base = {
        "task_force_error_max_N": 0.1,
        "task_force_tolerance_N": 0.5,
        "task_position_error_max_m": 1e-3,
        "null_space_posture_drift_rad_per_min": 1e-4,
        "contact_loss_time_s": None,
        "first_contact_time_s": 0.0,
        "joint_limit_violations": [],
    }
    return {**base, **changes}


def test_a_long_run_is_judged_on_its_last_half_and_its_posture_drift():
    verdict = judge(CaseResult(CASE, "completed", "", long_metrics(), None), long_horizon=True)
    assert verdict.passed and verdict.force_error_max_N == 0.1
    assert verdict.tangential_error_mm == 1.0 and verdict.posture_drift_mrad_per_min == 0.1

    def failures(**changes):
        result = CaseResult(CASE, "completed", "", long_metrics(**changes), None)
        return judge(result, long_horizon=True).failures

    assert failures(task_force_error_max_N=0.6) == ("|F - F_d| 0.6 N > 0.5 N (last half)",)
    assert failures(task_position_error_max_m=6e-3) == ("path error 6 mm (last half)",)
    assert failures(null_space_posture_drift_rad_per_min=0.02) == ("posture drift 20 mrad/min",)
    assert failures(null_space_posture_drift_rad_per_min=None) == ()  # n ≤ m: no self-motion
    assert failures(task_orientation_error_max_deg=5.5) == ("orientation error 5.5° (last half)",)
    assert failures(task_orientation_error_max_deg=None) == ()  # no rotation axis


def test_a_long_run_shows_its_orientation_and_an_unmeasured_drift():
    run = long_metrics(task_orientation_error_max_deg=0.25)
    verdict = judge(CaseResult(CASE, "completed", "", run, None), long_horizon=True)
    assert verdict_cell(verdict) == "✓ 0.1 N / 1 mm / 0.25° / 0.1 mrad/min"
    unmeasured = long_metrics(
        null_space_posture_drift_rad_per_min=None, null_space_posture_drift_method="not measured"
    )
    verdict = judge(CaseResult(CASE, "completed", "", unmeasured, None), long_horizon=True)
    assert verdict.passed and verdict_cell(verdict) == "✓ 0.1 N / 1 mm / drift not measured"


def test_the_command_writes_the_arm_by_controller_table(tmp_path, capsys):
    config = PROJECT_ROOT / "configs" / "arms" / "example_robot_data" / "ur5.yaml"
    argv = [
        "acceptance",
        str(config),
        "--controllers",
        "smc2",
        "--quiet",
        "--out",
        str(tmp_path),
        "--set",
        "simulation.duration=3.2",
        "--set",
        "references.position=null",
    ]
    assert main(argv) == 0
    table = (tmp_path / "acceptance.md").read_text()
    assert "| experiment | smc2 |" in table and "| ur5 | ✓ " in table
    assert "1 of 1 runs pass" in table
    # The recorded command makes the table again: the overrides are part of it.
    assert table.startswith(f"`afsmc-pin acceptance {config} --controllers smc2 --set "
                            "simulation.duration=3.2 --set references.position=null`")  # fmt: skip
    assert (tmp_path / "ur5" / "results.csv").is_file()


def test_a_long_horizon_acceptance_runs_long_and_judges_the_last_half(tmp_path):
    config = PROJECT_ROOT / "configs" / "arms" / "planar3_wall.yaml"
    argv = ["acceptance", str(config), "--controllers", "ideal", "--quiet", "--out",
            str(tmp_path), "--duration", "4"]  # fmt: skip
    assert main(argv) == 0
    table = (tmp_path / "acceptance.md").read_text()
    assert f"`afsmc-pin acceptance {config} --controllers ideal --duration 4`" in table
    assert "4 s runs, judged from 2 s" in table and "mrad/min" in table
    with pytest.raises(SystemExit) as exit_info:  # a duration must be > 0
        main([*argv[:-1], "0"])
    assert exit_info.value.code == 2


def test_the_help_shows_one_percent_sign(capsys):
    # argparse does not %-format a description: "%%" would be printed as it is
    with pytest.raises(SystemExit):
        main(["acceptance", "--help"])
    out = capsys.readouterr().out
    assert "%%" not in out and "5 % of F_d" in " ".join(out.split())
