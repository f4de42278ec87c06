"""Surface geometry: where the environment is, its outward normal, how to draw it."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np
import pydantic_core

from afsmc_pin.registry import Plugin, Registry


class Surface(Plugin):
    """Boundary of the environment's material.

    The outward normal points from the material into free space (a table's normal is up).
    """

    @abstractmethod
    def signed_distance(self, position_world: np.ndarray) -> float:
        """Distance from the surface [m]: > 0 in free space, < 0 inside the material."""

    #: whether :meth:`normal_at` is the same everywhere (a plane)
    constant_normal = False

    @abstractmethod
    def normal_at(self, position_world: np.ndarray) -> np.ndarray:
        """Outward unit normal at the surface point closest to ``position_world``, shape (3,)."""

    def compiled_geometry(self) -> np.ndarray | None:
        """Parameters of this surface's compiled distance kernel, or None (none: a plugin).

        Only :class:`~afsmc_pin.contacts.plane.Plane` has one (``plane_signed_distance``);
        a plant composes it with a compiled law (:mod:`afsmc_pin.contacts.compiled_contact`).
        """
        return None

    def penetration(self, position_world: np.ndarray) -> float:
        """Depth of ``position_world`` inside the material [m] (negative in free space)."""
        return -self.signed_distance(position_world)


SURFACES: Registry[type[Surface]] = Registry("surface", Surface)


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
