"""``afsmc-pin bench`` measures; it asserts nothing about speed (speed lives in benchmarks)."""

from __future__ import annotations

import importlib.util
import re

from afsmc_pin.cli import main


def test_bench_prints_a_row_of_positive_timings(capsys):
    assert main(["bench", "--duration", "0.05", "--set", "simulation.duration=0.05"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("| experiment | n | wall s / sim s")
    cells = [cell.strip() for cell in lines[2].strip("|").split("|")]
    assert cells[:2] == ["paper_nominal", "2"]
    assert all(float(cell) > 0 for cell in cells[2:6])
    assert re.match(r"^\d+\.\d{3}$", cells[2])
    # One step of each plant, the MuJoCo one beside the Pinocchio one.
    plants = dict(zip(lines[0].strip("|").split("|")[6:], cells[6:], strict=True))
    assert [name.strip() for name in plants] == ["mujoco step [µs]", "pinocchio step [µs]"]
    missing = set() if importlib.util.find_spec("mujoco") else {"mujoco step [µs]"}
    for name, cell in plants.items():
        assert cell == "—" if name.strip() in missing else float(cell) > 0
