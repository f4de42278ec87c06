"""Sweeps write results as cases finish, resume without redoing them, and survive SIGKILL."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from afsmc_pin.cli import main
from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.experiments.studies import sweep_runner as sweep_module
from afsmc_pin.experiments.studies.journal import JOURNAL_NAME, Journal
from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.experiments.studies.sweep_runner import run_sweep

ROOT = Path(__file__).resolve().parents[1]
SHORT = {"simulation.duration": 0.03, "simulation.step": 1e-3, "controller.period": 1e-3}


def sweep_of(values, **overrides):
    return Sweep(DEFAULT_CONFIG, grid={"controller.K_P0": values}, overrides={**SHORT, **overrides})


def without_wall_time(rows):
    return [{k: v for k, v in row.items() if "wall_time" not in k} for row in rows]


def csv_cases(path):
    with path.open() as stream:
        return [int(row["case"]) for row in csv.DictReader(stream)]


def test_resume_runs_only_the_cases_the_journal_lacks(tmp_path, monkeypatch):
    sweep = sweep_of([100, 150, 200, 250])
    first = run_sweep(sweep, out_dir=tmp_path, progress=False)
    # Forget cases 1 and 3, as if the sweep had been killed before they finished.
    lines = (tmp_path / JOURNAL_NAME).read_text().splitlines()
    kept = [line for line in lines if json.loads(line)["id"] in ("0", "2")]
    (tmp_path / JOURNAL_NAME).write_text("\n".join(kept) + "\n" + lines[1][:17])  # torn line
    ran = []
    original = sweep_module.run_case

    def counting(*args):
        ran.append(args[2].index)
        return original(*args)

    monkeypatch.setattr(sweep_module, "run_case", counting)
    resumed = run_sweep(sweep, out_dir=tmp_path, progress=False, resume=True)
    assert sorted(ran) == [1, 3]
    assert without_wall_time(resumed.rows()) == without_wall_time(first.rows())
    assert csv_cases(tmp_path / "results.csv") == [0, 1, 2, 3]
    assert len(Journal(tmp_path / JOURNAL_NAME, resume=True).records) == 4


def test_a_changed_case_config_is_run_again_on_resume(tmp_path, monkeypatch):
    run_sweep(sweep_of([100, 150]), out_dir=tmp_path, progress=False)
    ran = []
    original = sweep_module.run_case
    monkeypatch.setattr(sweep_module, "run_case", lambda *a: ran.append(a[2].index) or original(*a))
    table = run_sweep(sweep_of([100, 175]), out_dir=tmp_path, progress=False, resume=True)
    assert ran == [1]
    assert table.column("controller.K_P0") == [100, 175]


def test_without_resume_a_sweep_starts_over_and_a_foreign_journal_is_bad_input(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"base": str(DEFAULT_CONFIG), "overrides": SHORT}))
    out = tmp_path / "out"
    out.mkdir()
    (out / JOURNAL_NAME).write_text("not json\n{}\n")
    assert main(["sweep", str(path), "--out", str(out), "--resume", "--quiet"]) == 2
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1 and "line 1" in error
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 0
    assert csv_cases(out / "results.csv") == [0]


def _children(pid):
    psutil = pytest.importorskip("psutil")
    try:
        return [p.pid for p in psutil.Process(pid).children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


def _alive(pid):
    psutil = pytest.importorskip("psutil")
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


@pytest.mark.parametrize("dask", [False, True], ids=["process_pool", "dask"])
def test_a_sigkilled_sweep_leaves_no_workers_and_resumes_with_every_row_once(tmp_path, dask):
    if dask:
        pytest.importorskip("distributed")
    cases = 8
    spec = {
        "base": str(DEFAULT_CONFIG),
        "overrides": {**SHORT, "simulation.duration": 0.3},
        "grid": {"controller.K_P0": [100 + 10 * i for i in range(cases)]},
    }
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(spec))
    out = tmp_path / "out"
    command = [sys.executable, "-m", "afsmc_pin.cli", "sweep", str(path), "--out", str(out)]
    command += ["--workers", "2", "--quiet"] + (["--dask"] if dask else [])
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    journal = out / JOURNAL_NAME
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if journal.is_file() and len(journal.read_text().splitlines()) >= 2:
            break
        if process.poll() is not None:
            pytest.fail(f"sweep ended before it was killed: {process.stderr.read().decode()}")
        time.sleep(0.05)
    workers = _children(process.pid)
    process.send_signal(signal.SIGKILL)
    process.wait()
    finished = len(journal.read_text().splitlines())
    assert 2 <= finished < cases, "the sweep should be killed half-way"
    deadline = time.monotonic() + 10
    while any(_alive(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [pid for pid in workers if _alive(pid)], "orphaned worker processes"
    # Every case directory is whole or absent (no half-written log).
    for case_dir in out.glob("case_*"):
        assert {p.name for p in case_dir.iterdir()} == {"metrics.json", "config.yaml", "log.npz"}
    resumed = subprocess.run(command + ["--resume"], env=env, capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert csv_cases(out / "results.csv") == list(range(cases))
    ids = [json.loads(line)["id"] for line in journal.read_text().splitlines() if line.strip()]
    assert sorted(ids, key=int) == [str(i) for i in range(cases)]  # each case journaled once


def test_ctrl_c_leaves_a_valid_results_file_that_resumes(tmp_path):
    # Long enough (≈ 0.1 s a case, 40 cases) that Ctrl-C lands mid-sweep on a fast machine.
    cases = 40
    spec = {
        "base": str(DEFAULT_CONFIG),
        "overrides": {**SHORT, "simulation.duration": 2.0},
        "grid": {"controller.K_P0": [100 + 10 * i for i in range(cases)]},
    }
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(spec))
    out = tmp_path / "out"
    command = [sys.executable, "-m", "afsmc_pin.cli", "sweep", str(path), "--out", str(out)]
    command += ["--workers", "2", "--quiet"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    # Ctrl-C as from a terminal: a shell's background job (`cmd &`) inherits SIGINT
    # ignored, and Python then keeps it ignored; restore the default in the child.
    process = subprocess.Popen(
        command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    journal = out / JOURNAL_NAME
    deadline = time.monotonic() + 120
    while not (journal.is_file() and journal.read_text().count("\n") >= 2):
        assert process.poll() is None and time.monotonic() < deadline, "ended before Ctrl-C"
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr.decode()
    finished = csv_cases(out / "results.csv")
    assert finished == sorted(finished) and 2 <= len(finished) <= cases
    resumed = subprocess.run(command + ["--resume"], env=env, capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert csv_cases(out / "results.csv") == list(range(cases))
