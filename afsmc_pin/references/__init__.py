"""Desired force, task-position and posture trajectories (plugins registered by name)."""

from afsmc_pin.references.circle import CirclePath
from afsmc_pin.references.constant import Constant
from afsmc_pin.references.exponential import Exponential
from afsmc_pin.references.line import LinePath
from afsmc_pin.references.minimum_jerk import (
    MinimumJerk,
    minimum_jerk_profile,
    minimum_jerk_through,
)
from afsmc_pin.references.ramp import Ramp
from afsmc_pin.references.raster import RasterPath
from afsmc_pin.references.reference import REFERENCES, Reference, ReferenceSample
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.references.sine import Sine
from afsmc_pin.references.surface_path import SurfacePath

__all__ = [
    "REFERENCES",
    "CirclePath",
    "Constant",
    "Exponential",
    "LinePath",
    "MinimumJerk",
    "Ramp",
    "RasterPath",
    "Reference",
    "ReferenceSample",
    "ReferenceSet",
    "Sine",
    "SurfacePath",
    "minimum_jerk_profile",
    "minimum_jerk_through",
]
