"""Model-based sliding-mode control of eq. (25): SMC1 (sign) and SMC2 (boundary layer).

φ and its kernels: :mod:`~afsmc_pin.controllers.sliding_mode.switching`.
"""

from __future__ import annotations

from typing import Any, Literal

import pydantic

from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.gains.gain import Gain, gain_vector
from afsmc_pin.controllers.gains.model_gains import largest_force, start_model, switching_gain
from afsmc_pin.controllers.sliding_mode.ideal import SWITCHING, WIDTH, IdealParams, IdealSMC
from afsmc_pin.controllers.sliding_mode.law_coordinates import coordinate_matrix
from afsmc_pin.controllers.sliding_mode.switching import SWITCHING_FUNCTIONS, SWITCHING_KINDS

#: Default width w of the boundary layer of SMC2 [rad/s].
DEFAULT_BOUNDARY_LAYER = 0.05


class SMCParams(IdealParams):
    """Parameters of SMC (eq. 25); the paper gives no values (ERRATA), these are ours.

    ``K_D`` [N·m·s/rad]: as for the ideal law. ``K_p`` [N·m]: the switching gain; eq. (27)
    needs K_pj ≥ |Δz_j| (on the paper's arm with masses ×0.9 the gravity error alone is
    |ΔG| ≤ 11.4 N·m; the paper configs give 20). Left out, with ``sign``: the model error it
    must reject, 10 % of the model's torque at the task plus the joint friction the law does
    not compensate, scaled down if its chatter (σ_j moves K_pj Δt/m_j per period) would
    ripple the force on the estimated contact by more than a fifth of the task's default
    tolerance (:func:`~afsmc_pin.controllers.gains.model_gains.switching_gain`); with a
    boundary layer, K_p = ½ K_D w: inside the layer the switching term then adds at most
    half of K_D to the loop gain, which keeps the sampled loop inside its bound.
    ``switching``: φ = ``sign``
    (SMC1, the default here), ``tanh`` (φ = tanh(s/w), the sigmoid of SMC2; the logistic
    2/(1 + e^(−s/w)) − 1 equals tanh(s/2w)) or ``saturation`` (φ = sat(s/w), the classical
    boundary layer). ``boundary_layer`` w [rad/s] applies to ``tanh`` and ``saturation``
    only (default 0.05 there); with ``sign`` it must be left out (null).
    """

    K_p: Gain | None = pydantic.Field(None, description="switching gain [N·m]")
    switching: Literal["sign", "tanh", "saturation"] = "sign"
    boundary_layer: float | None = pydantic.Field(None, gt=0, description="width w [rad/s]")

    @pydantic.model_validator(mode="before")
    @classmethod
    def _default_width(cls, data: Any) -> Any:
        """A smooth φ without a width gets :data:`DEFAULT_BOUNDARY_LAYER`."""
        if not isinstance(data, dict):
            return data
        switching = data.get("switching", cls.model_fields["switching"].default)
        if switching != "sign" and data.get("boundary_layer") is None:
            return {**data, "boundary_layer": DEFAULT_BOUNDARY_LAYER}
        return data

    @pydantic.model_validator(mode="after")
    def _width_needs_a_layer(self) -> SMCParams:
        if self.switching == "sign" and self.boundary_layer is not None:
            raise ValueError(
                "boundary_layer applies to switching 'tanh' or 'saturation', not 'sign'"
            )
        return self

    @property
    def width(self) -> float:
        """W [rad/s] (1.0 for ``sign``, where it does not enter φ)."""
        return 1.0 if self.boundary_layer is None else self.boundary_layer


@CONTROLLERS.register("smc1")
class SMC(IdealSMC):
    """Eq. (25): τ = τ_e + ẑ − K_D s − K_p φ(s), the ideal law plus a switching term.

    Registered as ``smc1`` with φ = sign (the paper's SMC1, which chatters) and, through
    :class:`SMC2`, as ``smc2`` with a tanh boundary layer. The step is the ideal law's
    kernel (:func:`~afsmc_pin.controllers.sliding_mode.ideal.ideal_step`), which subtracts the
    switching
    term when the law's settings name a switching function. ẑ comes from the controller's
    estimated model (see :class:`~afsmc_pin.controllers.sliding_mode.ideal.IdealSMC`).

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : K_D, K_p, switching function and boundary-layer width, λ.
    """

    Params = SMCParams

    params: SMCParams

    def __init__(self, context: ControllerContext, params: SMCParams) -> None:
        super().__init__(context, params)
        self.K_p[:] = gain_vector(self.params.K_p, self.robot.nq, "controller.K_p")
        self.switching = SWITCHING_FUNCTIONS[self.params.switching]
        self.law.settings[SWITCHING] = SWITCHING_KINDS[self.params.switching]
        self.law.settings[WIDTH] = self.params.width

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """K_p left out: sized to the model error (sign), or ½ K_D w (:class:`SMCParams`)."""
        params = super().with_model_gains(params, context)
        if params.K_p is not None:
            return params
        if params.switching == "sign":
            friction = context.robot.joint_friction
            gain = switching_gain(
                start_model(context),
                coordinate_matrix(params.coordinates, context),
                largest_force(context),
                None if params.friction_compensation else friction.static,
            ).gain
        else:
            K_D = gain_vector(params.K_D, context.robot.nq, "controller.K_D")
            gain = 0.5 * K_D * params.width
        return params.model_copy(update={"K_p": tuple(float(g) for g in gain)})


class SMC2Params(SMCParams):
    """SMC2: as :class:`SMCParams` with ``switching`` ``tanh`` (default) or ``saturation``."""

    switching: Literal["tanh", "saturation"] = "tanh"


@CONTROLLERS.register("smc2")
class SMC2(SMC):
    """The paper's SMC2: eq. (25) with a sigmoid-type boundary layer instead of sign(s).

    Same law as :class:`SMC`; only the default (and allowed) switching functions differ.
    """

    Params = SMC2Params
