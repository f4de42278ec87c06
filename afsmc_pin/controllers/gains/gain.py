"""Controller gains: one value for every joint/axis, one per joint/axis, or a task-space matrix."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
import pydantic

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.validation import as_vector, short_repr


def _non_negative(value: Any) -> float | tuple[float, ...]:
    """Accept a number or a list of numbers, every one finite and ≥ 0."""
    values = value if isinstance(value, (list, tuple)) else [value]
    numbers = []
    for item in values:
        if isinstance(item, bool) or not isinstance(item, (int, float)):
            raise ValueError("a gain must be a number or a list of numbers")
        if not (np.isfinite(item) and item >= 0):
            raise ValueError("gains must be finite and >= 0")
        numbers.append(float(item))
    return tuple(numbers) if isinstance(value, (list, tuple)) else numbers[0]


#: A gain in a ``Params`` model: a scalar (broadcast) or one non-negative value per entry.
Gain = Annotated[float | tuple[float, ...], pydantic.BeforeValidator(_non_negative)]


def gain_vector(value: float | tuple[float, ...] | None, size: int, key: str) -> np.ndarray:
    """Return the gain as a vector of length ``size`` (a scalar is broadcast).

    Parameters
    ----------
    value : validated :data:`Gain`; None (left out and not derived) is an error.
    size : number of joints or task axes the gain applies to.
    key : config key, for the error message if the length is wrong.
    """
    if value is None:
        raise ConfigError(key, "has no value: give one, or let the controller derive it")
    return as_vector(value, size, key, key.rpartition(".")[2])


def _number_or_rows(value: Any) -> float | tuple[float, ...] | tuple[tuple[float, ...], ...]:
    """Accept a number or a list of numbers (each ≥ 0), or a list of rows of finite numbers."""
    if (
        isinstance(value, (list, tuple))
        and value
        and all(isinstance(row, (list, tuple)) for row in value)
    ):
        rows = []
        for row in value:
            for item in row:
                if isinstance(item, bool) or not isinstance(item, (int, float)):
                    raise ValueError("a gain matrix must be a list of rows of numbers")
                if not np.isfinite(item):
                    raise ValueError("a gain matrix's entries must be finite")
            rows.append(tuple(float(item) for item in row))
        return tuple(rows)
    return _non_negative(value)


#: A task-space gain: a scalar (s I), one non-negative value per axis (a diagonal matrix), or
#: an m×m symmetric positive semi-definite matrix given as a list of m rows.
MatrixGain = Annotated[
    float | tuple[float, ...] | tuple[tuple[float, ...], ...],
    pydantic.BeforeValidator(_number_or_rows),
]


def gain_matrix(value: Any, size: int, key: str) -> np.ndarray:
    """Return a :data:`MatrixGain` as a ``size``×``size`` matrix.

    A scalar s becomes s I and a vector its diagonal matrix (the law then acts per axis, as
    it did with per-axis gains); a matrix must be ``size``×``size``, symmetric (to 1e-9 of
    its largest entry) and positive semi-definite (a spring or damper stores or dissipates
    energy in every direction).

    Parameters
    ----------
    value : validated :data:`MatrixGain`; None (left out and not derived) is an error.
    size : number of task axes m.
    key : config key, for the error message.
    """
    if value is None:
        raise ConfigError(key, "has no value: give one, or let the controller derive it")
    name = key.rpartition(".")[2]
    if not (isinstance(value, (list, tuple)) and value and isinstance(value[0], (list, tuple))):
        return np.diag(as_vector(value, size, key, name))
    rows = [len(row) for row in value]
    if any(length != size for length in rows) or len(rows) != size:
        raise ConfigError(
            key,
            f"{name} must be a number, {size} numbers or a {size}x{size} matrix (got "
            f"{len(rows)} rows of {sorted(set(rows))} entries: {short_repr(value)})",
        )
    matrix = np.array(value, dtype=float)
    scale = max(float(np.max(np.abs(matrix))), np.finfo(float).tiny)
    if not np.allclose(matrix, matrix.T, rtol=0.0, atol=1e-9 * scale):
        raise ConfigError(key, f"{name} must be a symmetric matrix (got {short_repr(value)})")
    matrix = 0.5 * (matrix + matrix.T)
    smallest = float(np.linalg.eigvalsh(matrix)[0])
    if smallest < -1e-9 * scale:
        raise ConfigError(
            key,
            f"{name} must be positive semi-definite (smallest eigenvalue {smallest:.3g}; got "
            f"{short_repr(value)})",
        )
    return matrix


def gain_rows(matrix: np.ndarray) -> tuple[tuple[float, ...], ...]:
    """A derived gain matrix as the rows a :data:`MatrixGain` holds (what a config would give)."""
    return tuple(tuple(float(entry) for entry in row) for row in np.asarray(matrix))
