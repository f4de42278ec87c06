"""Desired force, task-position and posture trajectories (plugins registered by name)."""

from afsmc_pin.references.constant import Constant
from afsmc_pin.references.exponential import Exponential
from afsmc_pin.references.ramp import Ramp
from afsmc_pin.references.reference import REFERENCES, Reference, ReferenceSample
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.references.sine import Sine

__all__ = [
    "REFERENCES",
    "Constant",
    "Exponential",
    "Ramp",
    "Reference",
    "ReferenceSample",
    "ReferenceSet",
    "Sine",
]
