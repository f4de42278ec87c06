"""Base of the built-in contact models: a force law that numba compiles, written once.

A built-in model describes itself by a parameters vector (:meth:`CompiledLawContact.compiled_law`,
the layout below); :func:`afsmc_pin.contacts.compiled_contact.contact_response` evaluates
it. That one kernel is both the model's Python :meth:`~CompiledLawContact.contact_force` and,
inlined, the Pinocchio plant's per-stage kernel, so a law exists once. A user plugin
(``package.module:Class``) implements :meth:`ContactModel.contact_force` in Python instead;
its :meth:`~ContactModel.compiled_law` is None and the plant calls it.

Layout of the parameters vector (float64):

=====================  ==========================================================
``[KIND]``             the normal law: the ``LAW_KIND`` its module declares
``[UNILATERAL]``       1: F̄ = 0 for δ ≤ 0 and F_n clipped at 0 (never pulls); 0: bilateral
``[FRICTION]``         1: tangential friction on (``FrictionalContact``)
``[FRICTION_PARAMS]``  μ [-], b [N·s/m], v_s [m/s] (3 entries)
``[LAW_PARAMS]``       the normal law's own parameters (3 entries, see each law)
=====================  ==========================================================
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Sequence

import numpy as np

from afsmc_pin.contacts.contact_model import ContactForce, ContactModel

KIND, UNILATERAL, FRICTION, FRICTION_PARAMS, LAW_PARAMS = 0, 1, 2, 3, 6
#: entries of the parameters vector
SIZE = 9

#: ``[KIND]`` of a normal force given as ``[LAW_PARAMS]`` (a plugin's ``normal_force``,
#: evaluated in Python). Each built-in law's module declares its ``LAW_KIND`` (a distinct
#: small integer); :func:`afsmc_pin.contacts.compiled_contact.normal_force` dispatches on it.
PRESCRIBED = 3


def law_parameters(kind: int, values: Sequence[float], unilateral: bool = True) -> np.ndarray:
    """The parameters vector of normal law ``kind`` with its ``values``, no friction."""
    parameters = np.zeros(SIZE)
    parameters[KIND] = kind
    parameters[UNILATERAL] = 1.0 if unilateral else 0.0
    parameters[LAW_PARAMS : LAW_PARAMS + len(values)] = values
    return parameters


class CompiledLawContact(ContactModel):
    """A contact model whose force law is a compiled kernel (see the module docstring)."""

    @abstractmethod
    def compiled_law(self) -> np.ndarray | None:
        """The parameters vector of this model's law, shape (SIZE,), read from its attributes."""

    def contact_force(self, position_world: np.ndarray, velocity_world: np.ndarray) -> ContactForce:
        """F̄ of the compiled law at a contact point on any surface (δ and n̂ from the surface)."""
        # compiled_contact imports the law modules, which import this one: import on use.
        from afsmc_pin.contacts.compiled_contact import evaluate

        return evaluate(self.compiled_law(), self.surface, position_world, velocity_world)
