"""The ideal (computed-torque) sliding-mode law of eq. (22), the base of SMC1/SMC2 (eq. 25)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pydantic

from afsmc_pin.controllers.controller import CONTROLLERS, ControllerContext
from afsmc_pin.controllers.gains import Gain, gain_vector
from afsmc_pin.controllers.model_gains import sliding_mode_rates, start_model
from afsmc_pin.controllers.reference_motion import ReferenceMotion, reference_motion
from afsmc_pin.controllers.sliding_mode import (
    SlidingModeController,
    SlidingModeParams,
    SlidingVariable,
)


class IdealParams(SlidingModeParams):
    """Parameters of the ideal law of eq. (22).

    ``K_D`` [N·m·s/rad], one value for every joint or one per joint (the paper gives no
    value, ERRATA). With the exact model M ṡ + C s = −K_D s, and the sampled loop needs
    μ_max(K_D, M) Δt < 2. Left out, K_D_j = κ m_j, the inner rate κ times the inertia joint j
    feels with the others free, inside a quarter of that bound
    (:func:`~afsmc_pin.controllers.model_gains.sliding_mode_rates`); the paper configs give
    K_D = 1000 (M's eigenvalues lie between 0.75 and 12 kg·m² on the paper's path, so s
    decays within 0.75 ms to 12 ms). λ (``lambda``) and the J⁺ damping are those of every
    sliding-mode controller.
    """

    K_D: Gain | None = pydantic.Field(None, description="[N·m·s/rad]")


@CONTROLLERS.register("ideal")
class IdealSMC(SlidingModeController):
    """Eq. (22): τ = τ_e + ẑ − K_D s, with ẑ = M̂ q̈_r + Ĉ q̇_r + Ĝ (ERRATA) and τ_e = Jᵀ F̄.

    M̂, Ĉ, Ĝ and J come from the controller's *estimated* model at the measured (q, q̇);
    F̄ is the measured force on the environment (the plant feels −Jᵀ F̄, eq. 1), mapped
    through the world-aligned linear Jacobian of the task frame. q̇_r and q̈_r are those of
    :func:`~afsmc_pin.controllers.reference_motion.reference_motion` (J̇, d(J⁺)/dt and
    d(J⁻)/dt included). With the exact model, eq. (24) gives dL/dt = −sᵀK_D s for
    L = ½ sᵀ M s: the law is "ideal" because it needs the model to be exact.

    Parameters
    ----------
    context : estimated models, references, period, sensing.
    params : K_D, λ and the J⁺ damping.
    """

    Params = IdealParams

    params: IdealParams

    def __init__(self, context: ControllerContext, params: IdealParams) -> None:
        super().__init__(context, params)
        self.K_D = gain_vector(self.params.K_D, self.robot.nq, "controller.K_D")
        self.motion: ReferenceMotion | None = None
        self.z_hat = np.zeros(self.robot.nq)
        self.tau_e = np.zeros(self.robot.nq)

    @classmethod
    def with_model_gains(cls, params: Any, context: ControllerContext) -> Any:
        """K_D left out: κ m_j from the estimated model at q0 (class docstring)."""
        params = super().with_model_gains(params, context)
        if params.K_D is not None:
            return params
        rates = sliding_mode_rates(start_model(context), params.bandwidth, params.lam)
        return params.model_copy(update={"K_D": tuple(float(g) for g in rates.joint_gain)})

    def control_law(self, sliding: SlidingVariable) -> np.ndarray:
        """Eq. (22): τ = τ_e + ẑ − K_D s."""
        return self.equivalent_torque(sliding) - self.K_D * sliding.s

    def equivalent_torque(self, sliding: SlidingVariable) -> np.ndarray:
        """−τ^eq = τ_e + ẑ of eq. (21) from the estimated model [N·m], shape (n,)."""
        state = sliding.state
        motion = reference_motion(
            sliding, self.force_surface, self.position_surface, self.posture_surface
        )
        # Eq. (20), ERRATA: z = M q̈_r + C q̇_r + G.
        self.z_hat = state.M @ motion.qddot_r + state.C @ motion.qdot_r + state.G
        # Eq. (20): τ_e = Jᵀ F̄, the measured force through the linear Jacobian.
        self.tau_e = state.jacobian_world_aligned[:3].T @ sliding.wrench_world
        self.motion = motion
        return self.tau_e + self.z_hat

    def adapt(self, sliding: SlidingVariable) -> None:
        """Nothing adapts in a model-based law: only the surfaces' integrals advance."""

    def reset(self) -> None:
        """Zero the integrals and forget the last reference motion."""
        super().reset()
        self.motion = None

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Sliding variables plus q̇_r, q̈_r, ẑ and τ_e of the last step."""
        signals = super().diagnostics()
        if self.motion is not None:
            signals.update(
                qdot_r=self.motion.qdot_r,
                qddot_r=self.motion.qddot_r,
                z_hat=self.z_hat,
                tau_e=self.tau_e,
            )
        return signals
