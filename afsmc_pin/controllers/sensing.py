"""What a controller measures and how it derives x and Ḟ from it (ERRATA 'silent' choices)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from afsmc_pin.sensing_options import (  # noqa: F401 (re-exported: the config models)
    ForceSensorOptions,
    SensingOptions,
    ToolLoad,
)


class TaskMeasurement(NamedTuple):
    """An external measurement of the task frame (e.g. motion capture), world frame.

    Attributes
    ----------
    position_world : [m], shape (3,).
    velocity_world : [m/s], shape (3,).
    """

    position_world: np.ndarray
    velocity_world: np.ndarray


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
