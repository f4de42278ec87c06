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
    assert all(float(cell) > 0 for cell in cells[2:])
    assert re.match(r"^\d+\.\d{3}$", cells[2])
