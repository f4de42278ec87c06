"""The results of a sweep as a table: one row per case, its overrides, status and metrics."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.output_files import atomic_write


@dataclass(frozen=True)
class SweepTable:
    """The results of a sweep, one row per case in case order.

    Attributes
    ----------
    sweep : the sweep that was run.
    results : one :class:`CaseResult` per case, ordered by case index.
    """

    sweep: Sweep
    results: tuple[CaseResult, ...]

    @property
    def override_keys(self) -> list[str]:
        """The dotted keys the cases set, in first-seen order."""
        keys: dict[str, None] = {}
        for result in self.results:
            keys.update(dict.fromkeys(result.case.overrides))
        return list(keys)

    def rows(self) -> list[dict[str, Any]]:
        """Flat rows: ``case``, the overrides, ``status``, ``message``, then every metric.

        A list metric becomes ``name[1]``, ``name[2]``... (1-based, as τ1, τ2), a mapping
        ``name.key``.
        """
        keys = self.override_keys
        rows = []
        for result in self.results:
            row: dict[str, Any] = {"case": result.case.index}
            row.update({key: result.case.overrides.get(key) for key in keys})
            row["status"] = result.status
            row["message"] = result.message
            row.update(flatten_metrics(result.metrics))
            rows.append(row)
        return rows

    @property
    def columns(self) -> list[str]:
        """Column names, in order (the union over the rows)."""
        columns: dict[str, None] = {}
        for row in self.rows():
            columns.update(dict.fromkeys(row))
        return list(columns)

    def column(self, name: str) -> list[Any]:
        """One column, in case order (None where a row lacks it)."""
        if name not in self.columns:
            raise KeyError(f"no column '{name}' (columns: {', '.join(self.columns)})")
        return [row.get(name) for row in self.rows()]

    def write_csv(self, path: Path) -> Path:
        """Write the table as CSV atomically (a missing value is an empty cell); return it."""
        columns = self.columns
        rows = self.rows()

        def write(stream: TextIO) -> None:
            writer = csv.DictWriter(stream, columns)
            writer.writeheader()
            for row in rows:
                writer.writerow({key: csv_cell(row.get(key)) for key in columns})

        return atomic_write(Path(path), write)


def flatten_metrics(metrics: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flat metric columns: a list gives ``name[1]``, ``name[2]``..., a mapping ``name.key``."""
    flat: dict[str, Any] = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten_metrics(value, name + "."))
        elif isinstance(value, (list, tuple)):
            for i, item in enumerate(value, start=1):
                flat[f"{name}[{i}]"] = item
        else:
            flat[name] = value
    return flat


def csv_cell(value: Any) -> Any:
    """A metric value as a CSV cell: empty for None/NaN, JSON for a list or mapping."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, (dict, list)):
        return json.dumps(value)
    return value
