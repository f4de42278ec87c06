"""``afsmc-pin bench`` measures; it asserts nothing about speed (speed lives in benchmarks)."""

from __future__ import annotations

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


def test_bench_times_the_mujoco_plant_step_beside_the_pinocchio_one(capsys):
    import importlib.util

    assert main(["bench", "--duration", "0.02", "--set", "simulation.duration=0.02"]) == 0
    header, _, row = capsys.readouterr().out.strip().splitlines()[:3]
    names = [cell.strip() for cell in header.strip("|").split("|")]
    cells = dict(zip(names, (cell.strip() for cell in row.strip("|").split("|")), strict=True))
    assert float(cells["pinocchio step [µs]"]) > 0
    if importlib.util.find_spec("mujoco") is None:
        assert cells["mujoco step [µs]"] == "—"
    else:
        assert float(cells["mujoco step [µs]"]) > 0
