"""Table 3 of the paper against ours: peaks of x1, F, τ1, τ2 for ten initial PI gains."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import NamedTuple, TextIO

import numpy as np

from afsmc_pin.output_files import atomic_write
from afsmc_pin.reproduce.paper_experiments import FORCE_RATE
from afsmc_pin.reproduce.results import Reproduction, metric

#: The four columns: name in the paper, our metric, unit.
TABLE3_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("max(x1)", "task_position_max_m.x", "m"),
    ("max(F)", "force_max_N", "N"),
    ("max(tau1)", "torque_max_abs_Nm[1]", "N·m"),
    ("max(tau2)", "torque_max_abs_Nm[2]", "N·m"),
)

#: Table 3 as printed: (K_P0, K_I0) -> max(x1) [m], max(F) [N], max(τ1), max(τ2) [N·m].
PAPER_TABLE3: tuple[tuple[float, float, tuple[float, float, float, float]], ...] = (
    (100, 100, (0.6221, 121.2892, 149.8136, 27.9641)),
    (150, 100, (0.6221, 120.5161, 149.4271, 34.7235)),
    (100, 150, (0.6213, 112.7963, 148.2077, 28.1165)),
    (150, 150, (0.6213, 112.7133, 148.0053, 34.9203)),
    (300, 150, (0.6207, 107.3273, 281.3320, 56.0344)),
    (150, 300, (0.6193, 92.9236, 145.1045, 35.5135)),
    (300, 300, (0.6192, 91.6388, 281.3320, 56.3469)),
    (450, 300, (0.6187, 86.6108, 418.2479, 76.9534)),
    (300, 450, (0.6180, 80.0001, 281.3320, 56.6598)),
    (100, 450, (0.6189, 89.1374, 142.7592, 30.0929)),
)


class Table3Row(NamedTuple):
    """One gain pair: the paper's four peaks, ours, and |ours − paper| / |paper|."""

    K_P0: float
    K_I0: float
    paper: tuple[float, ...]
    ours: tuple[float, ...]
    status: str

    @property
    def relative_error(self) -> tuple[float, ...]:
        """|ours − paper| / |paper| per column [-] (nan where ours is missing)."""
        return tuple(
            abs(o - p) / abs(p) if np.isfinite(o) else float("nan")
            for o, p in zip(self.ours, self.paper, strict=True)
        )


#: The wall of the paper's experiments, x1e [m]: max(x1) − x1e = max(F)/k.
WALL_X1 = 0.61


class Table3(NamedTuple):
    """Table 3 under one reading of Ḟ, over a horizon of ``horizon_s`` [s]."""

    force_rate: str
    rows: tuple[Table3Row, ...]
    horizon_s: float

    def penetration_relative_error(self) -> float:
        """Mean relative error of max(x1) − x1e (the x1 column measured from the wall) [-]."""
        errors = [
            abs((row.ours[0] - WALL_X1) - (row.paper[0] - WALL_X1)) / (row.paper[0] - WALL_X1)
            for row in self.rows
        ]
        return float(np.nanmean(errors))

    def mean_relative_error(self) -> tuple[float, ...]:
        """Mean relative error per column [-]."""
        errors = np.array([row.relative_error for row in self.rows])
        return tuple(float(value) for value in np.nanmean(errors, axis=0))


def table3(reproduction: Reproduction, force_rate: str = "model") -> Table3:
    """Our Table 3 from the ``table3`` experiment's cases with the given Ḟ reading."""
    rows = []
    horizon = 0.0
    readings = reproduction.values("table3", FORCE_RATE)
    for K_P0, K_I0, paper in PAPER_TABLE3:
        where: dict[str, object] = {"controller__K_P0": K_P0, "controller__K_I0": K_I0}
        if readings:
            where["sensing__force_rate"] = force_rate
        result = reproduction.case("table3", **where)
        ours = tuple(_number(metric(result, name)) for _, name, _ in TABLE3_COLUMNS)
        rows.append(Table3Row(K_P0, K_I0, paper, ours, result.status))
        horizon = max(horizon, _number(metric(result, "simulated_time_s")))
    return Table3(force_rate, tuple(rows), horizon)


def write_table3_csv(table: Table3, path: Path) -> Path:
    """Write one reading's table: one row per gain pair; paper, ours, relative error."""
    header = ["K_P0", "K_I0", "status"]
    for name, _, _ in TABLE3_COLUMNS:
        header += [f"{name} paper", f"{name} ours", f"{name} relative error"]

    def write(stream: TextIO) -> None:
        writer = csv.writer(stream)
        writer.writerow(header)
        for row in table.rows:
            cells: list[object] = [f"{row.K_P0:g}", f"{row.K_I0:g}", row.status]
            for paper, ours, error in zip(row.paper, row.ours, row.relative_error, strict=True):
                cells += [paper, f"{ours:.6g}", f"{error:.4f}"]
            writer.writerow(cells)

    return atomic_write(Path(path), write)


def _number(value: object) -> float:
    return float(value) if isinstance(value, (int, float)) else float("nan")
