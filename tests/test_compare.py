"""``afsmc-pin compare``: every controller on one bench; choosing a controller by label."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from afsmc_pin.cli import main
from afsmc_pin.controllers import CONTROLLERS
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment, controller_section
from afsmc_pin.experiments.studies.compare import compare_controllers, default_labels

FIG10 = PROJECT_ROOT / "configs" / "paper" / "fig10_comparison.yaml"
#: The nominal case on a coarse bench: 1 ms plant step and control period, 6 s.
BENCH = (
    "simulation.step=1.0e-3",
    "controller.period=1.0e-3",
    "simulation.duration=6.0",
)
#: Every controller must hold F within ±2 % of F_d = 20 N at the end of the bench.
FORCE_TOLERANCE_N = 0.4


@pytest.fixture(scope="module")
def nominal_comparison(tmp_path_factory):
    out_dir = tmp_path_factory.mktemp("compare")
    return compare_controllers(None, BENCH, None, out_dir, workers=2, progress=False)


def test_every_registered_controller_reaches_the_force_set_point(nominal_comparison):
    assert set(CONTROLLERS.names()) <= set(nominal_comparison.labels)
    for label, result in nominal_comparison.results.items():
        assert result.status == "completed", label
        metrics = result.metrics
        # Measured at 6 s: AFSMC 20.24 N, SMC1/SMC2/ideal 20.18-20.20 N, hybrid and
        # impedance 20.00 N; each inside the ±2 % band since its settling time.
        assert abs(metrics["force_final_N"] - 20.0) < FORCE_TOLERANCE_N, label
        assert metrics["force_settling_time_s"] is not None, label


def test_comparison_writes_one_table_row_and_one_run_per_controller(nominal_comparison):
    out_dir = nominal_comparison.out_dir
    with (out_dir / "results.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    assert [row["controller.type"] for row in rows] == list(nominal_comparison.labels)
    for row, result in zip(rows, nominal_comparison.results.values(), strict=True):
        metrics = json.loads((result.out_dir / "metrics.json").read_text())
        assert float(row["force_final_N"]) == pytest.approx(metrics["force_final_N"])
        log = nominal_comparison.log(row["controller.type"])
        assert log[1]["controller"] == row["controller.type"]
        assert float(log[0]["F"][-1, 0]) == pytest.approx(metrics["force_final_N"])
    table = nominal_comparison.markdown().splitlines()
    assert len(table) == 2 + len(rows)
    assert (out_dir / "comparison.md").read_text().count("| completed |") == len(rows)
    for plot in ("force", "force_error", "position", "torques"):
        assert (out_dir / f"{plot}.png").stat().st_size > 1000


def test_compare_cli_prints_the_table(tmp_path, capsys):
    args = ["compare", "--controllers", "hybrid_pid, impedance", "--out", str(tmp_path)]
    overrides = ["--set", "simulation.duration=0.3"]
    assert main([*args, *overrides, "--quiet", "--no-plots", "--workers", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("| controller | status | F overshoot [%]")
    assert lines[2].startswith("| hybrid_pid | completed |")
    assert lines[3].startswith("| impedance | completed |")
    assert not (tmp_path / "force.png").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--controllers", "afsmc,foo"], "--controllers: unknown controller 'foo' (known: afsmc"),
        (["--controllers", "smc1,smc1"], "--controllers: 'smc1' is listed twice"),
        (["--set", "controllers.smc2.K_q=1"], "controllers.smc2.K_q: unknown key"),
        (["--controllers", ","], "--controllers: no controller to compare"),
        (
            ["--controllers", "afsmc,smc1", "--set", "controller.K_P0=150"],
            "controller.K_P0: unknown key (allowed in 'controller': period, bandwidth, "
            "friction_compensation, friction_velocity, lambda, singular_threshold, max_damping, "
            "posture_term, coordinates, K_D, K_p, switching, boundary_layer), for 'smc1' (keys "
            "under 'controller' apply to every compared",
        ),
    ],
)
def test_bad_comparisons_are_one_line_errors_before_anything_runs(tmp_path, capsys, args, message):
    assert main(["compare", *args, "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_controller_type_picks_the_labelled_section_and_controller_keys_win():
    config, _ = load_config(None, ["controller.type=smc2", "controllers.smc2.K_p=5"])
    assert controller_section(config) == {
        "type": "smc2",
        "lambda": 1.0,
        "K_D": 1000.0,
        "K_p": 5,
        "period": 2e-4,
    }
    config, _ = load_config(None, ["controller.K_P0=150"])
    section = controller_section(config)
    assert section["K_P0"] == 150 and section["K_I0"] == 10000.0  # Table 2 from controllers
    config, _ = load_config(None, ["controllers.narrow={type: smc2, boundary_layer: 0.01}"])
    assert controller_section(config, "narrow")["type"] == "smc2"
    assert "narrow" in default_labels(config)


def test_a_key_the_chosen_controller_lacks_is_an_error_naming_it():
    config, base_dir = load_config(None, ["controller.type=hybrid_pid", "controller.K_P0=150"])
    with pytest.raises(ConfigError, match=r"^controller.K_P0: unknown key .*force_kp"):
        build_experiment(config, base_dir)


def test_fig10_runs_every_controller_on_the_uncertain_model():
    config, base_dir = load_config(FIG10)
    assert default_labels(config)[:3] == ["afsmc", "smc1", "smc2"]
    for label in config.controllers:
        experiment = build_experiment(config, base_dir, label)
        assert experiment.controller.registered_name == label
        assert experiment.controller_section["period"] == 2e-4
        true_mass = sum(inertia.mass for inertia in experiment.robot.model.inertias)
        believed = sum(inertia.mass for inertia in experiment.estimated_robot.model.inertias)
        np.testing.assert_allclose(believed, 0.9 * true_mass, rtol=1e-9)
        assert experiment.environment_estimate.stiffness == pytest.approx(1.5e4)
    smc2 = build_experiment(config, base_dir, "smc2").controller_section
    assert smc2["switching"] == "tanh" and smc2["boundary_layer"] == 0.05


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("controllers.smc1.K_DD=5", r"^controllers.smc1.K_DD: unknown key .*K_D, K_p"),
        ("controllers.smc1.boundary_layer=0.1", r"^controllers.smc1: .*not 'sign'"),
        ("controllers.bogus.K_D=5", r"^controllers.bogus: unknown controller 'bogus'"),
        ("controllers.narrow={type: smc3}", r"^controllers.narrow.type: unknown controller"),
    ],
)
def test_run_checks_the_controller_entries_it_does_not_run(override, message):
    # AFSMC runs; a bad smc1 entry must not pass unnoticed until compare reaches it.
    config, base_dir = load_config(FIG10, [override])
    with pytest.raises(ConfigError, match=message):
        build_experiment(config, base_dir)


def test_controller_keys_apply_only_to_the_entries_that_have_them():
    # K_P0 is AFSMC's: the smc1/smc2/ideal entries of fig10 are still valid with it.
    config, base_dir = load_config(FIG10, ["controller.K_P0=150"])
    assert build_experiment(config, base_dir).controller_section["K_P0"] == 150
    # switching: sign is meant for smc1, which runs; fig10's smc2 entry (tanh only) is
    # valid on its own and does not fail the run.
    config, base_dir = load_config(FIG10, ["controller.type=smc1", "controller.switching=sign"])
    assert build_experiment(config, base_dir).controller_section["switching"] == "sign"
    # An entry that is valid only with a key under controller passes too.
    config, base_dir = load_config(
        FIG10,
        [
            "controllers.smc1.boundary_layer=0.1",
            "controller.switching=tanh",
            "controller.type=smc2",
        ],
    )
    assert build_experiment(config, base_dir).controller_section["switching"] == "tanh"


def test_an_output_path_that_is_a_file_is_a_one_line_error(tmp_path, capsys):
    taken = tmp_path / "taken"
    taken.write_text("")
    args = ["compare", "--controllers", "hybrid_pid", "--out", str(taken), "--quiet"]
    assert main([*args, "--set", "simulation.duration=0.01", "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert (
        f"afsmc-pin: error: --out: '{taken}' is a file" in err
        and len(err.strip().splitlines()) == 1
    )
