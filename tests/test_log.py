"""The log: preallocated columns, save and load."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.exceptions import RunDirectoryError
from afsmc_pin.simulation import Log, load_log, save_log


def test_log_columns_are_written_in_place_and_round_trip(tmp_path):
    log = Log(capacity=5)
    assert log.arrays() == {}  # no row yet
    t, q = log.add("t", 0.0), log.add("q", np.zeros(2))
    in_contact = log.add("in_contact", False)
    scratch = log.add("scratch", np.zeros(3), saved=False)
    for k in range(4):
        t[k], q[k], in_contact[k], scratch[k] = 0.1 * k, [k, -k], k % 2 == 0, k
        log.count_row()
    row = log.row(3)
    assert list(row) == ["t", "q", "in_contact"] and row["t"] == 0.1 * 3 and not row["in_contact"]
    np.testing.assert_array_equal(row["q"], [3, -3])
    arrays = log.arrays()
    assert list(arrays) == ["t", "q", "in_contact"]  # scratch columns are not saved
    assert arrays["q"].shape == (4, 2) and arrays["in_contact"].dtype == bool
    np.testing.assert_array_equal(arrays["in_contact"], [True, False, True, False])
    save_log(tmp_path / "log.npz", arrays, {"axes": ["x", "z"], "status": "completed"})
    loaded, meta = load_log(tmp_path / "log.npz")
    np.testing.assert_array_equal(loaded["t"], arrays["t"])
    assert meta == {"axes": ["x", "z"], "status": "completed"}


def test_a_full_log_hands_out_its_columns_and_fill_values_stay():
    log = Log(capacity=2)
    s = log.add("s", np.zeros(2), fill=np.nan)
    s[0] = [1.0, 2.0]
    log.count_row()
    log.count_row()
    arrays = log.arrays()
    assert arrays["s"] is s  # no copy of a full log
    np.testing.assert_array_equal(arrays["s"], [[1.0, 2.0], [np.nan, np.nan]])


def test_missing_or_broken_log_is_a_run_directory_error(tmp_path):
    with pytest.raises(RunDirectoryError, match="no log at"):
        load_log(tmp_path / "log.npz")
    (tmp_path / "log.npz").write_text("not a zip")
    with pytest.raises(RunDirectoryError, match="not a readable log"):
        load_log(tmp_path / "log.npz")


def test_a_block_holds_several_columns_and_its_saved_ones_are_copied_out():
    log = Log(capacity=2)
    block = log.add_block([("a", 2), ("b", 0), ("scratch", 1)])
    log.add("c", 0.0)
    log.save("b")
    log.add_view("a_first", log.columns["a"][:, :1])
    block[0] = [1.0, 2.0, 3.0, 4.0]
    block[1] = [5.0, 6.0, 7.0, 8.0]
    log.count_row()
    log.count_row()
    arrays = log.arrays()
    assert list(arrays) == ["c", "b", "a_first"]  # the order of the calls; scratch left out
    np.testing.assert_array_equal(arrays["b"], [3.0, 7.0])
    np.testing.assert_array_equal(arrays["a_first"], [[1.0], [5.0]])
    assert arrays["b"].flags.c_contiguous and not np.shares_memory(arrays["b"], block)
