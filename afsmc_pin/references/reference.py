"""Reference trajectory interface: desired value and its first two time derivatives."""

from __future__ import annotations

from abc import abstractmethod
from typing import NamedTuple

import numpy as np

from afsmc_pin.registry import Plugin, Registry


class ReferenceSample(NamedTuple):
    """A reference at one instant.

    Attributes
    ----------
    value : η_d(t), shape (d,).
    rate : η̇_d(t), shape (d,).
    acceleration : η̈_d(t), shape (d,).
    """

    value: np.ndarray
    rate: np.ndarray
    acceleration: np.ndarray


class Reference(Plugin):
    """A desired trajectory η_d(t) of dimension ``size`` (force, task position or posture).

    A reference whose :meth:`sample` also takes an array of N times and returns rows of shape
    (N, d) (NumPy broadcasting over ``t``) says so with ``vectorized = True``; every built-in
    one does. Controllers tabulate references over their control grid with
    :meth:`sample_times` (:class:`~afsmc_pin.references.reference_grid.ReferenceGrid`).

    Parameters
    ----------
    size : dimension d of the reference.
    """

    #: whether :meth:`sample` broadcasts over an array of times
    vectorized = False

    def __init__(self, size: int) -> None:
        self.size = int(size)

    @abstractmethod
    def sample(self, t: float) -> ReferenceSample:
        """Desired value, rate and acceleration at time ``t`` [s]."""

    def sample_times(self, times: np.ndarray) -> ReferenceSample:
        """Samples at N times [s]: value, rate and acceleration of shape (N, d) each."""
        times = np.asarray(times, dtype=float)
        if self.vectorized:
            return self.sample(times)  # type: ignore[arg-type]
        samples = [self.sample(float(t)) for t in times]
        return ReferenceSample(
            *(
                np.array([sample[part] for sample in samples], dtype=float).reshape(
                    len(times), self.size
                )
                for part in range(3)
            )
        )


REFERENCES: Registry[type[Reference]] = Registry("reference", Reference)
