"""Tangential friction on any contact model: regularised Coulomb plus viscous.

One implementation serves every contact model: :class:`FrictionalContact` wraps a model,
takes the normal part of its force and adds the tangential part. In a config it is the
``friction`` sub-section of ``environment.contact``::

    contact: {type: kelvin_voigt, stiffness: 1.0e4, damping: 20.0,
              friction: {coulomb: 0.3, viscous: 2.0, regularization_velocity: 1.0e-3}}
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.contacts.compiled_law import FRICTION, FRICTION_PARAMS
from afsmc_pin.contacts.contact_model import CONTACT_MODELS, ContactForce, ContactModel
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.registry import build_plugin
from afsmc_pin.validation import StrictModel, validate


@kernel(inline=True)
def tangential_friction(
    parameters: np.ndarray, normal: np.ndarray, normal_force: float, velocity: np.ndarray
) -> tuple[float, float, float]:
    """F̄_t [N] of n̂, F_n [N] and the contact velocity [m/s] (see :class:`FrictionalContact`).

    Parameters
    ----------
    parameters : μ [-], b [N·s/m], v_s [m/s], shape (3,).
    normal : outward unit normal n̂, shape (3,).
    normal_force : F_n [N], > 0.
    velocity : contact point velocity, world frame [m/s], shape (3,).
    """
    nx, ny, nz = normal[0], normal[1], normal[2]
    vx, vy, vz = velocity[0], velocity[1], velocity[2]
    along = nx * vx + ny * vy + nz * vz
    tx, ty, tz = vx - along * nx, vy - along * ny, vz - along * nz  # v_t
    speed = math.sqrt(tx * tx + ty * ty + tz * tz)
    coulomb, viscous, v_s = parameters[0], parameters[1], parameters[2]
    # μ F_n tanh(|v_t|/v_s)/|v_t|, continued by its limit μ F_n / v_s at |v_t| → 0.
    ratio = math.tanh(speed / v_s) / speed if speed > 1e-12 * v_s else 1.0 / v_s
    gain = coulomb * normal_force * ratio + viscous
    return gain * tx, gain * ty, gain * tz


@kernel(inline=True)
def add_friction(
    parameters: np.ndarray, normal: np.ndarray, velocity: np.ndarray, force: np.ndarray
) -> None:
    """F̄ += F̄_t while the normal force F_n = −n̂ · F̄ > 0, in place (:func:`tangential_friction`)."""
    normal_force = -(normal[0] * force[0] + normal[1] * force[1] + normal[2] * force[2])
    if normal_force <= 0.0:
        return
    tx, ty, tz = tangential_friction(parameters, normal, normal_force, velocity)
    force[0] += tx
    force[1] += ty
    force[2] += tz


class FrictionParams(StrictModel):
    """Tangential friction: Coulomb coefficient μ, viscous coefficient b, regularisation v_s."""

    coulomb: float = pydantic.Field(0.0, ge=0, description="μ [-]")
    viscous: float = pydantic.Field(0.0, ge=0, description="b [N·s/m]")
    regularization_velocity: float = pydantic.Field(
        1e-3, gt=0, description="v_s of tanh(|v_t|/v_s) [m/s]"
    )


class FrictionalContact(ContactModel):
    """A contact model plus tangential friction on the force it exerts.

    With F_n = −n̂ · F̄_inner ≥ 0 the normal force of the wrapped model and v_t = v − (n̂·v) n̂
    the tangential velocity of the contact point, the end effector drags the environment with

        F̄_t = μ F_n tanh(|v_t| / v_s) v_t/|v_t| + b v_t        (only while F_n > 0),

    so the robot feels −F̄_t, which opposes sliding: the friction power −F̄_t · v ≤ 0 always
    dissipates. tanh is the smooth regularisation of sign(v_t) (no stick-slip switching);
    below v_s the Coulomb part acts like a viscous damper of slope μ F_n / v_s.

    Attributes of the wrapped model (``stiffness``, ...) are readable on the wrapper.

    Parameters
    ----------
    contact : the wrapped (normal) contact model.
    friction : μ, b, v_s.
    """

    Params = FrictionParams

    def __init__(self, contact: ContactModel, friction: FrictionParams) -> None:
        super().__init__(contact.surface)
        self.contact = contact
        self.friction = friction
        # Not registered itself: it reports the wrapped model's name (in messages, the log).
        self.registered_name = contact.registered_name  # type: ignore[misc]

    @classmethod
    def from_params(cls, params: FrictionParams, **context: Any) -> FrictionalContact:
        """Wrap ``context['contact']`` with the validated friction parameters."""
        return cls(context["contact"], params)

    def __getattr__(self, name: str) -> Any:
        """Read attributes the wrapper lacks (``stiffness``, ``damping``...) on the model."""
        if name == "contact":  # not yet set: avoid recursion during construction
            raise AttributeError(name)
        return getattr(self.contact, name)

    def _friction_values(self) -> np.ndarray:
        """(μ, b, v_s), the parameters of :func:`tangential_friction`."""
        friction = self.friction
        return np.array((friction.coulomb, friction.viscous, friction.regularization_velocity))

    def tangential_force(
        self, normal: np.ndarray, normal_force: float, velocity_world: np.ndarray
    ) -> np.ndarray:
        """F̄_t [N], shape (3,), for outward normal n̂, F_n [N] and contact velocity [m/s]."""
        return np.array(
            tangential_friction(
                self._friction_values(),
                np.asarray(normal, dtype=float),
                float(normal_force),
                np.asarray(velocity_world, dtype=float),
            )
        )

    def compiled_law(self) -> np.ndarray | None:
        """The wrapped model's compiled law with friction on, or None if it has none."""
        parameters = self.contact.compiled_law()
        if parameters is None:
            return None
        parameters = parameters.copy()
        parameters[FRICTION] = 1.0
        parameters[FRICTION_PARAMS : FRICTION_PARAMS + 3] = self._friction_values()
        return parameters

    def contact_force(self, position_world: np.ndarray, velocity_world: np.ndarray) -> ContactForce:
        """Add F̄_t to the wrapped model's force (:func:`add_friction`); δ and the flag unchanged."""
        inner = self.contact.contact_force(position_world, velocity_world)
        if not inner.in_contact:
            return inner
        force = np.array(inner.force_on_environment, dtype=float)
        normal = np.asarray(self.surface.normal_at(position_world), dtype=float)
        add_friction(
            self._friction_values(), normal, np.asarray(velocity_world, dtype=float), force
        )
        return ContactForce(force, inner.penetration, inner.in_contact)


def build_contact_model(section: Any, key: str, surface: Surface) -> ContactModel:
    """Build the contact model of a config section; a ``friction`` sub-section wraps it.

    Parameters
    ----------
    section : ``{type: name, **params, friction: {...}}``.
    key : dotted config path of the section (``environment.contact``).
    surface : the environment geometry.
    """
    if not isinstance(section, Mapping):
        raise ConfigError(key, f"expected a mapping with a 'type' key, got {section!r}")
    params = dict(section)
    friction = params.pop("friction", None)
    contact: ContactModel = build_plugin(CONTACT_MODELS, params, key, surface=surface)
    if friction is None:
        return contact
    return FrictionalContact(contact, validate(FrictionParams, friction, f"{key}.friction"))
