"""Sinusoid η_d(t) = offset + amplitude · sin(2π f t + phase)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.references.reference import REFERENCES, Reference, ReferenceSample
from afsmc_pin.validation import StrictModel, as_vector

Vector = float | list[float] | None


@REFERENCES.register("sine")
class Sine(Reference):
    """Sinusoidal reference.

    Parameters
    ----------
    offset : mean value, shape (d,).
    amplitude : amplitude, shape (d,).
    frequency : f [Hz].
    phase : phase [rad], shape (d,).
    """

    class Params(StrictModel):
        """Sine parameters; ``offset`` defaults to the starting value."""

        offset: Vector = None
        amplitude: float | list[float]
        frequency: float = pydantic.Field(gt=0, description="f [Hz]")
        phase: float | list[float] = 0.0

    def __init__(
        self, offset: np.ndarray, amplitude: np.ndarray, frequency: float, phase: np.ndarray
    ) -> None:
        super().__init__(len(offset))
        self.offset = np.array(offset, dtype=float)
        self.amplitude = np.array(amplitude, dtype=float)
        self.omega = 2.0 * np.pi * float(frequency)
        self.phase = np.array(phase, dtype=float)

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> Sine:
        """Build; context gives ``size``, ``start`` and ``config_key``."""
        size, key = context["size"], context["config_key"]
        offset = context["start"] if params.offset is None else params.offset
        return cls(
            as_vector(offset, size, key + ".offset"),
            as_vector(params.amplitude, size, key + ".amplitude"),
            params.frequency,
            as_vector(params.phase, size, key + ".phase"),
        )

    vectorized = True

    def sample(self, t: float) -> ReferenceSample:
        """Value and its analytic derivatives."""
        angle = self.omega * np.asarray(t, dtype=float)[..., None] + self.phase
        return ReferenceSample(
            self.offset + self.amplitude * np.sin(angle),
            self.amplitude * self.omega * np.cos(angle),
            -self.amplitude * self.omega**2 * np.sin(angle),
        )
