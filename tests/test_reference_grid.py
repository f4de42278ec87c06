"""References over arrays of times, and the grid a controller reads them from."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.experiments import load_config
from afsmc_pin.experiments.config import DEFAULT_CONFIG, PROJECT_ROOT
from afsmc_pin.experiments.runs.build import build_experiment
from afsmc_pin.references import Constant, Exponential, Ramp, Sine
from afsmc_pin.references.minimum_jerk import MinimumJerk
from afsmc_pin.references.reference import Reference, ReferenceSample
from afsmc_pin.references.reference_grid import BLOCK, ReferenceGrid
from afsmc_pin.references.switched import Switched

PANDA = PROJECT_ROOT / "configs" / "arms" / "panda_table_circle.yaml"
RASTER = (
    "references.position={type: raster, direction: [1, 0, 0], length: 0.04, spacing: 0.01, "
    "lines: 3, scan_duration: 0.6, step_duration: 0.2, start_time: 0.5}"
)
LINE = (
    "references.position={type: line, direction: [0, 1, 0], length: 0.05, duration: 0.8, "
    "start_time: 0.3}"
)
# Times on both sides of every kink: starts, ends of moves, ramp ends, switch times.
TIMES = np.concatenate([np.linspace(-0.5, 6.0, 1301), [0.0, 0.3, 0.5, 1.0, 1.1, 2.0, 2.5]])


def experiment_references(config, *overrides):
    config, base_dir = load_config(config, list(overrides))
    experiment = build_experiment(config, base_dir)
    return experiment.controller.context.references


def built_in_references() -> dict[str, Reference]:
    """One reference of every built-in type (surface paths from arm configs)."""
    panda = experiment_references(PANDA)
    return {
        "constant": Constant(np.array([20.0, -1.0])),
        "exponential": Exponential(np.array([0.61, 0.0]), np.array([0.61, 0.5]), 1.0),
        "sine": Sine(np.array([0.1, 0.2]), np.array([0.05, 0.02]), 0.7, np.array([0.0, 1.0])),
        "ramp": Ramp(np.array([0.0, 1.0]), np.array([10.0, -2.0]), 2.0, 1.0),
        "minimum_jerk": MinimumJerk(np.array([0.0]), np.array([10.0]), 0.5, 0.5),
        "circle": panda.position,
        "raster": experiment_references(PANDA, RASTER).position,
        "line": experiment_references(PANDA, LINE).position,
        "switched": Switched(
            Constant(np.array([20.0])), Ramp(np.array([20.0]), np.array([30.0]), 1.0), 2.5
        ),
    }


REFERENCES = built_in_references()


@pytest.mark.parametrize("name", sorted(REFERENCES))
def test_sampling_an_array_of_times_equals_sampling_each_time(name):
    reference = REFERENCES[name]
    assert reference.vectorized
    rows = reference.sample_times(TIMES)
    for part in rows:
        assert part.shape == (len(TIMES), reference.size)
    for index in range(0, len(TIMES), 7):
        single = reference.sample(float(TIMES[index]))
        for part, row in zip(single, rows, strict=True):
            np.testing.assert_allclose(row[index], part, rtol=1e-12, atol=1e-15)


class Scalar(Reference):
    """A user plugin whose ``sample`` takes one time only (not vectorized)."""

    def __init__(self) -> None:
        super().__init__(2)

    @classmethod
    def from_params(cls, params, **context):
        return cls()

    def sample(self, t: float) -> ReferenceSample:
        assert isinstance(t, float)
        return ReferenceSample(np.array([t, -t]), np.array([1.0, -1.0]), np.zeros(2))


def test_a_scalar_plugin_is_sampled_time_by_time():
    rows = Scalar().sample_times(np.array([0.5, 1.5]))
    np.testing.assert_array_equal(rows.value, [[0.5, -0.5], [1.5, -1.5]])


@pytest.mark.parametrize("config", [DEFAULT_CONFIG, PANDA], ids=["nominal", "panda"])
def test_grid_rows_are_the_references_on_and_off_the_grid(config):
    references = experiment_references(config)
    period = 2e-4
    grid = ReferenceGrid(references, period)
    # On the grid, across two blocks; then a time off the grid; then back on.
    steps = [0, 1, 2, BLOCK - 1, BLOCK, BLOCK + 5, 7 * BLOCK + 3, 3]
    times = [k * period for k in steps] + [0.123456789, 5 * period]
    for t in times:
        row = grid.row(t)
        expected = references.sample(t)
        on_grid = row != BLOCK
        for sample, reference_sample in zip(grid.samples(row), expected, strict=True):
            # Off the grid, row k's Taylor expansion over |δ| ≤ Δt/2: the value to third
            # order, the rate to second, the acceleration to first.
            tolerances = [1e-12] * 3 if on_grid else [1e-9, 1e-6, 1e-3]
            for part, value, tolerance in zip(sample, reference_sample, tolerances, strict=True):
                scale = max(1.0, float(np.abs(value).max(initial=0.0)))
                np.testing.assert_allclose(part, value, rtol=0, atol=tolerance * scale)
    assert grid.row(0.123456789) == BLOCK  # the spare row
