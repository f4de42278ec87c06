"""Run directories the viewer tests look at (imported by tests/test_viz*.py)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from afsmc_pin.cli import main
from afsmc_pin.commands.run import EXIT_TASK_MISSED
from afsmc_pin.simulation.log import load_log, save_log

DATA = Path(__file__).parent / "data"
#: Simulated time of the short runs [s]; at 30 frames per second their replay has 16 frames.
SHORT_DURATION = 0.5
SHORT_FRAMES = 16


def make_run(out_dir: Path, *args: str) -> Path:
    """``afsmc-pin run ARGS --out OUT_DIR`` (no plots, no progress bar); the run must complete.

    A short run usually misses its task (exit 3): the viewer tests only need its log.
    """
    code = main(["run", *args, "--out", str(out_dir), "--no-plots", "--quiet"])
    assert code in (0, EXIT_TASK_MISSED)
    assert load_log(out_dir / "log.npz")[1]["status"] == "completed"
    return out_dir


def stretched_run(run_dir: Path, out_dir: Path, duration: float, period: float) -> Path:
    """A copy of ``run_dir`` whose log is resampled to ``duration`` [s] at ``period`` [s].

    The motion is the original one slowed down (row k shows the original row nearest to
    k·period·T/duration): a log as long as a run of ``duration`` seconds, without simulating it.
    """
    arrays, meta = load_log(run_dir / "log.npz")
    t = np.arange(int(round(duration / period)) + 1) * period
    source = np.rint(t / duration * (len(arrays["t"]) - 1)).astype(int)
    stretched = {name: values[source] for name, values in arrays.items()}
    stretched["t"] = t
    out_dir.mkdir(parents=True)
    shutil.copy(run_dir / "config.yaml", out_dir / "config.yaml")
    save_log(out_dir / "log.npz", stretched, meta)
    return out_dir


@pytest.fixture(scope="session")
def two_link_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper's nominal experiment, first 0.5 s."""
    return make_run(
        tmp_path_factory.mktemp("viz") / "two_link",
        "--set",
        f"simulation.duration={SHORT_DURATION}",
    )


@pytest.fixture(scope="session")
def panda_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """example-robot-data's panda (meshes) pressing on a table, 0.5 s."""
    return make_run(tmp_path_factory.mktemp("viz") / "panda", str(DATA / "viz_panda_table.yaml"))


@pytest.fixture(scope="session")
def ball_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A UR5 moving 6 cm over a ball with its tool on the normal, 0.8 s."""
    return make_run(tmp_path_factory.mktemp("viz") / "ball", str(DATA / "viz_ur5_ball.yaml"))
