"""Plane surface: a point on it and its outward normal."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.contacts.surface import (
    SURFACES,
    Surface,
    components,
    nonzero_direction,
    unit_vector,
)
from afsmc_pin.validation import StrictModel


@SURFACES.register("plane")
class Plane(Surface):
    """Infinite plane through ``point`` with outward unit ``normal``.

    Parameters
    ----------
    point : a point of the plane in the world frame [m], shape (3,).
    normal : outward normal (into free space), normalised on construction, shape (3,).
    """

    constant_normal = True

    class Params(StrictModel):
        """Plane parameters."""

        point: tuple[float, float, float] = pydantic.Field(description="point on the plane [m]")
        normal: tuple[float, float, float] = pydantic.Field(
            description="outward normal, into free space (any length > 0)"
        )

        @pydantic.field_validator("normal")
        @classmethod
        def _nonzero_normal(cls, normal: tuple[float, float, float]) -> tuple[float, float, float]:
            return nonzero_direction(normal, "normal")

    def __init__(self, point: np.ndarray, normal: np.ndarray) -> None:
        self.point = np.array(point, dtype=float)
        self.normal = unit_vector(normal, "environment.surface.normal")
        self.point.flags.writeable = False
        self.normal.flags.writeable = False
        self._point_xyz = components(self.point)
        self._normal_xyz = components(self.normal)

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> Plane:
        """Build from validated config parameters."""
        return cls(np.array(params.point), np.array(params.normal))

    def signed_distance(self, position_world: np.ndarray) -> float:
        """Signed distance to the plane [m], > 0 on the normal's side."""
        x, y, z = components(position_world)
        px, py, pz = self._point_xyz
        nx, ny, nz = self._normal_xyz
        return (x - px) * nx + (y - py) * ny + (z - pz) * nz

    def normal_at(self, position_world: np.ndarray) -> np.ndarray:
        """The plane's outward normal (the same everywhere)."""
        return self.normal
