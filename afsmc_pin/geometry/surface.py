"""Surface geometry: where the environment is, its outward normal, how to draw it."""

from __future__ import annotations

from abc import abstractmethod
from typing import NamedTuple

import numpy as np
import pydantic_core

from afsmc_pin.registry import Plugin, Registry


class NormalRates(NamedTuple):
    """The outward normal along a curve on a surface and its time derivatives.

    Attributes
    ----------
    normal : n̂(p(t)), shape (..., 3).
    rate : dn̂/dt [1/s], shape (..., 3).
    acceleration : d²n̂/dt² [1/s²], shape (..., 3).
    """

    normal: np.ndarray
    rate: np.ndarray
    acceleration: np.ndarray


#: Step along a curve of the finite differences of :meth:`Surface.normal_rates` [m].
NORMAL_DIFFERENCE_STEP = 1e-4


class Surface(Plugin):
    """Boundary of the environment's material.

    The outward normal points from the material into free space (a table's normal is up).
    A plugin supplies :meth:`signed_distance` (a true Euclidean distance) and
    :meth:`normal_at`; :meth:`closest_point` and :meth:`normal_rates` follow from them
    (the built-in surfaces override them with closed forms).
    """

    @abstractmethod
    def signed_distance(self, position_world: np.ndarray) -> float:
        """Distance from the surface [m]: > 0 in free space, < 0 inside the material."""

    #: whether :meth:`normal_at` is the same everywhere (a plane)
    constant_normal = False

    @abstractmethod
    def normal_at(self, position_world: np.ndarray) -> np.ndarray:
        """Outward unit normal at the surface point closest to ``position_world``, shape (3,)."""

    def closest_point(self, position_world: np.ndarray) -> np.ndarray:
        """The surface point closest to ``position_world`` [m], shape (3,).

        x − d(x) n̂(x): exact when :meth:`signed_distance` is the Euclidean distance and
        :meth:`normal_at` the normal at the closest point, as the interface requires.
        """
        position_world = np.asarray(position_world, dtype=float)
        return position_world - self.signed_distance(position_world) * self.normal_at(
            position_world
        )

    def normal_rates(
        self, position_world: np.ndarray, velocity_world: np.ndarray, acceleration_world: np.ndarray
    ) -> NormalRates:
        """n̂, dn̂/dt and d²n̂/dt² along a curve through ``position_world`` on the surface.

        The curve passes the point [m] with velocity [m/s] and acceleration [m/s²] (each of
        shape (3,) or (N, 3)). The base class differentiates :meth:`normal_at` along
        p + v h + a h²/2 by central differences, steps of :data:`NORMAL_DIFFERENCE_STEP`;
        relative error ≈ 1e-6 for curvature radii ≫ 0.1 mm (O(step²), the third derivative).
        """
        points = np.atleast_2d(np.asarray(position_world, dtype=float))
        velocities = np.broadcast_to(np.asarray(velocity_world, dtype=float), points.shape)
        accelerations = np.broadcast_to(np.asarray(acceleration_world, dtype=float), points.shape)
        normal, rate, acceleration = (np.empty_like(points) for _ in range(3))
        for row, (p, v, a) in enumerate(zip(points, velocities, accelerations, strict=True)):
            scale = max(float(np.linalg.norm(v)), np.sqrt(float(np.linalg.norm(a)) * 1e-4), 1e-9)
            h = NORMAL_DIFFERENCE_STEP / scale
            minus, centre, plus = (
                np.asarray(self.normal_at(p + v * d + 0.5 * a * d * d), dtype=float)
                for d in (-h, 0.0, h)
            )
            normal[row] = centre
            rate[row] = (plus - minus) / (2.0 * h)
            acceleration[row] = (plus - 2.0 * centre + minus) / (h * h)
        shape = np.shape(position_world)
        return NormalRates(*(part.reshape(shape) for part in (normal, rate, acceleration)))

    def compiled_geometry(self) -> np.ndarray | None:
        """Parameters of this surface's compiled distance kernel, or None (none: a plugin).

        Only :class:`~afsmc_pin.geometry.plane.Plane` has one (``plane_signed_distance``);
        a plant composes it with a compiled law (:mod:`afsmc_pin.contacts.compiled_contact`).
        """
        return None

    def penetration(self, position_world: np.ndarray) -> float:
        """Depth of ``position_world`` inside the material [m] (negative in free space)."""
        return -self.signed_distance(position_world)


SURFACES: Registry[type[Surface]] = Registry("surface", Surface)


def radial_normal_rates(
    offset: np.ndarray, rate: np.ndarray, acceleration: np.ndarray, side: float
) -> NormalRates:
    """n̂ = σ û, û = u/|u|, and its time derivatives for an offset u(t) from a centre or axis.

    The normal of a sphere (u = p − c) and of a cylinder (u = the part of p − p_a across
    the axis), σ = ±1 the side of free space: with r = |u| and ṙ = û·u̇,
    dû/dt = (u̇ − û ṙ)/r and d²û/dt² = (ü − û (û·ü) − 2 (dû/dt) ṙ − û ((dû/dt)·u̇))/r.
    Arrays of shape (..., 3) [m, m/s, m/s²].
    """
    radius = np.linalg.norm(offset, axis=-1, keepdims=True)
    unit = offset / radius
    radial_rate = np.sum(unit * rate, axis=-1, keepdims=True)
    unit_rate = (rate - unit * radial_rate) / radius
    unit_acceleration = (
        acceleration
        - unit * np.sum(unit * acceleration, axis=-1, keepdims=True)
        - unit_rate * radial_rate
        - unit * np.sum(unit_rate * rate, axis=-1, keepdims=True)
    ) / radius - unit_rate * radial_rate / radius  # the −2 (dû/dt) ṙ / r of the docstring
    return NormalRates(side * unit, side * unit_rate, side * unit_acceleration)


def components(vector: np.ndarray) -> tuple[float, float, float]:
    """The three entries of a 3-vector as Python floats.

    The contact laws run at every plant stage on 3-vectors, where plain float arithmetic
    costs less than the per-call overhead of NumPy (about 0.3 µs an operation).
    """
    try:
        x, y, z = vector.tolist()
    except AttributeError:  # a list or tuple
        x, y, z = map(float, vector)
    return x, y, z


def nonzero_direction(vector: tuple[float, float, float], name: str) -> tuple[float, float, float]:
    """Config validator: reject a direction (a normal, an axis) of zero length."""
    if not float(np.linalg.norm(vector)) > 1e-12:
        values = [float(value) for value in vector]
        raise pydantic_core.PydanticCustomError("zero_length", f"{name} {values} has zero length")
    return vector


def unit_vector(vector: np.ndarray, key: str, name: str = "normal") -> np.ndarray:
    """Normalise ``vector``; raise ConfigError naming ``key`` and ``name`` if it has zero length."""
    from afsmc_pin.exceptions import ConfigError

    vector = np.asarray(vector, dtype=float)
    norm = float(np.linalg.norm(vector))
    if not np.isfinite(norm) or norm < 1e-12:
        raise ConfigError(key, f"{name} {vector.tolist()} has zero length")
    return vector / norm
