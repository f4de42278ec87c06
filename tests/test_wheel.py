"""A built wheel installs and runs its main job from an empty folder (package data, no checkout).

The quick variant (default suite) installs the wheel into a venv that sees this machine's
site-packages (``--system-site-packages``: pin, numba, mujoco are not downloaded again) and
checks that ``afsmc_pin`` itself comes from the venv, not from the checkout or an editable
install. The slow variant runs ``reproduce --quick`` and ``acceptance`` from the wheel too.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from afsmc_pin.experiments.config import PROJECT_ROOT

#: What a wheel is built from (a copy: building in the checkout would leave build/ there).
SOURCES = ("afsmc_pin", "pyproject.toml", "README.md")


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """A venv with the wheel of this checkout installed; returns (venv bin dir, environment)."""
    root = tmp_path_factory.mktemp("wheel")
    source = root / "source"
    source.mkdir()
    for name in SOURCES:
        path = PROJECT_ROOT / name
        if path.is_dir():
            shutil.copytree(path, source / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(path, source / name)
    environment = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run(
        [*pip, "wheel", "--no-deps", "--no-build-isolation", "-w", str(root / "dist"), "."],
        cwd=source, env=environment, check=True, capture_output=True,
    )  # fmt: skip
    (wheel,) = (root / "dist").glob("afsmc_pin-*.whl")
    venv = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = venv / "bin" / "python"
    subprocess.run(
        [str(python), "-m", "pip", "--disable-pip-version-check", "-q", "install",
         "--no-deps", str(wheel)],
        env=environment, check=True, capture_output=True,
    )  # fmt: skip
    return venv / "bin", environment


def _afsmc_pin(installed, *args, cwd, timeout=900):
    bin_dir, environment = installed
    return subprocess.run(
        [str(bin_dir / "afsmc-pin"), *args], cwd=cwd, env=environment, capture_output=True,
        text=True, timeout=timeout,
    )  # fmt: skip


def test_the_wheel_ships_its_configs_and_urdfs_and_isolates_the_package(installed, tmp_path):
    bin_dir, environment = installed
    where = subprocess.run(
        [str(bin_dir / "python"), "-c", "import afsmc_pin; print(afsmc_pin.__file__)"],
        cwd=tmp_path, env=environment, capture_output=True, text=True, check=True,
    )  # fmt: skip
    package = Path(where.stdout.strip()).parent
    assert package.is_relative_to(bin_dir.parent), where.stdout  # the venv's, not the checkout's
    assert not package.is_relative_to(PROJECT_ROOT)
    assert (package / "configs" / "paper" / "nominal.yaml").is_file()
    assert not (package / "configs").is_symlink()
    assert (package / "urdf" / "two_link_planar.urdf").is_file()
    listing = _afsmc_pin(installed, "configs", cwd=tmp_path)
    assert listing.returncode == 0, listing.stderr
    assert "arms/ur5_wall" in listing.stdout and "paper/nominal" in listing.stdout


def test_the_wheel_runs_the_paper_experiment_from_an_empty_folder(installed, tmp_path):
    result = _afsmc_pin(
        installed, "run", "--no-plots", "--quiet", "--set", "simulation.duration=1.0",
        cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode in (0, 3), result.stderr  # 3: a 1-s run may miss the 10-s task
    assert (tmp_path / "runs" / "paper_nominal" / "metrics.json").is_file()
    named = _afsmc_pin(installed, "inspect", "arms/planar3_wall", cwd=tmp_path)
    assert named.returncode == 0, named.stderr
    copied = _afsmc_pin(installed, "configs", "--copy", "arms/planar3_wall", cwd=tmp_path)
    assert copied.returncode == 0, copied.stderr
    run = _afsmc_pin(
        installed, "run", "planar3_wall.yaml", "--no-plots", "--quiet",
        "--set", "simulation.duration=0.5", cwd=tmp_path,
    )  # fmt: skip
    assert run.returncode in (0, 3), run.stderr


@pytest.mark.slow
def test_the_wheel_runs_the_whole_main_job_reproduce_and_acceptance(installed, tmp_path):
    run = _afsmc_pin(installed, "run", "--no-plots", "--quiet", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    reproduce = _afsmc_pin(installed, "reproduce", "--quick", cwd=tmp_path, timeout=3600)
    assert reproduce.returncode == 0, reproduce.stderr[-2000:]
    acceptance = _afsmc_pin(
        installed, "acceptance", "arms/planar3_wall", "--controllers", "afsmc", "--quiet",
        cwd=tmp_path,
    )  # fmt: skip
    assert acceptance.returncode == 0, acceptance.stderr[-2000:]
