"""Linear spring environment, eq. (3): F̄ = K̄ (x − x_e) along the surface normal."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.contacts.compiled_law import CompiledLawContact, law_parameters
from afsmc_pin.contacts.contact_model import CONTACT_MODELS
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.validation import StrictModel

#: ``[KIND]`` of the linear spring law (:mod:`~afsmc_pin.contacts.compiled_law`)
LAW_KIND = 0


@kernel(inline=True)
def linear_spring_law(parameters: np.ndarray, penetration: float, penetration_rate: float) -> float:
    """Eq. (3) along the normal: F_n = k δ [N]; ``parameters`` (k [N/m],)."""
    return parameters[0] * penetration


@CONTACT_MODELS.register("linear_spring")
class LinearSpring(CompiledLawContact):
    """Frictionless spring along the outward normal n̂: F̄ = k δ (−n̂), δ the penetration.

    Parameters
    ----------
    surface : environment geometry; x_e of eq. (3) is the surface point.
    stiffness : k [N/m].
    unilateral : if True (default), the surface only pushes: F̄ = 0 for δ ≤ 0. If False the
        spring also pulls (the paper's eq. 3 taken literally, permanent contact).
    """

    class Params(StrictModel):
        """Linear spring parameters."""

        stiffness: float = pydantic.Field(gt=0, description="k [N/m]")
        unilateral: bool = pydantic.Field(True, description="push only, no pull")

    def __init__(self, surface: Surface, stiffness: float, unilateral: bool = True) -> None:
        super().__init__(surface)
        self.stiffness = float(stiffness)
        self.unilateral = bool(unilateral)

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> LinearSpring:
        """Build from validated parameters; ``context['surface']`` is the geometry."""
        return cls(context["surface"], params.stiffness, params.unilateral)

    def compiled_law(self) -> np.ndarray:
        """:func:`linear_spring_law` with (k,); F̄ = k δ (−n̂), clipped at δ ≤ 0 when unilateral."""
        return law_parameters(LAW_KIND, (self.stiffness,), self.unilateral)
