"""What a controller measures and how it derives x and Ḟ from it (ERRATA 'silent' choices)."""

from __future__ import annotations

from typing import Literal, NamedTuple

import numpy as np
import pydantic

from afsmc_pin.validation import StrictModel


class TaskMeasurement(NamedTuple):
    """An external measurement of the task frame (e.g. motion capture), world frame.

    Attributes
    ----------
    position_world : [m], shape (3,).
    velocity_world : [m/s], shape (3,).
    """

    position_world: np.ndarray
    velocity_world: np.ndarray


class SensingOptions(StrictModel):
    """How the controller obtains x and Ḟ.

    ``position``: ``estimated_fk`` computes x = FK(q) with the controller's estimated model
    (a real arm; default), ``measured`` uses an external measurement of the frame.
    ``force_rate``: ``model`` uses Ḟ = K̂ ẋ (default), ``filtered_derivative`` differentiates
    the measured force through a first-order low-pass filter of cut-off
    ``force_rate_cutoff`` [Hz]. ``force_noise_std`` adds seeded white noise to the
    measured force [N] (the simulator applies it; the controller only sees the result).
    """

    position: Literal["estimated_fk", "measured"] = "estimated_fk"
    force_rate: Literal["model", "filtered_derivative"] = "model"
    force_rate_cutoff: float = pydantic.Field(50.0, gt=0, description="[Hz]")
    force_noise_std: float = pydantic.Field(
        0.0, ge=0, description="white noise on each measured force component [N]"
    )


class FilteredDerivative:
    """Backward difference through a first-order low-pass filter, at a fixed period.

    Parameters
    ----------
    size : signal dimension.
    period : sampling period [s].
    cutoff : filter cut-off frequency [Hz].
    """

    def __init__(self, size: int, period: float, cutoff: float) -> None:
        time_constant = 1.0 / (2.0 * np.pi * cutoff)
        self.period = float(period)
        self.gain = self.period / (time_constant + self.period)
        self.size = size
        self.reset()

    def reset(self) -> None:
        """Forget the signal's history."""
        self.previous: np.ndarray | None = None
        self.rate = np.zeros(self.size)

    def update(self, value: np.ndarray) -> np.ndarray:
        """Feed one sample; return the filtered rate [unit/s]."""
        if self.previous is not None:
            raw = (value - self.previous) / self.period
            self.rate = self.rate + self.gain * (raw - self.rate)
        self.previous = np.array(value, dtype=float)
        return self.rate
