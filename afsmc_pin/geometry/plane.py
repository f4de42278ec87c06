"""Plane surface: a point on it and its outward normal."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.geometry.surface import (
    SURFACES,
    NormalRates,
    Surface,
    nonzero_direction,
    unit_vector,
)
from afsmc_pin.validation import StrictModel


@kernel(inline=True)
def plane_signed_distance(parameters: np.ndarray, position: np.ndarray) -> float:
    """(x − p) · n̂ [m], > 0 on the normal's side.

    Parameters
    ----------
    parameters : p [m] then n̂, shape (6,) (:meth:`Plane.compiled_geometry`).
    position : x, world frame [m], shape (3,).
    """
    return (
        (position[0] - parameters[0]) * parameters[3]
        + (position[1] - parameters[1]) * parameters[4]
        + (position[2] - parameters[2]) * parameters[5]
    )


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
        #: (p, n̂), what :func:`plane_signed_distance` reads (writeable: numba passes
        #: read-only arrays slower)
        self._geometry = np.concatenate((self.point, self.normal))

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> Plane:
        """Build from validated config parameters."""
        return cls(np.array(params.point), np.array(params.normal))

    def signed_distance(self, position_world: np.ndarray) -> float:
        """Signed distance to the plane [m], > 0 on the normal's side."""
        return plane_signed_distance(self._geometry, np.asarray(position_world, dtype=float))

    def normal_at(self, position_world: np.ndarray) -> np.ndarray:
        """The plane's outward normal (the same everywhere)."""
        return self.normal

    def closest_point(self, position_world: np.ndarray) -> np.ndarray:
        """The foot of the perpendicular, x − ((x − p)·n̂) n̂ [m], shape (3,)."""
        position_world = np.asarray(position_world, dtype=float)
        return position_world - self.signed_distance(position_world) * self.normal

    def normal_rates(
        self, position_world: np.ndarray, velocity_world: np.ndarray, acceleration_world: np.ndarray
    ) -> NormalRates:
        """The constant normal; its rates are zero (shape of ``position_world``)."""
        shape = np.shape(position_world)
        normal = np.broadcast_to(self.normal, shape).copy()
        return NormalRates(normal, np.zeros(shape), np.zeros(shape))

    def compiled_geometry(self) -> np.ndarray:
        """(p, n̂), shape (6,): the parameters of :func:`plane_signed_distance`."""
        return self._geometry
