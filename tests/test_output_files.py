"""Results files: atomic replacement, one writer per --out, a kill keeps a readable log."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from afsmc_pin.cli import main
from afsmc_pin.output_files import (
    LOCK_NAME,
    TEMPORARY_SUFFIX,
    OutputDirectoryBusy,
    atomic_open,
    atomic_write_text,
    locked_output_dir,
)
from afsmc_pin.simulation.log import load_log


def test_an_interrupted_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "metrics.json"
    atomic_write_text(target, "old\n")
    with pytest.raises(KeyboardInterrupt), atomic_open(target, "w") as handle:
        handle.write("half of the new con")
        raise KeyboardInterrupt  # a signal in the middle of the write
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["metrics.json"]


def test_concurrent_writers_get_unique_temporary_names(tmp_path):
    target = tmp_path / "x.txt"
    with atomic_open(target, "w") as first, atomic_open(target, "w") as second:
        assert first.name != second.name
        first.write("first")
        second.write("second")
    assert target.read_text() == "first"  # the last rename wins, whole


HOLD_LOCK = textwrap.dedent(
    """
    import sys, time
    from afsmc_pin.output_files import locked_output_dir
    with locked_output_dir(sys.argv[1]):
        print("locked", flush=True)
        time.sleep(60)
    """
)


@pytest.fixture
def held_directory(tmp_path):
    """A results directory another process is writing into (it holds the lock)."""
    out = tmp_path / "out"
    process = subprocess.Popen(
        [sys.executable, "-c", HOLD_LOCK, str(out)], stdout=subprocess.PIPE, text=True
    )
    assert process.stdout.readline().strip() == "locked"
    yield out, process.pid
    process.kill()
    process.wait()


def test_a_second_command_into_the_same_out_is_a_one_line_error(held_directory, capsys):
    out, pid = held_directory
    args = ["run", "--set", "simulation.duration=0.01", "--quiet", "--no-plots"]
    assert main([*args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert f"is being written by another afsmc-pin command (pid {pid}: afsmc-pin {out})" in err
    assert not (out / "log.npz").exists()


def test_the_lock_is_released_when_its_holder_is_killed(held_directory):
    out, _ = held_directory
    subprocess.run(["kill", "-9", str(held_directory[1])], check=True)
    for _ in range(100):  # the kernel drops a killed process's flock at once
        try:
            with locked_output_dir(out):
                break
        except OutputDirectoryBusy:  # still held: the kill is being delivered
            time.sleep(0.05)
    else:
        pytest.fail("the lock of a killed process was not released")
    assert (out / LOCK_NAME).exists()


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_run_killed_midway_leaves_a_complete_partial_log(signum, tmp_path):
    out = tmp_path / "out"
    command = [sys.executable, "-m", "afsmc_pin.cli", "run", "--out", str(out), "--no-plots"]
    command += ["--set", "simulation.duration=30", "--quiet"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert process.stdout.readline().startswith("running 'paper_nominal'")
    # The line is printed just before the simulation starts; let it log some rows.
    time.sleep(1.0)
    process.send_signal(signum)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 128 + signum, stderr
    assert "Traceback" not in stderr
    assert f"{signal.Signals(signum).name}: run interrupted at t = " in stderr
    arrays, meta = load_log(out / "log.npz")
    assert meta["status"] == "interrupted" and meta["partial"] is True
    assert 0 < arrays["t"][-1] < 30.0
    assert len(arrays["t"]) == len(arrays["q"]) == len(arrays["F"])
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "interrupted" and metrics["task"] == "missed"
    assert not [p.name for p in out.iterdir() if p.name.endswith(TEMPORARY_SUFFIX)]


def test_a_completed_run_is_not_marked_partial(tmp_path):
    args = ["run", "--set", "simulation.duration=0.01", "--quiet", "--no-plots"]
    main([*args, "--out", str(tmp_path)])
    assert load_log(tmp_path / "log.npz")[1]["partial"] is False
