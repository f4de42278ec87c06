"""Exponential approach η_d(t) = η0 + (η1 − η0)(1 − e^(−t/T)).

The paper's x2_d = 0.5 (1 − e^(−t)) is this with η0 = 0, η1 = 0.5, T = 1 s.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.references.reference import REFERENCES, Reference, ReferenceSample
from afsmc_pin.validation import StrictModel, as_vector

Vector = float | list[float] | None


@REFERENCES.register("exponential")
class Exponential(Reference):
    """First-order approach from ``initial`` to ``final`` with time constant T.

    Parameters
    ----------
    initial : η_d(0), shape (d,).
    final : η_d(∞), shape (d,).
    time_constant : T [s].
    """

    class Params(StrictModel):
        """Exponential approach parameters; ``initial`` defaults to the starting value."""

        initial: Vector = None
        final: float | list[float]
        time_constant: float = pydantic.Field(1.0, gt=0, description="T [s]")

    def __init__(self, initial: np.ndarray, final: np.ndarray, time_constant: float) -> None:
        super().__init__(len(initial))
        self.initial = np.array(initial, dtype=float)
        self.final = np.array(final, dtype=float)
        self.time_constant = float(time_constant)
        #: η1 − η0, fixed once the reference is built
        self._step = self.final - self.initial
        self._step.flags.writeable = False

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> Exponential:
        """Build; context gives ``size``, ``start`` and ``config_key``."""
        size, key = context["size"], context["config_key"]
        initial = context["start"] if params.initial is None else params.initial
        return cls(
            as_vector(initial, size, key + ".initial"),
            as_vector(params.final, size, key + ".final"),
            params.time_constant,
        )

    vectorized = True

    def sample(self, t: float) -> ReferenceSample:
        """η_d, η̇_d = Δ e^(−t/T)/T, η̈_d = −Δ e^(−t/T)/T²."""
        decay = np.exp(-np.asarray(t, dtype=float)[..., None] / self.time_constant)
        step = self._step
        return ReferenceSample(
            self.initial + step * (1.0 - decay),
            step * decay / self.time_constant,
            -step * decay / self.time_constant**2,
        )
