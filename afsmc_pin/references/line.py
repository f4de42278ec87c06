"""Straight stroke on a surface: a minimum-jerk move of ``length`` along ``direction``."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import pydantic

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
    start, task, normal, direction, start_time, config_key : see :class:`SurfacePath`.
    length : stroke length [m].
    duration : stroke duration [s].
    """

    Params: ClassVar[type[StrictModel]] = LineParams

    def __init__(
        self,
        start: np.ndarray,
        task: TaskSpace,
        normal: np.ndarray,
        direction: np.ndarray,
        length: float,
        duration: float,
        start_time: float = 0.0,
        config_key: str = "references.position",
    ) -> None:
        super().__init__(
            start, task, normal, direction, length, spacing=0.0, lines=1,
            scan_duration=duration, step_duration=duration, start_time=start_time,
            config_key=config_key,
        )  # fmt: skip

    @classmethod
    def from_params(cls, params: LineParams, **context: Any) -> LinePath:  # type: ignore[override]
        """Build from the validated parameters and the start geometry in ``context``."""
        start, task, normal = cls.geometry(context)
        return cls(
            start, task, normal, np.array(params.direction), params.length, params.duration,
            params.start_time, context["config_key"],
        )  # fmt: skip
