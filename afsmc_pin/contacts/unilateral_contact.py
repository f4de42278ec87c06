"""Base of the contact models with a normal force law F_n(δ, δ̇) that never pulls."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from afsmc_pin.contacts.compiled_law import CompiledLawContact
from afsmc_pin.contacts.contact_model import ContactForce


class UnilateralContact(CompiledLawContact):
    """A normal force law of the penetration δ and its rate δ̇, clipped so it never pulls.

    F̄ = max(F_n(δ, δ̇), 0) (−n̂) for δ > 0 and F̄ = 0 for δ ≤ 0, with n̂ the outward normal
    at the contact point and δ̇ = −n̂ · v. A subclass supplies the law :meth:`normal_force`;
    a built-in one also as a compiled kernel (:meth:`compiled_law`, which ``normal_force``
    calls), a plugin's runs in Python. The clipping is
    :func:`~afsmc_pin.contacts.compiled_contact.contact_response`'s either way. The
    environment is "in contact" while it pushes (F̄ ≠ 0): a surface that retracts faster
    than the contact point follows loses contact even at δ > 0.
    """

    @abstractmethod
    def normal_force(self, penetration: float, penetration_rate: float) -> float:
        """Unclipped normal force law F_n(δ, δ̇) [N] for δ > 0 [m] and δ̇ [m/s]."""

    def compiled_law(self) -> np.ndarray | None:
        """None: a subclass that gives only :meth:`normal_force` (a plugin) runs it in Python."""
        return None

    def contact_force(self, position_world: np.ndarray, velocity_world: np.ndarray) -> ContactForce:
        """F̄ = max(F_n(δ, δ̇), 0) (−n̂) inside the material, zero outside."""
        from afsmc_pin.contacts.compiled_contact import evaluate  # imports this module

        return evaluate(
            self.compiled_law(), self.surface, position_world, velocity_world, self.normal_force
        )
