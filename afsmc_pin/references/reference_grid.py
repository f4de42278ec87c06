"""The references of a controller tabulated on its control grid, a block of rows at a time.

A controller samples its references at t_k = k·Δt. Evaluating three references per step
costs 5–15 µs of NumPy on small arrays, more than the rest of a control step. The grid
evaluates them for :data:`BLOCK` instants at once (every built-in reference broadcasts over
an array of times, :attr:`Reference.vectorized`), and a step reads one row. A time off the
grid (a real-time loop's clock, 10 µs of jitter) is read from the nearest grid row by its
Taylor expansion into the spare last row (:func:`taylor_row`): it costs what a row on the
grid costs, where evaluating the references at that time alone cost 16 times as much.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from afsmc_pin.compiled import kernel, layout
from afsmc_pin.references.reference import ReferenceSample
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.workspace import matrix_part

#: Control instants tabulated at once (0.2 s at the paper's 0.2 ms period).
BLOCK = 1024
#: A time within this fraction of a period of k·Δt is on the grid.
ON_GRID_TOLERANCE = 1e-9


class ReferenceRow(NamedTuple):
    """The references of one instant: views of a row of a grid table (:func:`reference_views`)."""

    F_d: Any
    F_d_rate: Any
    F_d_acceleration: Any
    x_d: Any
    x_d_rate: Any
    x_d_acceleration: Any
    q_d: Any
    q_d_rate: Any
    q_d_acceleration: Any


@layout
def reference_views(table, row, l, m, n):
    """One row of a grid table as F_d, Ḟ_d, F̈_d, x_d, ẋ_d, ẍ_d, q_d, q̇_d, q̈_d (views).

    The row layout of :class:`ReferenceGrid`: value, rate, acceleration of the force (l
    each), of the task position (m each), of the posture (n each).
    """
    values = table[row]
    force, position, posture = 3 * l, 3 * l + 3 * m, 3 * l + 3 * m + 3 * n
    return ReferenceRow(
        values[0:l],
        values[l : 2 * l],
        values[2 * l : force],
        values[force : force + m],
        values[force + m : force + 2 * m],
        values[force + 2 * m : position],
        values[position : position + n],
        values[position + n : position + 2 * n],
        values[position + 2 * n : posture],
    )


@layout
def table_size(l, m, n):
    """Floats of a grid table (:func:`table_part`): BLOCK + 1 rows of 3 (l + m + n)."""
    return (BLOCK + 1) * 3 * (l + m + n)


@layout
def table_part(workspace, start, l, m, n):
    """A grid table (:class:`ReferenceGrid`) in a workspace from ``start``, and the offset after."""
    return matrix_part(workspace, start, BLOCK + 1, 3 * (l + m + n))


@kernel
def taylor_row(table, row, spare, delta, l, m, n):
    """Row ``spare`` = the references δ [s] after those of row ``row``, to second order.

    For each of force, position, posture (the row layout of :func:`reference_views`):
    value + δ rate + ½δ² acceleration, rate + δ acceleration, acceleration. For |δ| ≤ Δt/2
    the value's error is ⅙|δ|³ times the largest third derivative.
    """
    source, target = table[row], table[spare]
    start = 0
    for size in (l, m, n):
        for i in range(size):
            value = source[start + i]
            rate = source[start + size + i]
            acceleration = source[start + 2 * size + i]
            target[start + i] = value + delta * (rate + 0.5 * delta * acceleration)
            target[start + size + i] = rate + delta * acceleration
            target[start + 2 * size + i] = acceleration
        start += 3 * size


class ReferenceGrid:
    """F_d, x_d, q_d and their first two derivatives at the control instants.

    Row layout (:attr:`table`): force value, rate, acceleration (l each), then position
    (m each), then posture (n each); :func:`reference_views` reads a row.

    Parameters
    ----------
    references : force (l), position (m) and posture (n) references.
    period : control period Δt [s].
    table : a ``(BLOCK + 1, 3 (l + m + n))`` array to hold the table (a part of a
        controller's workspace, :func:`table_part`), or None for an array of its own.
    """

    def __init__(
        self, references: ReferenceSet, period: float, table: np.ndarray | None = None
    ) -> None:
        self.references = references
        self.period = float(period)
        self.sizes = (references.force.size, references.position.size, references.posture.size)
        shape = (BLOCK + 1, 3 * sum(self.sizes))
        if table is not None and table.shape != shape:
            raise ValueError(f"a reference table has shape {shape}, got {table.shape}")
        #: BLOCK rows on the grid plus one spare row for a time off the grid
        self.table = np.zeros(shape) if table is None else table
        self._first = -BLOCK - 1  # grid index of table row 0 (no block yet)
        # The column slices of reference_views, read off one row of column numbers (NumPy
        # slicing is cheaper from Python than returning nine numba views).
        columns = np.arange(self.table.shape[1], dtype=float)[None, :]
        self._slices = [
            slice(int(part[0]), int(part[-1]) + 1) if part.size else slice(0, 0)
            for part in reference_views(columns, 0, *self.sizes)
        ]

    def samples(self, row: int) -> tuple[ReferenceSample, ReferenceSample, ReferenceSample]:
        """Force, position and posture samples of a table row (views of the table)."""
        values = self.table[row]
        parts = [values[part] for part in self._slices]
        return (
            ReferenceSample(*parts[0:3]),
            ReferenceSample(*parts[3:6]),
            ReferenceSample(*parts[6:9]),
        )

    def row(self, t: float) -> int:
        """Index of the table row holding the references at ``t`` [s] (filled if needed).

        On the grid (within :data:`ON_GRID_TOLERANCE` of k·Δt) row k of the table; off it,
        the spare row, from row k's Taylor expansion (:func:`taylor_row`).
        """
        steps = t / self.period
        k = round(steps)
        offset = steps - k if steps >= k else k - steps
        index = k - self._first
        if not 0 <= index < BLOCK:
            self._first = k
            self._fill(0, (k + np.arange(BLOCK)) * self.period)
            index = 0
        if offset <= ON_GRID_TOLERANCE * (
            steps if steps > 1.0 else 1.0 if steps > -1.0 else -steps
        ):
            return index
        taylor_row(self.table, index, BLOCK, t - k * self.period, *self.sizes)
        return BLOCK

    def _fill(self, start: int, times: np.ndarray) -> None:
        """Write the references at ``times`` [s] into rows ``start``, ``start + 1``..."""
        rows = self.table[start : start + len(times)]
        column = 0
        for reference in self.references:
            for part in reference.sample_times(times):
                rows[:, column : column + reference.size] = part
                column += reference.size
