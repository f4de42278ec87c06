"""Raster (zig-zag) on a surface: scan lines along û, stepped along ŵ, each move rest to rest."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import pydantic

from afsmc_pin.references.minimum_jerk import minimum_jerk_through
from afsmc_pin.references.reference import REFERENCES, ReferenceSample
from afsmc_pin.references.surface_path import SurfacePath, SurfacePathParams
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.validation import StrictModel


class RasterParams(SurfacePathParams):
    """Raster parameters: scan length, line spacing, number of lines, move durations."""

    length: float = pydantic.Field(gt=0, description="scan line length along û [m]")
    spacing: float = pydantic.Field(gt=0, description="distance between lines along ŵ [m]")
    lines: int = pydantic.Field(gt=0, description="number of scan lines")
    scan_duration: float = pydantic.Field(gt=0, description="duration of one scan line [s]")
    step_duration: float = pydantic.Field(gt=0, description="duration of one step [s]")


@REFERENCES.register("raster")
class RasterPath(SurfacePath):
    """Zig-zag: scan +length û, step +spacing ŵ, scan −length û, step, … for ``lines`` lines.

    Every scan and step is a rest-to-rest minimum-jerk move, so the path starts, turns and
    stops with zero velocity and acceleration; it holds the last point at the end.

    Parameters
    ----------
    start, task, normal, direction, start_time, config_key : see :class:`SurfacePath`.
    length : scan line length [m].
    spacing : line spacing [m].
    lines : number of scan lines.
    scan_duration : duration of one scan [s].
    step_duration : duration of one step between lines [s].
    """

    Params: ClassVar[type[StrictModel]] = RasterParams

    def __init__(
        self,
        start: np.ndarray,
        task: TaskSpace,
        normal: np.ndarray,
        direction: np.ndarray,
        length: float,
        spacing: float,
        lines: int,
        scan_duration: float,
        step_duration: float,
        start_time: float = 0.0,
        config_key: str = "references.position",
    ) -> None:
        self.uses_second_axis = lines > 1
        super().__init__(start, task, normal, direction, start_time, config_key)
        waypoints = [np.zeros(2)]
        durations = []
        for line in range(int(lines)):
            along = float(length) if line % 2 == 0 else 0.0
            waypoints.append(np.array([along, line * float(spacing)]))
            durations.append(float(scan_duration))
            if line < lines - 1:
                waypoints.append(np.array([along, (line + 1) * float(spacing)]))
                durations.append(float(step_duration))
        self.waypoints = np.array(waypoints)
        self.durations = np.array(durations)

    @classmethod
    def from_params(cls, params: RasterParams, **context: Any) -> RasterPath:
        """Build from the validated parameters and the start geometry in ``context``."""
        start, task, normal = cls.geometry(context)
        return cls(
            start, task, normal, np.array(params.direction), params.length, params.spacing,
            params.lines, params.scan_duration, params.step_duration, params.start_time,
            context["config_key"],
        )  # fmt: skip

    def plane_sample(self, t: float) -> ReferenceSample:
        """Minimum-jerk segments through the zig-zag corners."""
        return minimum_jerk_through(self.waypoints, self.durations, t)
