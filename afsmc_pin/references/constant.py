"""Constant reference η_d(t) = value."""

from __future__ import annotations

from typing import Any

import numpy as np

from afsmc_pin.references.reference import REFERENCES, Reference, ReferenceSample
from afsmc_pin.validation import StrictModel, as_vector

Vector = float | list[float] | None


@REFERENCES.register("constant")
class Constant(Reference):
    """η_d(t) = value, with zero rate and acceleration.

    Parameters
    ----------
    value : the set-point, shape (d,).
    """

    class Params(StrictModel):
        """Constant reference parameters; ``value`` defaults to the starting value."""

        value: Vector = None

    def __init__(self, value: np.ndarray) -> None:
        super().__init__(len(value))
        self.value = np.array(value, dtype=float)

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> Constant:
        """Build; context gives ``size``, ``start`` (default value) and ``config_key``."""
        value = context["start"] if params.value is None else params.value
        return cls(as_vector(value, context["size"], context["config_key"] + ".value"))

    vectorized = True

    def sample(self, t: float) -> ReferenceSample:
        """The constant value."""
        zeros = np.zeros((*np.shape(t), self.size))
        return ReferenceSample(zeros + self.value, zeros, zeros.copy())
