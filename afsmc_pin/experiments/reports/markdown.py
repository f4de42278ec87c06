"""Markdown tables, as printed by ``afsmc-pin compare`` and written into reports."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any


def markdown_table(header: Sequence[Any], rows: Iterable[Sequence[Any]]) -> list[str]:
    """The lines of a markdown table: header, separator, one line per row.

    Cells are written with ``str``; a ``|`` in a cell is escaped and a line break becomes a
    space, so every row stays one table row.
    """
    lines = [_row(header), "| " + " | ".join("---" for _ in header) + " |"]
    lines += [_row(row) for row in rows]
    return lines


def _row(cells: Sequence[Any]) -> str:
    return "| " + " | ".join(str(c).replace("|", "\\|").replace("\n", " ") for c in cells) + " |"
