"""Straight stroke on a surface: a minimum-jerk move of ``length`` along ``direction``.

On a curved surface the stroke is the geodesic of ``length`` (arc length) from the start.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import pydantic

from afsmc_pin.geometry.surface import Surface
from afsmc_pin.references.raster import RasterPath
from afsmc_pin.references.reference import REFERENCES
from afsmc_pin.references.surface_path import SurfacePathParams
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.validation import StrictModel


class LineParams(SurfacePathParams):
    """Line parameters: stroke length and duration."""

    length: float = pydantic.Field(gt=0, description="stroke length along û [m]")
    duration: float = pydantic.Field(gt=0, description="stroke duration [s]")


@REFERENCES.register("line")
class LinePath(RasterPath):
    """From the start point to start + ``length`` û, rest to rest in ``duration`` seconds.

    A line is a raster of one scan line: the minimum-jerk scan of :class:`RasterPath`.

    Parameters
    ----------
    start, task, surface, direction : see :class:`SurfacePath`.
    length : stroke length [m].
    duration : stroke duration [s].
    path : the other arguments of :class:`SurfacePath` (start time, orientation...).
    """

    Params: ClassVar[type[StrictModel]] = LineParams

    def __init__(
        self,
        start: np.ndarray,
        task: TaskSpace,
        surface: Surface,
        direction: np.ndarray,
        length: float,
        duration: float,
        **path: Any,
    ) -> None:
        super().__init__(
            start, task, surface, direction, length, spacing=0.0, lines=1,
            scan_duration=duration, step_duration=duration, **path,
        )  # fmt: skip

    @classmethod
    def from_params(cls, params: LineParams, **context: Any) -> LinePath:  # type: ignore[override]
        """Build from the validated parameters and the start geometry in ``context``."""
        return cls(
            **cls.path_arguments(params, context), length=params.length, duration=params.duration
        )
