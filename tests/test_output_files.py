"""Results files: atomic replacement, one writer per --out, a kill keeps a readable log."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import yaml

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.studies.journal import JOURNAL_NAME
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


# ------------------------------------------------------------------------------ every writer
NOMINAL = PROJECT_ROOT / "configs" / "paper" / "nominal.yaml"
ARM = PROJECT_ROOT / "configs" / "arms" / "planar3_wall.yaml"
SHORT = "simulation.duration=0.01"


def _study_file(tmp_path: Path, samples: int = 1) -> str:
    path = tmp_path / "study.yaml"
    path.write_text(
        yaml.safe_dump(
            {
                "base": str(NOMINAL),
                "samples": samples,
                "overrides": {"simulation.duration": 0.01},
                "parameters": {
                    "environment.contact.stiffness": {
                        "distribution": "uniform", "low": 9.0e3, "high": 1.1e4,
                    }
                },
            }
        )
    )  # fmt: skip
    return str(path)


def _sweep_file(tmp_path: Path) -> str:
    path = tmp_path / "sweep.yaml"
    path.write_text(
        yaml.safe_dump(
            {
                "base": str(NOMINAL),
                "overrides": {"simulation.duration": 0.01},
                "grid": {"seed": [1, 2]},
            }
        )
    )
    return str(path)


#: Each writer, its arguments (OUT: the held directory, TMP: the test's folder).
WRITERS = {
    "compare": ["compare", "--controllers", "hybrid_pid", "--set", SHORT, "--no-plots", "--out", "OUT"],
    "reproduce": ["reproduce", "--quick", "--out", "OUT"],
    "sweep": ["sweep", "SWEEP", "--out", "OUT"],
    "montecarlo": ["montecarlo", "STUDY", "--out", "OUT"],
    "montecarlo --keep-logs": ["montecarlo", "STUDY", "--out", "TMP/mine", "--keep-logs", "OUT"],
    "acceptance": ["acceptance", str(ARM), "--controllers", "hybrid_pid", "--set", SHORT, "--out", "OUT"],
    "viz --html": ["viz", "RUN", "--html", "OUT/replay.html"],
}  # fmt: skip


@pytest.mark.parametrize("writer", list(WRITERS))
def test_every_writer_refuses_a_directory_another_command_writes(
    writer, held_directory, tmp_path, capsys, request
):
    out, pid = held_directory
    files = {
        "OUT": str(out), "TMP": str(tmp_path), "SWEEP": _sweep_file(tmp_path),
        "STUDY": _study_file(tmp_path),
    }  # fmt: skip
    if writer == "viz --html":
        files["RUN"] = str(request.getfixturevalue("two_link_run"))
    argv = [files.get(arg, arg) for arg in WRITERS[writer]]
    argv = [arg.replace("OUT/", f"{out}/").replace("TMP/", f"{tmp_path}/") for arg in argv]
    capsys.readouterr()
    assert main([*argv, *(["--quiet"] if writer != "viz --html" else [])]) == 2
    err = capsys.readouterr().err
    key = {"montecarlo --keep-logs": "--keep-logs", "viz --html": "--html"}.get(writer, "--out")
    assert err.count("\n") == 1, err
    assert f"{key}: '{out}' is being written by another afsmc-pin command (pid {pid}: " in err
    assert sorted(path.name for path in out.iterdir()) == [LOCK_NAME]


def _victim(tmp_path: Path) -> Path:
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    return victim


@pytest.mark.parametrize(
    ("plant", "message"),
    [
        (lambda lock, victim: lock.symlink_to(victim), "is a symbolic link, not a lock file"),
        (
            lambda lock, victim: os.link(victim, lock),
            "is not a lock file of afsmc-pin (a hard link",
        ),
        (lambda lock, victim: lock.write_text("my notes\n"), "holds something else than a lock"),
    ],
    ids=["symlink", "hard link", "foreign content"],
)
def test_a_planted_lock_file_is_refused_never_followed_or_truncated(
    plant, message, tmp_path, capsys
):
    out = tmp_path / "out"
    out.mkdir()
    victim = _victim(tmp_path)
    plant(out / LOCK_NAME, victim)
    argv = ["run", "--set", SHORT, "--quiet", "--no-plots", "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    assert victim.read_text() == "precious\n"
    assert not (out / "log.npz").exists()
    if plant.__code__.co_names[-1] == "write_text":
        assert (out / LOCK_NAME).read_text() == "my notes\n"


def test_stale_temporaries_of_a_killed_writer_are_removed_once_the_lock_is_held(tmp_path):
    out = tmp_path / "out"
    (out / f".case_000.x1y2{TEMPORARY_SUFFIX}").mkdir(parents=True)
    (out / f".results.csv.a9{TEMPORARY_SUFFIX}").write_text("half")
    (out / ".mine.tmp").write_text("not ours")
    with locked_output_dir(out):
        pass
    assert sorted(path.name for path in out.iterdir()) == [LOCK_NAME, ".mine.tmp"]


# ------------------------------------------------------------------------------ disk full
def _failing_fsync(monkeypatch: pytest.MonkeyPatch, name: str, code: int = errno.ENOSPC):
    """``os.fsync`` raises ``code`` for the file ``name`` (or a temporary of it), as a full
    (ENOSPC) or failing (EIO) disk does when the data reaches it; other files are synced."""
    real = os.fsync

    def fsync(descriptor: int) -> None:
        written = Path(os.readlink(f"/proc/self/fd/{descriptor}")).name
        if written == name or written.startswith(f".{name}."):
            raise OSError(code, os.strerror(code))
        real(descriptor)

    monkeypatch.setattr(os, "fsync", fsync)


def _snapshot(directory: Path) -> dict[str, bytes]:
    return {
        str(path.relative_to(directory)): path.read_bytes()
        for path in sorted(directory.rglob("*"))
        if path.is_file() and path.name != LOCK_NAME
    }


def _temporaries(directory: Path) -> list[str]:
    return [path.name for path in directory.rglob(f"*{TEMPORARY_SUFFIX}")]


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EIO])
def test_a_full_disk_during_a_run_keeps_the_previous_run_whole(code, tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    argv = ["run", "--set", SHORT, "--quiet", "--out", str(out)]
    assert main(argv) == EXIT_TASK_MISSED
    capsys.readouterr()
    before = _snapshot(out)
    assert {"log.npz", "metrics.json", "config.yaml", "torques.png"} <= set(before)
    _failing_fsync(monkeypatch, "torques.png", code)  # the log, metrics, config are written
    assert main([*argv, "--set", "seed=5"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert f"cannot write '{out / 'torques.png'}': {os.strerror(code)}" in err
    assert _snapshot(out) == before  # not one file of the new run replaced an old one
    assert _temporaries(tmp_path) == []


def test_a_full_disk_during_a_study_names_the_file_and_keeps_what_was_written(
    tmp_path, capsys, monkeypatch
):
    out = tmp_path / "out"
    argv = [
        "montecarlo",
        _study_file(tmp_path, samples=2),
        "--quiet",
        "--no-plots",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    capsys.readouterr()
    before = _snapshot(out)
    _failing_fsync(monkeypatch, "rows.csv")  # after every run: the outputs of the study
    assert main([*argv, "--resume"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"cannot write '{out / 'rows.csv'}'" in err, err
    assert (out / "rows.csv").read_bytes() == before["rows.csv"]
    assert _temporaries(tmp_path) == []
    _failing_fsync(monkeypatch, JOURNAL_NAME)  # the first run's record
    assert main([*argv]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"cannot write '{out / JOURNAL_NAME}'" in err, err
    assert _temporaries(tmp_path) == []


def test_a_full_disk_in_a_case_directory_leaves_no_temporary_directory(
    tmp_path, capsys, monkeypatch
):
    out = tmp_path / "out"
    argv = ["sweep", _sweep_file(tmp_path), "--quiet", "--out", str(out)]
    assert main(argv) == 0
    capsys.readouterr()
    before = _snapshot(out / "case_000")
    _failing_fsync(monkeypatch, "metrics.json", errno.EIO)
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert f"cannot write '{out / 'case_000' / 'metrics.json'}': Input/output error" in err
    assert _snapshot(out / "case_000") == before
    assert _temporaries(tmp_path) == []


def test_a_full_disk_during_an_html_export_keeps_the_previous_export(
    two_link_run, tmp_path, capsys, monkeypatch
):
    page = tmp_path / "replay.html"
    assert main(["viz", str(two_link_run), "--html", str(page), "--fps", "5"]) == 0
    capsys.readouterr()
    before = page.read_bytes()
    _failing_fsync(monkeypatch, "replay.html")
    assert main(["viz", str(two_link_run), "--html", str(page), "--fps", "10"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"cannot write '{page}'" in err, err
    assert page.read_bytes() == before
    assert _temporaries(tmp_path) == []
