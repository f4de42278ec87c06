"""Shared fixtures: the paper's arm, its nominal experiment, and a helper to load configs."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import compile_lock  # noqa: F401  (first: kernels with a signature compile at import)
import numpy as np
import pytest

from afsmc_pin.experiments import ExperimentConfig, RunResult, load_config, run_experiment
from afsmc_pin.experiments.config import DEFAULT_CONFIG, PROJECT_ROOT
from afsmc_pin.robot import RobotModel, TaskSpace

#: Fixtures defined in other modules (run directories for the viewer tests), and how
#: xdist shares the tests between its workers.
pytest_plugins = ["viz_runs", "scheduling"]

PAPER_URDF = PROJECT_ROOT / "urdf" / "two_link_planar.urdf"
#: Table 1.
M1, M2, L1, L2, GRAVITY = 15.61, 11.36, 0.432, 0.432, 9.81


@pytest.fixture(scope="session")
def paper_urdf() -> Path:
    return PAPER_URDF


@pytest.fixture()
def two_link() -> RobotModel:
    return RobotModel.from_urdf(PAPER_URDF)


@pytest.fixture()
def two_link_task(two_link: RobotModel) -> TaskSpace:
    return TaskSpace(two_link, "tool", ["x", "z"])


@pytest.fixture()
def nominal_config() -> Callable[..., tuple[ExperimentConfig, Path]]:
    """Load the paper's nominal config with ``dotted.key=value`` overrides."""

    def load(*overrides: str) -> tuple[ExperimentConfig, Path]:
        return load_config(DEFAULT_CONFIG, list(overrides))

    return load


def run_nominal(overrides: Sequence[str] = (), out_dir: Path | None = None) -> RunResult:
    """Run the nominal experiment with overrides (no plots)."""
    config, base_dir = load_config(DEFAULT_CONFIG, list(overrides))
    return run_experiment(config, base_dir, out_dir, plots=False)


@pytest.fixture(scope="session")
def nominal_run() -> RunResult:
    """The paper's nominal experiment, full 10 s at 0.2 ms (about 10 s of wall time), run once."""
    return run_nominal()


def closed_form_dynamics(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, ...]:
    """Eq. (55) corrected (ERRATA 1): point masses at the link tips."""
    c1, c2, c12 = np.cos(q[0]), np.cos(q[1]), np.cos(q[0] + q[1])
    s2 = np.sin(q[1])
    h = M2 * L1 * L2
    M = np.array(
        [
            [M2 * L2**2 + (M1 + M2) * L1**2 + 2 * h * c2, M2 * L2**2 + h * c2],
            [M2 * L2**2 + h * c2, M2 * L2**2],
        ]
    )
    C = np.array([[-h * v[1] * s2, -h * (v[0] + v[1]) * s2], [h * v[0] * s2, 0.0]])
    G = np.array([(M1 + M2) * L1 * GRAVITY * c1 + M2 * L2 * GRAVITY * c12, M2 * L2 * GRAVITY * c12])
    return M, C, G
