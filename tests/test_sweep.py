"""Sweeps: cases from a grid and a list, validation, parallel runs, dedup, the results CSV."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import yaml

from afsmc_pin.cli import main
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.experiments.studies import sweep_runner as sweep_module
from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.experiments.studies.sweep_case import LogSelection
from afsmc_pin.experiments.studies.sweep_runner import run_sweep, run_sweeps
from afsmc_pin.simulation import load_log

#: A few control steps at a coarse step: enough to tell cases apart.
SHORT = {"simulation.duration": 0.03, "simulation.step": 1e-3, "controller.period": 1e-3}


def write_sweep(tmp_path, name="sweep", **spec):
    data = {"base": str(DEFAULT_CONFIG), "overrides": SHORT, **spec}
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_grid_is_a_product_with_the_last_key_fastest_and_cases_combine_with_it():
    sweep = Sweep(
        DEFAULT_CONFIG,
        grid={
            "controller.K_P0": [100, 200],
            "sensing.force_rate": ["model", "filtered_derivative"],
        },
        cases=[{"controller.lambda": 1.0}, {"controller.lambda": 2.0}],
        overrides=SHORT,
    )
    cases = sweep.expand()
    assert [c.index for c in cases] == list(range(8))
    assert cases[0].overrides == {
        "controller.lambda": 1.0, "controller.K_P0": 100, "sensing.force_rate": "model",
    }  # fmt: skip
    assert cases[1].overrides["sensing.force_rate"] == "filtered_derivative"
    assert cases[2].overrides["controller.K_P0"] == 200
    assert cases[4].overrides["controller.lambda"] == 2.0
    config = sweep.case_config(cases[3])
    assert config.controller["K_P0"] == 200 and config.sensing.force_rate == "filtered_derivative"
    assert config.simulation.duration == 0.03


def test_a_misspelled_key_in_any_case_stops_the_sweep_naming_the_case():
    with pytest.raises(ConfigError, match="case 1") as error:
        Sweep(DEFAULT_CONFIG, grid={"sensing.force_rate": ["model", "finite_difference"]})
    assert "sensing.force_rate" in str(error.value)
    with pytest.raises(ConfigError, match="no values"):
        Sweep(DEFAULT_CONFIG, grid={"controller.K_P0": []})


def test_a_sweep_file_with_an_unknown_key_is_rejected(tmp_path):
    path = write_sweep(tmp_path, grids={"controller.K_P0": [1]})
    with pytest.raises(ConfigError, match="grids"):
        Sweep.from_yaml(path)


def test_parallel_and_serial_sweeps_give_the_same_table_in_case_order(tmp_path):
    sweep = Sweep(DEFAULT_CONFIG, grid={"controller.K_P0": [100.0, 300.0, 1000.0]}, overrides=SHORT)
    serial = run_sweep(sweep, workers=1, progress=False, log_selection=None)
    parallel = run_sweep(sweep, workers=2, out_dir=tmp_path, progress=False)
    assert [r.case.index for r in parallel.results] == [0, 1, 2]
    for a, b in zip(serial.results, parallel.results, strict=True):
        assert a.status == b.status == "completed"
        for key in ("force_max_N", "torque_max_abs_Nm", "force_final_N"):
            assert a.metrics[key] == b.metrics[key], key
    # Each case ran its own K_P0: the torque at t = 0, −(θ̂ᵀW + K_P0 s(0)), grows with it.
    first_torques = [abs(load_log(tmp_path / f"case_{i:03d}" / "log.npz")[0]["tau"][0, 0])
                     for i in range(3)]  # fmt: skip
    assert first_torques[0] < first_torques[1] < first_torques[2]
    peaks = parallel.column("torque_max_abs_Nm[1]")
    with (tmp_path / "results.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    assert [float(r["controller.K_P0"]) for r in rows] == [100.0, 300.0, 1000.0]
    assert [float(r["torque_max_abs_Nm[1]"]) for r in rows] == pytest.approx(peaks, rel=1e-12)
    metrics = json.loads((tmp_path / "case_002" / "metrics.json").read_text())
    assert metrics["torque_max_abs_Nm"][0] == pytest.approx(peaks[2])
    arrays, _ = load_log(tmp_path / "case_000" / "log.npz")
    assert arrays["t"][-1] == pytest.approx(0.03)
    assert yaml.safe_load((tmp_path / "sweep.yaml").read_text())["grid"]["controller.K_P0"]


def test_identical_cases_across_sweeps_run_once_and_every_sweep_gets_its_results(
    tmp_path, monkeypatch
):
    calls = []
    original = sweep_module.run_case

    def counting(*args):
        calls.append(args[2].overrides)
        return original(*args)

    monkeypatch.setattr(sweep_module, "run_case", counting)
    first = Sweep(DEFAULT_CONFIG, grid={"controller.K_P0": [100.0, 1000.0]}, overrides=SHORT)
    second = Sweep(DEFAULT_CONFIG, grid={"controller.K_P0": [1000.0, 300.0]}, overrides=SHORT)
    selection = LogSelection(("t", "F"), every=10)
    tables = run_sweeps([first, second], 1, [tmp_path / "a", tmp_path / "b"], False, selection)
    assert len(calls) == 3
    assert tables[1].results[0].metrics == tables[0].results[1].metrics
    assert tables[1].results[0].case.overrides == {"controller.K_P0": 1000.0}
    copied, _ = load_log(tmp_path / "b" / "case_000" / "log.npz")
    assert set(copied) == {"t", "F"}
    np.testing.assert_allclose(copied["t"], [0.0, 0.01, 0.02, 0.03])


def test_a_diverging_case_is_a_row_with_its_status_not_an_error():
    sweep = Sweep(DEFAULT_CONFIG, grid={"controller.sign": [1, -1]}, overrides=SHORT | {
        "simulation.duration": 0.3})  # fmt: skip
    table = run_sweep(sweep, progress=False, log_selection=None)
    assert table.column("status") == ["completed", "diverged"]
    assert "diverged" in table.results[1].message


def test_sweep_command_writes_results_and_reports_bad_input_in_one_line(tmp_path, capsys):
    path = write_sweep(tmp_path, grid={"controller.lambda": [1.0, 2.0]})
    assert (
        main(["sweep", str(path), "--workers", "2", "--quiet", "--out", str(tmp_path / "o")]) == 0
    )
    out = capsys.readouterr().out
    assert "2 cases" in out and "2 completed" in out
    assert (tmp_path / "o" / "results.csv").is_file()
    bad = write_sweep(tmp_path, "bad", grid={"controller.lambdaa": [1.0]})
    assert main(["sweep", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "lambdaa" in err
    assert main(["sweep", str(path), "--workers", "0", "--quiet"]) == 2
    out, err = capsys.readouterr()
    assert "--workers" in err and err.strip().count("\n") == 0 and out == ""


def test_missing_base_file_names_the_sweep_key(tmp_path):
    path = write_sweep(tmp_path, base="nope.yaml")
    with pytest.raises(ConfigError, match=r"sweep\.base: file 'nope.yaml' does not exist"):
        Sweep.from_yaml(path)
