"""Kelvin-Voigt environment: a spring and a damper in parallel along the normal, no pull."""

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

#: ``[KIND]`` of the Kelvin-Voigt law (:mod:`~afsmc_pin.contacts.compiled_law`)
LAW_KIND = 1


@kernel(inline=True)
def kelvin_voigt_law(parameters: np.ndarray, penetration: float, penetration_rate: float) -> float:
    """F_n = k δ + c δ̇ [N]; ``parameters`` (k [N/m], c [N·s/m])."""
    return parameters[0] * penetration + parameters[1] * penetration_rate


@CONTACT_MODELS.register("kelvin_voigt")
class KelvinVoigt(UnilateralContact):
    """F_n = k δ + c δ̇ for δ > 0, clipped at 0 (the surface never pulls).

    The damper makes the force jump by c δ̇ at impact and clips to zero when the tool
    withdraws faster than k δ / c; energy is dissipated at the rate c δ̇² while F_n > 0.

    Parameters
    ----------
    surface : environment geometry.
    stiffness : k [N/m].
    damping : c [N·s/m].
    """

    class Params(StrictModel):
        """Kelvin-Voigt parameters."""

        stiffness: float = pydantic.Field(gt=0, description="k [N/m]")
        damping: float = pydantic.Field(ge=0, description="c [N·s/m]")

    def __init__(self, surface: Surface, stiffness: float, damping: float) -> None:
        super().__init__(surface)
        self.stiffness = float(stiffness)
        self.damping = float(damping)

    @classmethod
    def from_params(cls, params: Params, **context: Any) -> KelvinVoigt:
        """Build from validated parameters; ``context['surface']`` is the geometry."""
        return cls(context["surface"], params.stiffness, params.damping)

    def compiled_law(self) -> np.ndarray:
        """:func:`kelvin_voigt_law` with (k, c), unilateral."""
        return law_parameters(LAW_KIND, (self.stiffness, self.damping))

    def normal_force(self, penetration: float, penetration_rate: float) -> float:
        """F_n = k δ + c δ̇ [N] (:func:`kelvin_voigt_law`)."""
        parameters = np.array((self.stiffness, self.damping))
        return kelvin_voigt_law(parameters, penetration, penetration_rate)
