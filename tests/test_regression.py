"""Regression: the paper's nominal run reproduces the recorded log and metrics to 1e-9.

The reference values in ``tests/data/regression_nominal.json`` were recorded from the code
before the hot path was restructured (issue 10). The default suite pins a 1 s horizon; the
full 10 s run is a slow test. Re-record (only after a deliberate change of the results) with
``python tests/test_regression.py``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import DEFAULT_CONFIG

DATA = Path(__file__).parent / "data" / "regression_nominal.json"
#: Log fields pinned at a few rows.
FIELDS = ("t", "q", "v", "F", "tau", "s", "ctrl_theta_hat", "ctrl_K_P", "ctrl_K_I")
#: Metrics that depend on the machine, not on the results.
TIMING_METRICS = (
    "wall_time_s",
    "compile_time_s",
    "build_compile_time_s",
    "wall_time_per_simulated_second",
)
RELATIVE = 1e-9
HORIZONS = {"short": 1.0, "full": 10.0}


def _run(duration: float) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    config, base_dir = load_config(DEFAULT_CONFIG, [f"simulation.duration={duration}"])
    result = run_experiment(config, base_dir, plots=False)
    metrics = {k: v for k, v in result.metrics.items() if k not in TIMING_METRICS}
    return result.arrays, metrics


def _rows(n_rows: int) -> list[int]:
    return sorted({0, 1, 2, 10, n_rows // 3, n_rows // 2, n_rows - 2, n_rows - 1})


def _samples(arrays: dict[str, np.ndarray]) -> dict[str, Any]:
    rows = _rows(len(arrays["t"]))
    return {
        "rows": rows,
        "n_rows": len(arrays["t"]),
        "fields": {name: arrays[name][rows].tolist() for name in FIELDS},
    }


def _assert_close(actual: Any, expected: Any, where: str) -> None:
    if isinstance(expected, dict):
        assert set(actual) == set(expected), where
        for key in expected:
            _assert_close(actual[key], expected[key], f"{where}.{key}")
    elif isinstance(expected, (float, int)) and not isinstance(expected, bool):
        np.testing.assert_allclose(actual, expected, rtol=RELATIVE, atol=0, err_msg=where)
    elif isinstance(expected, list) and expected and not isinstance(expected[0], str):
        np.testing.assert_allclose(
            np.asarray(actual, dtype=float), np.asarray(expected, dtype=float),
            rtol=RELATIVE, atol=1e-12, err_msg=where,
        )  # fmt: skip
    else:
        assert actual == expected, where


def _check(horizon: str) -> None:
    reference = json.loads(DATA.read_text())[horizon]
    arrays, metrics = _run(HORIZONS[horizon])
    samples = _samples(arrays)
    assert samples["n_rows"] == reference["n_rows"]
    assert samples["rows"] == reference["rows"]
    # Round trip through JSON so that tuples, NaN and None compare as recorded. Metrics added
    # since the recording (the task verdict, warnings...) are new keys, not changed results.
    recorded = json.loads(json.dumps(metrics))
    assert set(reference["metrics"]) <= set(recorded)
    pinned = {key: recorded[key] for key in reference["metrics"]}
    _assert_close(pinned, reference["metrics"], "metrics")
    for name in FIELDS:
        _assert_close(samples["fields"][name], reference["fields"][name], name)


def test_nominal_first_second_matches_the_recorded_run() -> None:
    _check("short")


@pytest.mark.slow
def test_nominal_full_run_matches_the_recorded_run() -> None:
    _check("full")


def _record() -> None:
    data = {}
    for horizon, duration in HORIZONS.items():
        arrays, metrics = _run(duration)
        data[horizon] = {"metrics": json.loads(json.dumps(metrics)), **_samples(arrays)}
    DATA.write_text(json.dumps(data, indent=1) + "\n")
    print(f"recorded {DATA}")


if __name__ == "__main__":
    sys.exit(_record())
