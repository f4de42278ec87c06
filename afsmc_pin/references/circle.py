"""Circle on a surface, e.g. wiping: the start point is on the circle, the speed ramps up."""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import pydantic

from afsmc_pin.geometry.surface import Surface
from afsmc_pin.references.minimum_jerk import minimum_jerk_profile
from afsmc_pin.references.reference import REFERENCES, ReferenceSample
from afsmc_pin.references.surface_path import SurfacePath, SurfacePathParams
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.validation import StrictModel


class CircleParams(SurfacePathParams):
    """Circle parameters; ``direction`` points from the start point to the centre."""

    radius: float = pydantic.Field(gt=0, description="radius [m]")
    period: float = pydantic.Field(gt=0, description="time of one revolution at full speed [s]")
    ramp_time: float = pydantic.Field(
        1.0, ge=0, description="minimum-jerk ramp of the angular speed from 0 [s]"
    )
    clockwise: bool = pydantic.Field(False, description="sense seen from free space")


@REFERENCES.register("circle")
class CirclePath(SurfacePath):
    """Circle of ``radius`` through the start point, centre at start + radius û.

    The angle φ(t) runs counter-clockwise about the outward normal (clockwise if asked),
    and the angular speed φ̇ = ω s(t/T_r) rises from 0 to ω = 2π/period along the
    minimum-jerk profile s over the ramp time T_r, so the path starts at rest with zero
    acceleration; it then turns at constant speed until the end of the run:

        φ = ω T_r (5τ⁴/2 − 3τ⁵ + τ⁶) for τ = t/T_r < 1, then φ = ω (t − T_r/2),
        (a, b) = (r (1 − cos φ), ∓ r sin φ)   in the plane axes (û, ŵ).

    On a curved surface this plane circle is rolled on (:class:`SurfacePath`): a curve of
    geodesic curvature 1/r, the arc length r φ.

    Parameters
    ----------
    start, task, surface, direction : see :class:`SurfacePath`.
    radius : r [m].
    period : time of one revolution at full speed [s].
    ramp_time : T_r [s]; 0 starts at full speed.
    clockwise : turn clockwise seen from free space.
    path : the other arguments of :class:`SurfacePath` (start time, orientation...).
    """

    Params: ClassVar[type[StrictModel]] = CircleParams

    def __init__(
        self,
        start: np.ndarray,
        task: TaskSpace,
        surface: Surface,
        direction: np.ndarray,
        radius: float,
        period: float,
        ramp_time: float = 1.0,
        clockwise: bool = False,
        **path: Any,
    ) -> None:
        self.radius = float(radius)
        self.omega = 2.0 * np.pi / float(period)
        self.ramp_time = float(ramp_time)
        self.sense = -1.0 if clockwise else 1.0
        super().__init__(start, task, surface, direction, **path)

    @classmethod
    def from_params(cls, params: CircleParams, **context: Any) -> CirclePath:
        """Build from the validated parameters and the start geometry in ``context``."""
        return cls(
            **cls.path_arguments(params, context), radius=params.radius, period=params.period,
            ramp_time=params.ramp_time, clockwise=params.clockwise,
        )  # fmt: skip

    def angle(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """φ [rad], φ̇ [rad/s], φ̈ [rad/s²] at ``t`` [s] after the start (``t`` may be an array)."""
        t = np.asarray(t, dtype=float)
        ramp_time, omega = self.ramp_time, self.omega
        tau = np.clip(t / ramp_time, 0.0, 1.0) if ramp_time > 0.0 else np.ones_like(t)
        profile = minimum_jerk_profile(tau)
        integral = tau**4 * (2.5 - 3.0 * tau + tau * tau)
        turning = t >= ramp_time
        at_rest = t <= 0.0
        phi = np.where(turning, omega * (t - 0.5 * ramp_time), omega * ramp_time * integral)
        rate = np.where(turning, omega, omega * profile.value)
        acceleration = np.where(
            turning, 0.0, omega * profile.rate / (ramp_time if ramp_time > 0.0 else 1.0)
        )
        return (
            np.where(at_rest, 0.0, phi),
            np.where(at_rest, 0.0, rate),
            np.where(at_rest, 0.0, acceleration),
        )

    def plane_sample(self, t: float) -> ReferenceSample:
        """Plane coordinates (r (1 − cos φ), −σ r sin φ), σ = +1 anticlockwise, and rates."""
        phi, rate, acceleration = self.angle(t)
        cos, sin = np.cos(phi), np.sin(phi)
        r, sense = self.radius, self.sense
        return ReferenceSample(
            np.stack([r * (1.0 - cos), -sense * r * sin], axis=-1),
            np.stack([r * sin * rate, -sense * r * cos * rate], axis=-1),
            np.stack(
                [
                    r * (cos * rate**2 + sin * acceleration),
                    -sense * r * (cos * acceleration - sin * rate**2),
                ],
                axis=-1,
            ),
        )
