"""Infinite circular cylinder: a solid rod (material inside) or a bore (material outside)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.geometry.surface import (
    SURFACES,
    NormalRates,
    Surface,
    nonzero_direction,
    radial_normal_rates,
    unit_vector,
)
from afsmc_pin.validation import StrictModel


@SURFACES.register("cylinder")
class Cylinder(Surface):
    """Cylinder of ``radius`` about the line through ``point`` along ``axis``.

    With ``inside = False`` (default) the material is the solid rod: free space is outside,
    the outward normal points radially away from the axis. With ``inside = True`` the
    material surrounds a bore: free space is inside, the normal points toward the axis.

    Parameters
    ----------
    point : a point on the axis, world frame [m], shape (3,).
    axis : axis direction (any length > 0), normalised on construction, shape (3,).
    radius : radius [m], > 0.
    inside : free space inside the cylinder (a bore) instead of outside (a rod).
    """

    class Params(StrictModel):
        """Cylinder parameters."""

        point: tuple[float, float, float] = pydantic.Field(description="point on the axis [m]")
        axis: tuple[float, float, float] = pydantic.Field(description="axis direction")
        radius: float = pydantic.Field(gt=0, description="radius [m]")
        inside: bool = pydantic.Field(
            False, description="false: solid rod (material inside); true: bore"
        )

        @pydantic.field_validator("axis")
        @classmethod
        def _nonzero_axis(cls, axis: tuple[float, float, float]) -> tuple[float, float, float]:
            return nonzero_direction(axis, "axis")

    def __init__(
        self, point: np.ndarray, axis: np.ndarray, radius: float, inside: bool = False
    ) -> None:
        self.point = np.array(point, dtype=float)
        self.axis = unit_vector(axis, "environment.surface.axis", "axis")
        self.radius = float(radius)
        self.inside = bool(inside)
        #: +1 for a rod (free space outside), −1 for a bore [-]
        self._side = -1.0 if self.inside else 1.0
        #: normal returned on the axis itself, where every radial direction is as close
        self._normal_on_axis = _perpendicular(self.axis)

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> Cylinder:
        """Build from validated config parameters."""
        return cls(np.array(params.point), np.array(params.axis), params.radius, params.inside)

    def _radial(self, position_world: np.ndarray) -> np.ndarray:
        """Component of ``position_world − point`` perpendicular to the axis [m]."""
        offset = np.asarray(position_world, dtype=float) - self.point
        return offset - np.dot(offset, self.axis) * self.axis

    def signed_distance(self, position_world: np.ndarray) -> float:
        """Distance from the cylinder [m], > 0 in free space."""
        return self._side * (float(np.linalg.norm(self._radial(position_world))) - self.radius)

    def normal_at(self, position_world: np.ndarray) -> np.ndarray:
        """Outward unit normal at the closest cylinder point (a fixed radial on the axis)."""
        radial = self._radial(position_world)
        norm = float(np.linalg.norm(radial))
        direction = self._normal_on_axis if norm < 1e-12 else radial / norm
        return self._side * direction

    def closest_point(self, position_world: np.ndarray) -> np.ndarray:
        """The point at ``radius`` from the axis, radially across from ``position_world`` [m]."""
        position_world = np.asarray(position_world, dtype=float)
        radial = self._radial(position_world)
        return position_world - radial + self.radius * self._side * self.normal_at(position_world)

    def normal_rates(
        self, position_world: np.ndarray, velocity_world: np.ndarray, acceleration_world: np.ndarray
    ) -> NormalRates:
        """n̂ = σ u/|u| (u across the axis) and its exact time derivatives, shape (..., 3)."""
        across = np.eye(3) - np.outer(self.axis, self.axis)
        offset = (np.asarray(position_world, dtype=float) - self.point) @ across
        return radial_normal_rates(
            offset, np.asarray(velocity_world, float) @ across,
            np.asarray(acceleration_world, float) @ across, self._side,
        )  # fmt: skip


def _perpendicular(axis: np.ndarray) -> np.ndarray:
    """Return a unit vector perpendicular to the unit vector ``axis``."""
    helper = np.eye(3)[int(np.argmin(np.abs(axis)))]
    perpendicular = np.cross(axis, helper)
    return perpendicular / np.linalg.norm(perpendicular)
