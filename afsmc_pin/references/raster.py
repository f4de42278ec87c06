"""Raster (zig-zag) on a surface: scan lines along û, stepped along ŵ, each move rest to rest."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import pydantic

from afsmc_pin.geometry.surface import Surface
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
    stops with zero velocity and acceleration; it holds the last point at the end. On a
    curved surface scans and steps are geodesic segments of the same lengths.

    Parameters
    ----------
    start, task, surface, direction : see :class:`SurfacePath`.
    length : scan line length [m].
    spacing : line spacing [m].
    lines : number of scan lines.
    scan_duration : duration of one scan [s].
    step_duration : duration of one step between lines [s].
    path : the other arguments of :class:`SurfacePath` (start time, orientation...).
    """

    Params: ClassVar[type[StrictModel]] = RasterParams

    def __init__(
        self,
        start: np.ndarray,
        task: TaskSpace,
        surface: Surface,
        direction: np.ndarray,
        length: float,
        spacing: float,
        lines: int,
        scan_duration: float,
        step_duration: float,
        **path: Any,
    ) -> None:
        self.uses_second_axis = lines > 1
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
        self.plane_duration = float(np.sum(self.durations))
        super().__init__(start, task, surface, direction, **path)

    @classmethod
    def from_params(cls, params: RasterParams, **context: Any) -> RasterPath:
        """Build from the validated parameters and the start geometry in ``context``."""
        return cls(
            **cls.path_arguments(params, context), length=params.length, spacing=params.spacing,
            lines=params.lines, scan_duration=params.scan_duration,
            step_duration=params.step_duration,
        )  # fmt: skip

    def plane_sample(self, t: float) -> ReferenceSample:
        """Minimum-jerk segments through the zig-zag corners."""
        return minimum_jerk_through(self.waypoints, self.durations, t)
