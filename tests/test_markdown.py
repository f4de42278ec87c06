"""The markdown table writer shared by compare, bench and the reproduction report."""

from __future__ import annotations

from afsmc_pin.experiments.reports.markdown import markdown_table


def test_table_lines_and_escaped_cells():
    lines = markdown_table(["a", "b"], [[1, "x|y"], ["two\nlines", 2.5]])
    assert lines == ["| a | b |", "| --- | --- |", "| 1 | x\\|y |", "| two lines | 2.5 |"]
