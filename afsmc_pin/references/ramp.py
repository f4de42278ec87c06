"""Ramp η_d from ``initial`` to ``final`` over ``duration`` from ``start_time``, then hold."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.references.reference import REFERENCES, Reference, ReferenceSample
from afsmc_pin.validation import StrictModel, as_vector

Vector = float | list[float] | None


@REFERENCES.register("ramp")
class Ramp(Reference):
    """Linear ramp between two values, constant before and after.

    Parameters
    ----------
    initial : value before ``start_time``, shape (d,).
    final : value after ``start_time + duration``, shape (d,).
    duration : ramp duration [s].
    start_time : ramp start [s].
    """

    class Params(StrictModel):
        """Ramp parameters; ``initial`` defaults to the starting value."""

        initial: Vector = None
        final: float | list[float]
        duration: float = pydantic.Field(gt=0, description="ramp duration [s]")
        start_time: float = pydantic.Field(0.0, ge=0, description="ramp start [s]")

    def __init__(
        self, initial: np.ndarray, final: np.ndarray, duration: float, start_time: float = 0.0
    ) -> None:
        super().__init__(len(initial))
        self.initial = np.array(initial, dtype=float)
        self.final = np.array(final, dtype=float)
        self.duration = float(duration)
        self.start_time = float(start_time)

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> Ramp:
        """Build; context gives ``size``, ``start`` and ``config_key``."""
        size, key = context["size"], context["config_key"]
        initial = context["start"] if params.initial is None else params.initial
        return cls(
            as_vector(initial, size, key + ".initial"),
            as_vector(params.final, size, key + ".final"),
            params.duration,
            params.start_time,
        )

    vectorized = True

    def sample(self, t: float | np.ndarray) -> ReferenceSample:
        """Piecewise linear value; the acceleration is zero (impulses at the kinks omitted)."""
        t = np.asarray(t, dtype=float)[..., None]
        fraction = np.clip((t - self.start_time) / self.duration, 0.0, 1.0)
        slope = (self.final - self.initial) / self.duration
        ramping = (self.start_time <= t) & (t < self.start_time + self.duration)
        zeros = np.zeros((*t.shape[:-1], self.size))
        return ReferenceSample(
            self.initial + fraction * (self.final - self.initial),
            np.where(ramping, slope, zeros),
            zeros,
        )
