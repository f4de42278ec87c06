"""The log: growth, save and load."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.exceptions import RunDirectoryError
from afsmc_pin.simulation import Log, load_log, save_log


def test_log_grows_and_round_trips(tmp_path):
    log = Log(capacity=2)
    for k in range(5):
        log.append({"t": 0.1 * k, "q": np.array([k, -k]), "in_contact": k % 2 == 0})
    arrays = log.arrays()
    assert arrays["q"].shape == (5, 2)
    np.testing.assert_array_equal(arrays["in_contact"], [True, False, True, False, True])
    save_log(tmp_path / "log.npz", arrays, {"axes": ["x", "z"], "status": "completed"})
    loaded, meta = load_log(tmp_path / "log.npz")
    np.testing.assert_array_equal(loaded["t"], arrays["t"])
    assert meta == {"axes": ["x", "z"], "status": "completed"}


def test_missing_or_broken_log_is_a_run_directory_error(tmp_path):
    with pytest.raises(RunDirectoryError, match="no log at"):
        load_log(tmp_path / "log.npz")
    (tmp_path / "log.npz").write_text("not a zip")
    with pytest.raises(RunDirectoryError, match="not a readable log"):
        load_log(tmp_path / "log.npz")
