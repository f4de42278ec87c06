"""``afsmc-pin bench`` measures; it asserts nothing about speed (speed lives in benchmarks)."""

from __future__ import annotations

import importlib.util
import re

import numpy as np
import pytest

from afsmc_pin.cli import main


def _table(lines: list[str], header: str) -> list[list[str]]:
    start = next(i for i, line in enumerate(lines) if line.startswith(header))
    rows = []
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows


def test_bench_prints_positive_timings_ratios_and_jitter(capsys):
    argv = ["bench", "--duration", "0.02", "--calls", "300", "--repeats", "50"]
    assert main(argv) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith(
        "| experiment | n | wall s / sim s | CPU s / sim s | bare calls s / sim s | controller"
    )
    (cells,) = _table(lines, "| experiment | n |")
    assert cells[:2] == ["paper_nominal", "2"]
    assert all(float(cell) > 0 for cell in cells[2:-1])
    assert lines[0].endswith("| compile [s] |") and float(cells[-1]) >= 0  # 0 when warm
    assert re.match(r"^\d+\.\d{3}$", cells[2])
    # ratio = step / bare calls, to the printed digits
    assert float(cells[7]) == pytest.approx(float(cells[5]) / float(cells[6]), rel=0.1)
    # the bare calls of a simulated second: (controller + one plant step) / 0.2 ms
    bare = (float(cells[6]) + float(cells[9])) * 1e-6 / 2e-4
    assert float(cells[4]) == pytest.approx(bare, rel=0.1, abs=2e-3)
    (jitter,) = _table(lines, "| experiment | compute_torque calls |")
    assert jitter[:2] == ["paper_nominal", "300"]
    p50, p99, peak = map(float, jitter[2:5])
    assert 0 < p50 <= p99 <= peak
    # a checked call over the same step unchecked, and what the checks add [µs]
    ratio, checks = float(jitter[5]), float(jitter[6])
    assert ratio > 0 and np.isfinite(checks)
    # One step of each plant, the MuJoCo one beside the Pinocchio one.
    header = next(line for line in lines if line.startswith("| experiment | mujoco step"))
    assert header == "| experiment | mujoco step [µs] | pinocchio step [µs] |"
    (plants,) = _table(lines, "| experiment | mujoco step")
    missing = importlib.util.find_spec("mujoco") is None
    assert plants[1] == "—" if missing else float(plants[1]) > 0
    assert float(plants[2]) > 0


@pytest.mark.parametrize(
    ("flag", "value"),
    [("--calls", "0"), ("--calls", "1000000000000"), ("--repeats", "10000000"),
     ("--duration", "1e12"), ("--duration", "nan")],
)  # fmt: skip
def test_bench_rejects_a_count_out_of_its_range_in_one_line(flag, value, capsys):
    assert main(["bench", flag, value, "--no-startup"]) == 2
    err = capsys.readouterr().err
    assert f"{flag}: must be > 0 and at most " in err and err.count("\n") == 1
