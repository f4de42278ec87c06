"""The built-in contact laws composed in one compiled kernel: normal law, no pull, friction.

:func:`contact_response` is the force of every built-in model (its Python
``contact_force`` calls it through :func:`evaluate`); :func:`plane_contact` adds a plane's
distance, so that the Pinocchio plant evaluates a whole contact in the kernel of its stage.
The parameters vector is laid out in :mod:`afsmc_pin.contacts.compiled_law`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.contacts.compiled_law import (
    FRICTION,
    FRICTION_PARAMS,
    KIND,
    LAW_PARAMS,
    PRESCRIBED,
    UNILATERAL,
    law_parameters,
)
from afsmc_pin.contacts.contact_model import ContactForce, ContactModel
from afsmc_pin.contacts.friction import add_friction
from afsmc_pin.contacts.hunt_crossley import LAW_KIND as HUNT_CROSSLEY
from afsmc_pin.contacts.hunt_crossley import hunt_crossley_law
from afsmc_pin.contacts.kelvin_voigt import LAW_KIND as KELVIN_VOIGT
from afsmc_pin.contacts.kelvin_voigt import kelvin_voigt_law
from afsmc_pin.contacts.linear_spring import linear_spring_law
from afsmc_pin.geometry.plane import plane_signed_distance
from afsmc_pin.geometry.surface import Surface

#: entries of a plane's geometry (p, n̂) ahead of the law in a plane contact's parameters
PLANE_SIZE = 6


@kernel(inline=True)
def normal_force(law: np.ndarray, penetration: float, penetration_rate: float) -> float:
    """The unclipped normal force F_n(δ, δ̇) [N] of the law ``law[KIND]``.

    The one place that names every compiled law (a new law adds its import and branch here; see
    ``docs/developer/adding_a_contact_law.md`` for why the dispatch is closed).
    """
    kind = law[KIND]
    parameters = law[LAW_PARAMS:]
    if kind == KELVIN_VOIGT:
        return kelvin_voigt_law(parameters, penetration, penetration_rate)
    if kind == HUNT_CROSSLEY:
        return hunt_crossley_law(parameters, penetration, penetration_rate)
    if kind == PRESCRIBED:
        return parameters[0]
    return linear_spring_law(parameters, penetration, penetration_rate)


@kernel(inline=True)
def contact_response(
    law: np.ndarray,
    penetration: float,
    normal: np.ndarray,
    velocity: np.ndarray,
    force: np.ndarray,
) -> bool:
    """F̄ [N] of a built-in law at penetration δ, outward normal n̂ and contact velocity v.

    Unilateral: F̄ = 0 for δ ≤ 0, else F̄ = max(F_n(δ, δ̇), 0) (−n̂) with δ̇ = −n̂ · v, in
    contact while F̄ ≠ 0. Bilateral: F̄ = F_n (−n̂), always in contact. Friction (if on) is
    then added by :func:`~afsmc_pin.contacts.friction.add_friction`.

    Parameters
    ----------
    law : the parameters vector (:mod:`afsmc_pin.contacts.compiled_law`).
    penetration : δ [m].
    normal : n̂, shape (3,).
    velocity : v [m/s], world frame, shape (3,).
    force : F̄ [N], written in place, shape (3,).

    Returns
    -------
    Whether the environment exerts a force (``ContactForce.in_contact``).
    """
    unilateral = law[UNILATERAL] != 0.0
    if unilateral and penetration <= 0.0:
        for i in range(3):
            force[i] = 0.0
        return False
    rate = -(normal[0] * velocity[0] + normal[1] * velocity[1] + normal[2] * velocity[2])
    magnitude = normal_force(law, penetration, rate)
    in_contact = True
    if unilateral:
        magnitude = max(magnitude, 0.0)
        in_contact = magnitude > 0.0
    for i in range(3):
        force[i] = -magnitude * normal[i]
    if in_contact and law[FRICTION] != 0.0:
        add_friction(law[FRICTION_PARAMS:LAW_PARAMS], normal, velocity, force)
    return in_contact


@kernel(inline=True)
def plane_contact(
    parameters: np.ndarray,
    position: np.ndarray,
    velocity: np.ndarray,
    force: np.ndarray,
    status: np.ndarray,
) -> None:
    """:func:`contact_response` on a plane, δ = −(x − p) · n̂.

    Parameters
    ----------
    parameters : the plane's (p, n̂) then the law (:func:`plane_contact_parameters`).
    position, velocity : x [m], ẋ [m/s] of the contact point, world frame, shape (3,).
    force : F̄ [N], written in place, shape (3,).
    status : (δ [m], in contact 1/0), written in place, shape (≥ 2,).
    """
    penetration = -plane_signed_distance(parameters, position)
    in_contact = contact_response(
        parameters[PLANE_SIZE:], penetration, parameters[3:PLANE_SIZE], velocity, force
    )
    status[0] = penetration
    status[1] = 1.0 if in_contact else 0.0


def plane_contact_parameters(model: ContactModel) -> np.ndarray | None:
    """The parameters of :func:`plane_contact` for ``model``, or None.

    None unless the model has a compiled law and its surface is a plane (another surface, a
    withdrawn plane or a user plugin run through ``model.contact_force``).
    """
    law = model.compiled_law()
    geometry = model.surface.compiled_geometry()
    if law is None or geometry is None:
        return None
    return np.concatenate((geometry, law))


def evaluate(
    law: np.ndarray | None,
    surface: Surface,
    position_world: np.ndarray,
    velocity_world: np.ndarray,
    normal_force: Callable[[float, float], float] | None = None,
) -> ContactForce:
    """:func:`contact_response` at a point of any surface: a built-in model's ``contact_force``.

    With ``law`` None, the unilateral law of a plugin's Python ``normal_force(δ, δ̇)``
    (a ``UnilateralContact`` subclass without a compiled law), clipped by the same kernel.
    """
    position = np.asarray(position_world, dtype=float)
    velocity = np.asarray(velocity_world, dtype=float)
    penetration = surface.penetration(position)
    normal = np.asarray(surface.normal_at(position), dtype=float)
    if law is None:
        if normal_force is None:
            raise TypeError("evaluate needs a compiled law or a normal_force")
        value = 0.0
        if penetration > 0.0:
            nx, ny, nz = normal.tolist()
            vx, vy, vz = velocity.tolist()
            value = float(normal_force(penetration, -(nx * vx + ny * vy + nz * vz)))
        law = law_parameters(PRESCRIBED, (value,))
    force = np.empty(3)
    in_contact = contact_response(law, penetration, normal, velocity, force)
    return ContactForce(force, penetration, bool(in_contact))
