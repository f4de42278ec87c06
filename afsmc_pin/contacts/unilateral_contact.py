"""Base of the contact models with a normal force law F_n(δ, δ̇) that never pulls."""

from __future__ import annotations

from abc import abstractmethod

from afsmc_pin.contacts.compiled_law import CompiledLawContact


class UnilateralContact(CompiledLawContact):
    """A normal force law of the penetration δ and its rate δ̇, clipped so it never pulls.

    F̄ = max(F_n(δ, δ̇), 0) (−n̂) for δ > 0 and F̄ = 0 for δ ≤ 0, with n̂ the outward normal
    at the contact point and δ̇ = −n̂ · v. A subclass supplies the law as a compiled kernel
    (:meth:`compiled_law`, with ``[UNILATERAL]`` = 1) and :meth:`normal_force` calling it;
    the clipping is :func:`~afsmc_pin.contacts.compiled_contact.contact_response`'s. The
    environment is "in contact" while it pushes (F̄ ≠ 0): a surface that retracts faster
    than the contact point follows loses contact even at δ > 0.
    """

    @abstractmethod
    def normal_force(self, penetration: float, penetration_rate: float) -> float:
        """Unclipped normal force law F_n(δ, δ̇) [N] for δ > 0 [m] and δ̇ [m/s]."""
