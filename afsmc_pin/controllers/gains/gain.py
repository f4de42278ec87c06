"""Controller gains given as one value for every joint/axis or one value per joint/axis."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
import pydantic

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.validation import as_vector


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
