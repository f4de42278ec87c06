"""``afsmc-pin compare-plants``: one experiment on every plant, one table."""

from __future__ import annotations

import re

import pytest

from afsmc_pin.cli import main

pytest.importorskip("mujoco")


def cells(line):
    """The cells of a markdown table row (escaped pipes kept in their cell)."""
    return [cell.strip() for cell in re.split(r"(?<!\\)\|", line.strip().strip("|"))]


def test_compare_plants_tabulates_the_nominal_case_on_three_plants(capsys):
    code = main(["compare-plants", "--set", "simulation.duration=0.2"])
    assert code == 0
    lines = capsys.readouterr().out.strip().splitlines()
    header = cells(lines[0])
    rows = [dict(zip(header, cells(line), strict=True)) for line in lines[2:]]
    assert [row["plant"] for row in rows] == ["pinocchio", "mujoco/model", "mujoco/native"]
    assert all(row["status"] == "completed" for row in rows)
    difference = [float(row["max \\|ΔF\\| vs first [% F_d]"]) for row in rows]
    assert difference[0] == 0.0 and difference[1] < 1.0 and difference[2] < 5.0
    finals = [float(row["final F [N]"]) for row in rows]
    assert max(finals) - min(finals) < 0.01 * 20.0


def test_unknown_plant_variant_is_a_one_line_error(capsys):
    assert main(["compare-plants", "--plants", "pinocchio,bullet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "--plants: unknown ['bullet'] (known: pinocchio, mujoco/model, mujoco/native)" in err
