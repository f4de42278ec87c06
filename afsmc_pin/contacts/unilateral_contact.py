"""Base of the contact models with a normal force law F_n(δ, δ̇) that never pulls."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from afsmc_pin.contacts.contact_model import ContactForce, ContactModel
from afsmc_pin.contacts.surface import components


class UnilateralContact(ContactModel):
    """A normal force law of the penetration δ and its rate δ̇, clipped so it never pulls.

    F̄ = max(F_n(δ, δ̇), 0) (−n̂) for δ > 0 and F̄ = 0 for δ ≤ 0, with n̂ the outward normal
    at the contact point and δ̇ = −n̂ · v. A subclass supplies only the law :meth:`normal_force`.
    The environment is "in contact" while it pushes (F̄ ≠ 0): a surface that retracts faster
    than the contact point follows loses contact even at δ > 0.
    """

    @abstractmethod
    def normal_force(self, penetration: float, penetration_rate: float) -> float:
        """Unclipped normal force law F_n(δ, δ̇) [N] for δ > 0 [m] and δ̇ [m/s]."""

    def contact_force(self, position_world: np.ndarray, velocity_world: np.ndarray) -> ContactForce:
        """F̄ = max(F_n(δ, δ̇), 0) (−n̂) inside the material, zero outside."""
        penetration = self.surface.penetration(position_world)
        if penetration <= 0.0:
            return ContactForce(np.zeros(3), penetration, False)
        normal = self.surface.normal_at(position_world)
        nx, ny, nz = components(normal)
        vx, vy, vz = components(velocity_world)
        penetration_rate = -(nx * vx + ny * vy + nz * vz)
        magnitude = max(self.normal_force(penetration, penetration_rate), 0.0)
        force = np.array((-magnitude * nx, -magnitude * ny, -magnitude * nz))
        return ContactForce(force, penetration, magnitude > 0.0)
