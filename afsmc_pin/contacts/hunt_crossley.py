"""Hunt-Crossley environment: nonlinear stiffness and damping that vanish at zero penetration."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.compiled import kernel
from afsmc_pin.contacts.compiled_law import law_parameters
from afsmc_pin.contacts.contact_model import CONTACT_MODELS
from afsmc_pin.contacts.unilateral_contact import UnilateralContact
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.validation import StrictModel

#: ``[KIND]`` of the Hunt-Crossley law (:mod:`~afsmc_pin.contacts.compiled_law`)
LAW_KIND = 2


@kernel(inline=True)
def hunt_crossley_law(parameters: np.ndarray, penetration: float, penetration_rate: float) -> float:
    """F_n = δⁿ (k + λ δ̇) [N]; ``parameters`` (k [N/mⁿ], λ [N·s/mⁿ⁺¹], n [-])."""
    return penetration ** parameters[2] * (parameters[0] + parameters[1] * penetration_rate)


@CONTACT_MODELS.register("hunt_crossley")
class HuntCrossley(UnilateralContact):
    """F_n = k δⁿ + λ δⁿ δ̇ for δ > 0, clipped at 0 (the surface never pulls).

    Unlike Kelvin-Voigt the force is continuous at impact (zero at δ = 0 whatever δ̇);
    λ = 3 k (1 − e)/(2 v_impact) gives a coefficient of restitution e (Hunt & Crossley 1975).
    ``exponent`` = 1.5 is Hertz contact of a sphere on a plane. The stiffness k is not a
    linear stiffness when n ≠ 1: the controller's k̂ must be given as ``estimates.stiffness``
    (the local slope n k δⁿ⁻¹ at the working force is a good choice).

    Parameters
    ----------
    surface : environment geometry.
    stiffness : k [N/mⁿ].
    damping : λ [N·s/mⁿ⁺¹].
    exponent : n [-], ≥ 1.
    """

    class Params(StrictModel):
        """Hunt-Crossley parameters."""

        stiffness: float = pydantic.Field(gt=0, description="k [N/m^n]")
        damping: float = pydantic.Field(ge=0, description="λ [N·s/m^(n+1)]")
        exponent: float = pydantic.Field(1.5, ge=1, description="n [-]")

    def __init__(
        self, surface: Surface, stiffness: float, damping: float, exponent: float = 1.5
    ) -> None:
        super().__init__(surface)
        #: k [N/mⁿ]; deliberately not called ``stiffness``: it is not a linear k [N/m]
        self.stiffness_coefficient = float(stiffness)
        self.damping = float(damping)
        self.exponent = float(exponent)

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> HuntCrossley:
        """Build from validated parameters; ``context['surface']`` is the geometry."""
        return cls(context["surface"], params.stiffness, params.damping, params.exponent)

    def _law_values(self) -> tuple[float, float, float]:
        return self.stiffness_coefficient, self.damping, self.exponent

    def compiled_law(self) -> np.ndarray:
        """:func:`hunt_crossley_law` with (k, λ, n), unilateral."""
        return law_parameters(LAW_KIND, self._law_values())

    def normal_force(self, penetration: float, penetration_rate: float) -> float:
        """F_n = δⁿ (k + λ δ̇) [N] (:func:`hunt_crossley_law`)."""
        return hunt_crossley_law(np.array(self._law_values()), penetration, penetration_rate)

    def local_stiffness(self, force: float) -> float:
        """Slope dF_n/dδ = n k δⁿ⁻¹ at rest with normal force ``force`` [N], in [N/m]."""
        penetration = (max(force, 0.0) / self.stiffness_coefficient) ** (1.0 / self.exponent)
        return self.exponent * self.stiffness_coefficient * penetration ** (self.exponent - 1.0)
