"""Monte Carlo studies: draws, criteria, bad input, determinism, resume, outputs, reruns."""

from __future__ import annotations

import csv
import json
import shlex

import numpy as np
import pytest
import yaml

from afsmc_pin.cli import main
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.experiments.executors.executor import make_executor
from afsmc_pin.experiments.executors.process_pool import ProcessExecutor
from afsmc_pin.experiments.studies import montecarlo
from afsmc_pin.experiments.studies import sweep_runner as sweep_module
from afsmc_pin.experiments.studies.criteria import Criterion
from afsmc_pin.experiments.studies.journal import JOURNAL_NAME
from afsmc_pin.experiments.studies.montecarlo import MonteCarloStudy, run_study
from afsmc_pin.experiments.studies.study_report import binned_success
from afsmc_pin.experiments.studies.study_summary import metric_summary, summarise, wilson_interval

#: A few 0.2 s runs at a 1 ms step; the controller keeps believing k = 10^4 N/m.
SHORT = {
    "simulation.duration": 0.2,
    "simulation.step": 1e-3,
    "controller.period": 1e-3,
    "estimates.stiffness": 1.0e4,
}
PARAMETERS = {
    "environment.contact.stiffness": {"distribution": "lognormal", "median": 1.0e4, "sigma": 0.5},
    "environment.surface.point": {
        "distribution": "uniform", "low": -0.005, "high": 0.005, "apply": "add", "elements": [0],
    },
    "estimates.robot.mass_scale": {
        "distribution": "truncated_normal", "mean": 1.0, "std": 0.1, "low": 0.8, "high": 1.2,
    },
    "sensing.force_noise_std": {"distribution": "choice", "values": [0.0, 0.2]},
}  # fmt: skip


def write_study(tmp_path, file_name="study", **spec):
    data = {
        "base": str(DEFAULT_CONFIG),
        "samples": 3,
        "seed": 11,
        "controllers": ["afsmc", "ideal"],
        "overrides": SHORT,
        "parameters": PARAMETERS,
        "criteria": ["status == completed", "force_max_N <= 30"],
        **spec,
    }
    path = tmp_path / f"{file_name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def comparable(rows):
    return [{k: v for k, v in row.items() if "wall_time" not in k} for row in rows]


# ---------------------------------------------------------------------- statistics
def test_wilson_interval_and_percentiles_match_a_hand_computed_example():
    # 8 of 10: p = 0.8, z = 1.96: centre 0.7167, half-width 0.2266.
    low, high = wilson_interval(8, 10)
    assert low == pytest.approx(0.4902, abs=1e-4) and high == pytest.approx(0.9433, abs=1e-4)
    assert wilson_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert wilson_interval(10, 10) == pytest.approx((0.7225, 1.0), abs=1e-4)
    assert wilson_interval(0, 0) == (0.0, 1.0)
    summary = metric_summary([1.0, 2.0, None, 3.0, float("nan"), 4.0, 5.0, "x"])
    assert summary.count == 5 and summary.percentiles == pytest.approx((1.2, 3.0, 4.8))
    rows = [{"status": "completed", "passed": i < 3, "e": float(i)} for i in range(4)]
    rows.append({"status": "diverged", "passed": False, "e": None})
    controller = summarise(rows, ["e"])
    assert (controller.samples, controller.successes) == (5, 3)
    assert controller.statuses == {"completed": 4, "diverged": 1}
    assert controller.interval == wilson_interval(3, 5)
    assert controller.metrics["e"].percentiles == pytest.approx((0.15, 1.5, 2.85))


def test_criteria_compare_numbers_and_fail_on_undefined_metrics():
    criterion = Criterion.parse("force_overshoot_percent <= 20")
    assert criterion.met({"force_overshoot_percent": 20.0})
    assert not criterion.met({"force_overshoot_percent": 30.0})
    assert criterion.violation({"force_overshoot_percent": 30.0}) == pytest.approx(0.5)
    assert not criterion.met({"force_overshoot_percent": None})
    assert Criterion.parse("status == completed").met({"status": "completed"})
    with pytest.raises(ConfigError, match="needs a number"):
        Criterion.parse("force_max_N <= high")
    with pytest.raises(ConfigError, match="not 'metric op value'"):
        Criterion.parse("force_max_N about 3")


def test_binned_success_rates_follow_the_parameter():
    rows = [{"k": float(i), "passed": i < 50} for i in range(100)]
    centres, rates = binned_success(rows, "k", bins=4)
    assert rates == [1.0, 1.0, 0.0, 0.0] and centres == sorted(centres)


# ---------------------------------------------------------------------- draws
def test_each_distribution_draws_what_it_says():
    from statistics import NormalDist

    from afsmc_pin.experiments.studies.distributions import (
        Choice,
        LogNormal,
        Normal,
        TruncatedNormal,
        Uniform,
    )  # fmt: skip

    rng = np.random.default_rng(0)
    n = 20000
    values = np.array(LogNormal(distribution="lognormal", median=1e4, sigma=0.5).sample(rng, n))
    assert np.median(values) == pytest.approx(1e4, rel=0.02)
    assert np.std(np.log(values)) == pytest.approx(0.5, rel=0.02)
    values = np.array(Normal(distribution="normal", mean=2.0, std=0.5).sample(rng, n))
    assert (np.mean(values), np.std(values)) == pytest.approx((2.0, 0.5), rel=0.02)
    values = np.array(Uniform(distribution="uniform", low=-1, high=3).sample(rng, n))
    assert values.min() >= -1 and values.max() < 3 and np.mean(values) == pytest.approx(1, abs=0.03)
    truncated = TruncatedNormal(distribution="truncated_normal", mean=0, std=1, low=-1, high=2)
    values = np.array(truncated.sample(rng, n))
    # Mean of N(0, 1) on [a, b]: (φ(a) − φ(b)) / (Φ(b) − Φ(a)) = 0.2296 for [-1, 2].
    unit = NormalDist()
    mean = (unit.pdf(-1) - unit.pdf(2)) / (unit.cdf(2) - unit.cdf(-1))
    assert values.min() >= -1 and values.max() <= 2
    assert np.mean(values) == pytest.approx(mean, abs=0.02) and mean == pytest.approx(
        0.2296, abs=1e-4
    )
    chosen = Choice(distribution="choice", values=["a", "b"], weights=[1, 3]).sample(rng, n)
    assert chosen.count("b") / n == pytest.approx(0.75, abs=0.01)


def test_draws_depend_on_the_seed_and_sample_index_only(tmp_path):
    few = MonteCarloStudy.from_yaml(write_study(tmp_path), samples=2)
    many = MonteCarloStudy.from_yaml(write_study(tmp_path), samples=5)
    assert [s.overrides for s in few.draws] == [s.overrides for s in many.draws[:2]]
    assert many.sample(4) == many.draws[4]
    other = MonteCarloStudy.from_yaml(write_study(tmp_path, seed=12), samples=2)
    assert other.draws[0].overrides != few.draws[0].overrides
    sample = many.draws[3]
    point = sample.overrides["environment.surface.point"]
    assert 0.605 <= point[0] <= 0.615 and point[1:] == [0.0, 0.0]  # element 0 only, added
    assert 0.8 <= sample.overrides["estimates.robot.mass_scale"] <= 1.2
    assert sample.columns["environment.surface.point[0]"] == point[0]
    assert isinstance(sample.overrides["seed"], int)
    # Each case is the sample's draws plus the controller, controllers fastest.
    cases = many.sweep.expand()
    assert [c.overrides["controller.type"] for c in cases[:4]] == ["afsmc", "ideal"] * 2
    assert (
        cases[2].overrides["environment.contact.stiffness"]
        == many.draws[1].overrides["environment.contact.stiffness"]
    )


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"parameters": {"environment.contact.stiffnes": PARAMETERS["sensing.force_noise_std"]}},
         "is not a key of the base config"),
        ({"parameters": {"sensing.force_noise_std": {"distribution": "uniform", "low": 1, "high": 0}}},
         "low < high"),
        ({"parameters": {"sensing.force_noise_std": {"distribution": "lognormal", "median": 1, "sigma": -1}}},
         "sigma"),
        ({"parameters": {"sensing.force_noise_std": {"distribution": "beta", "a": 1}}},
         "distribution"),
        ({"parameters": {"environment.surface.point": {**PARAMETERS["environment.surface.point"], "elements": [3]}}},
         "out of range"),
        ({"criteria": ["force_peak_N <= 3"]}, "unknown metric 'force_peak_N'"),
        ({"metrics": ["nothing"]}, "unknown metric 'nothing'"),
        ({"controllers": ["afsmc", "pid9"]}, "pid9"),
        ({"samples": 0}, "samples"),
        ({"samples": 1.0e12}, "study.samples: Input should be less than or equal to 10000"),
        ({"spread": 3}, "unknown key"),
        ({"name": "../../escaped"}, "study.name: Value error, '../../escaped' cannot name"),
        ({"name": "/tmp/x"}, "cannot name a results directory"),
        ({"parameters": {"environment.surface.point": {**PARAMETERS["environment.surface.point"], "elements": []}}},
         "elements: List should have at least 1 item"),
        ({"criteria": ["force_max_N <= .nan"]}, "'force_max_N <= .nan': the value must be a finite number"),
        ({"criteria": ["force_max_N < .inf"]}, "must be a finite number"),
        ({"criteria": ["status == .nan"]}, "must be a finite number"),
        # The schema takes any float; the contact model refuses k <= 0 when it is built:
        # every sample is built before the study runs.
        ({"parameters": {"environment.contact.stiffness": {"distribution": "normal", "mean": 0, "std": 1.0e4}}},
         "samples draw a config that cannot run; the first, sample 0 (environment.contact.stiffness = "),
        ({"description": "&a [x, x, x, x, x, x, x, x, x, x]"}, "alias"),
    ],
)  # fmt: skip
def test_bad_study_input_is_one_line_and_exit_2_before_anything_runs(
    tmp_path, capsys, monkeypatch, change, message
):
    monkeypatch.setattr(montecarlo, "run_sweeps", lambda *a, **k: pytest.fail("it ran"))
    path = write_study(tmp_path, **change)
    if "description" in change:  # an alias bomb: ten levels of ten aliases (10^10 nodes)
        bomb = "".join(f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 10)}]\n" for i in range(1, 11))
        text = path.read_text().replace("description: '&a [x, x, x, x, x, x, x, x, x, x]'\n", "")
        path.write_text(
            "l0: &l0 [x]\n" + bomb + text.replace("base:", "description: *l10\nbase:", 1)
        )
    assert main(["montecarlo", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1 and message in error, error


# ---------------------------------------------------------------------- runs
def test_rows_are_the_same_on_one_or_two_workers_and_on_a_dask_cluster(tmp_path):
    study = MonteCarloStudy.from_yaml(write_study(tmp_path))
    serial = run_study(study, tmp_path / "serial", progress=False)
    assert [(r["sample"], r["controller"]) for r in serial] == [
        (i, c) for i in range(3) for c in ("afsmc", "ideal")
    ]
    with ProcessExecutor(2) as executor:
        pooled = run_study(study, tmp_path / "pool", executor, progress=False)
    assert comparable(pooled) == comparable(serial)
    pytest.importorskip("distributed")
    with make_executor(2, dask=True) as executor:
        assert executor.workers == 2
        clustered = run_study(study, tmp_path / "dask", executor, progress=False)
    assert comparable(clustered) == comparable(serial)


def test_an_interrupted_study_resumes_without_rerunning_finished_samples(tmp_path, monkeypatch):
    study = MonteCarloStudy.from_yaml(write_study(tmp_path))
    out = tmp_path / "out"
    full = run_study(study, out, progress=False)
    journal = out / JOURNAL_NAME
    lines = journal.read_text().splitlines()
    journal.write_text("\n".join(lines[:2]) + "\n" + lines[2][:40])  # killed while writing
    ran = []
    original = sweep_module.run_case
    monkeypatch.setattr(sweep_module, "run_case", lambda *a: ran.append(a[2].index) or original(*a))
    more = MonteCarloStudy.from_yaml(write_study(tmp_path), samples=4)
    resumed = run_study(more, out, resume=True, progress=False)
    assert sorted(ran) == [2, 3, 4, 5, 6, 7]  # two runs kept, sample 3 is new
    assert comparable(resumed[:6]) == comparable(full)
    ids = [json.loads(line)["id"] for line in journal.read_text().splitlines()]
    assert sorted(ids, key=int) == [str(i) for i in range(8)]


def test_command_writes_rows_summary_report_and_the_worst_case_reruns_exactly(tmp_path, capsys):
    path = write_study(tmp_path, criteria=["status == completed", "force_max_N <= 20"])
    out, logs = tmp_path / "out", tmp_path / "logs"
    argv = ["montecarlo", str(path), "--samples", "2", "--out", str(out), "--keep-logs", str(logs)]
    assert main([*argv, "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "Wilson 95 %" in printed and "| afsmc | 2 |" in printed
    with (out / "rows.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    assert [(r["sample"], r["controller"]) for r in rows] == [
        ("0", "afsmc"), ("0", "ideal"), ("1", "afsmc"), ("1", "ideal"),
    ]  # fmt: skip
    summary = json.loads((out / "summary.json").read_text())
    afsmc = summary["controllers"]["afsmc"]
    successes = sum(r["passed"] == "True" for r in rows if r["controller"] == "afsmc")
    assert afsmc["successes"] == successes and afsmc["samples"] == 2
    assert afsmc["success_rate_wilson_95"] == pytest.approx(list(wilson_interval(successes, 2)))
    assert sorted(p.name for p in (out / "plots").iterdir()) == [
        "hist_force_max_N.png", "scatter_force_max_N.png", "success_rate.png",
    ]  # fmt: skip
    assert {p.name for p in (logs / "case_000").iterdir()} == {
        "metrics.json", "config.yaml", "log.npz",
    }  # fmt: skip
    html = (out / "report.html").read_text()
    assert "data:image/png;base64," in html and "Worst cases" in html
    if pytest.importorskip("pyarrow"):
        import pyarrow.parquet as pq

        table = pq.read_table(out / "rows.parquet")
        assert table.num_rows == 4 and table.column("force_max_N").type == "double"
    failed = [r for r in rows if r["passed"] == "False"]
    assert failed, "the 20 N bound should fail some runs of a 20 N set-point"
    report = (out / "report.md").read_text()
    command = next(line for line in report.splitlines() if line.startswith("afsmc-pin run "))
    rerun = tmp_path / "rerun"
    assert main([*shlex.split(command)[1:], "--out", str(rerun)]) in (0, 1, 3)
    metrics = json.loads((rerun / "metrics.json").read_text())
    worst = max(failed, key=lambda r: float(r["violation"]))
    assert metrics["force_max_N"] == pytest.approx(float(worst["force_max_N"]), rel=1e-9)


@pytest.mark.parametrize("name", ["paper_robustness", "planar3_robustness"])
def test_the_example_studies_are_valid(name):
    from afsmc_pin.experiments.config import PROJECT_ROOT

    study = MonteCarloStudy.from_yaml(PROJECT_ROOT / "configs" / "studies" / f"{name}.yaml", 2)
    assert len(study.sweep.expand()) == 2 * len(study.controllers)
    assert study.summary_metrics and all(c.metric for c in study.criteria)


def test_a_study_of_the_shipped_events_config_is_accepted_and_its_runs_have_events(tmp_path):
    from afsmc_pin.experiments.config import PROJECT_ROOT

    events = PROJECT_ROOT / "configs" / "events" / "paper_events.yaml"
    shipped = write_study(tmp_path, "shipped", base=str(events), overrides={}, controllers=[])
    study = MonteCarloStudy.from_yaml(shipped, samples=1)  # its dry run is 4 steps long
    assert {"events[1]", "events[2]", "events[3]"} <= study.metric_names()
    gap = [{"type": "gap", "at": 0.05, "duration": 0.02, "depth": 0.005}]
    short = write_study(tmp_path, "short", base=str(events), controllers=[],
                        overrides={**SHORT, "events": gap})  # fmt: skip
    rows = run_study(MonteCarloStudy.from_yaml(short, samples=2), tmp_path / "out", progress=False)
    assert [row["status"] for row in rows] == ["completed", "completed"]
    assert all(row["events[1]"]["type"] == "gap" for row in rows)


@pytest.mark.parametrize("held", ["unrelated files", "another study"])
def test_resume_refuses_a_folder_that_is_not_this_studys(held, tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    if held == "unrelated files":
        out.mkdir()
        (out / "thesis.tex").write_text("mine")
        message = "holds 1 file(s) but no study journal (results.jsonl)"
    else:
        run_study(MonteCarloStudy.from_yaml(write_study(tmp_path, "other"), 1), out, progress=False)
        message = "holds the results of 'other', not of 'study'"
    monkeypatch.setattr(sweep_module, "run_case", lambda *a: pytest.fail("it ran"))
    argv = ["montecarlo", str(write_study(tmp_path)), "--resume", "--out", str(out), "--quiet"]
    assert main(argv) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and f"--resume: '{out}' {message}" in error, error
    assert held != "unrelated files" or sorted(p.name for p in out.iterdir()) == [
        ".afsmc-pin.lock",
        "thesis.tex",
    ]


def test_plots_that_are_a_link_are_refused_before_any_run(tmp_path, capsys, monkeypatch):
    out, elsewhere = tmp_path / "out", tmp_path / "elsewhere"
    out.mkdir()
    elsewhere.mkdir()
    (out / "plots").symlink_to(elsewhere)
    monkeypatch.setattr(sweep_module, "run_case", lambda *a: pytest.fail("it ran"))
    assert main(["montecarlo", str(write_study(tmp_path)), "--out", str(out), "--quiet"]) == 2
    error = capsys.readouterr().err
    assert f"'{out / 'plots'}' is a symbolic link" in error and error.count("\n") == 1
    assert not list(elsewhere.iterdir())


def test_a_kept_log_folder_that_is_a_link_is_replaced_not_followed(tmp_path):
    logs, elsewhere = tmp_path / "logs", tmp_path / "elsewhere"
    logs.mkdir()
    elsewhere.mkdir()
    (logs / "case_000").symlink_to(elsewhere)
    study = MonteCarloStudy.from_yaml(write_study(tmp_path), samples=1)
    run_study(study, tmp_path / "out", keep_logs=logs, progress=False)
    assert not (logs / "case_000").is_symlink() and (logs / "case_000" / "log.npz").is_file()
    assert not list(elsewhere.iterdir())
