"""Sphere surface: a solid ball (material inside) or a spherical cavity (material outside)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.geometry.surface import SURFACES, NormalRates, Surface, radial_normal_rates
from afsmc_pin.validation import StrictModel

#: Normal returned at the exact centre, where every direction is as close [-].
_NORMAL_AT_CENTRE = np.array([0.0, 0.0, 1.0])


@SURFACES.register("sphere")
class Sphere(Surface):
    """Sphere of ``radius`` about ``center``.

    With ``inside = False`` (default) the material is the solid ball: free space is outside,
    the outward normal points away from the centre. With ``inside = True`` the material
    surrounds a spherical cavity (a bowl): free space is inside, the outward normal points
    toward the centre.

    Parameters
    ----------
    center : centre in the world frame [m], shape (3,).
    radius : radius [m], > 0.
    inside : free space inside the sphere (a cavity) instead of outside (a ball).
    """

    class Params(StrictModel):
        """Sphere parameters."""

        center: tuple[float, float, float] = pydantic.Field(description="centre [m]")
        radius: float = pydantic.Field(gt=0, description="radius [m]")
        inside: bool = pydantic.Field(
            False, description="false: solid ball (material inside); true: cavity"
        )

    def __init__(self, center: np.ndarray, radius: float, inside: bool = False) -> None:
        self.center = np.array(center, dtype=float)
        self.radius = float(radius)
        self.inside = bool(inside)
        #: +1 for a ball (free space outside), −1 for a cavity [-]
        self._side = -1.0 if self.inside else 1.0

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> Sphere:
        """Build from validated config parameters."""
        return cls(np.array(params.center), params.radius, params.inside)

    def signed_distance(self, position_world: np.ndarray) -> float:
        """Distance from the sphere [m], > 0 in free space."""
        radial = float(np.linalg.norm(np.asarray(position_world) - self.center))
        return self._side * (radial - self.radius)

    def normal_at(self, position_world: np.ndarray) -> np.ndarray:
        """Outward unit normal at the closest sphere point; +z at the exact centre."""
        offset = np.asarray(position_world, dtype=float) - self.center
        norm = float(np.linalg.norm(offset))
        direction = _NORMAL_AT_CENTRE if norm < 1e-12 else offset / norm
        return self._side * direction

    def closest_point(self, position_world: np.ndarray) -> np.ndarray:
        """The point c + r (x − c)/|x − c| [m], shape (3,); the top (+z) for the exact centre."""
        return self.center + self.radius * self._side * self.normal_at(position_world)

    def normal_rates(
        self, position_world: np.ndarray, velocity_world: np.ndarray, acceleration_world: np.ndarray
    ) -> NormalRates:
        """n̂ = σ (p − c)/|p − c| and its exact time derivatives (arrays of shape (..., 3))."""
        offset = np.asarray(position_world, dtype=float) - self.center
        return radial_normal_rates(
            offset, np.asarray(velocity_world, float), np.asarray(acceleration_world, float),
            self._side,
        )  # fmt: skip
