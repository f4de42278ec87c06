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

    Parameters
    ----------
    size : dimension d of the reference.
    """

    def __init__(self, size: int) -> None:
        self.size = int(size)

    @abstractmethod
    def sample(self, t: float) -> ReferenceSample:
        """Desired value, rate and acceleration at time ``t`` [s]."""


REFERENCES: Registry[type[Reference]] = Registry("reference", Reference)
