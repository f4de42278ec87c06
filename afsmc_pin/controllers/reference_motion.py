"""Reference joint motion q̇_r, q̈_r of the sliding-mode family (eqs. 14-20, ERRATA).

With s = q̇ − q̇_r (eq. 15, ERRATA 3), eq. (16) and Ḟ = K ẋ (K⁺K + K⁻ = I, eq. 8) give

    q̇_r = J⁺ (K⁺ Ḟ_r + K⁻ ẋ_r) + J⁻ q̇_{r,q},

where Ḟ_r, ẋ_r, q̇_{r,q} are the reference rates of eq. (17). Its time derivative is

    q̈_r = d(J⁺)/dt (K⁺ Ḟ_r + K⁻ ẋ_r) + J⁺ (K⁺ F̈_r + K⁻ ẍ_r) + d(J⁻)/dt q̇_{r,q} + J⁻ q̈_{r,q},

and the dynamics read M ṡ + C s = τ − Jᵀ F̄ − z with z = M q̈_r + C q̇_r + G (eqs. 19-20).
The reference accelerations use the error rates (never a measured q̈), and K̂ is taken
constant over a control period (exact for a plane, whose normal does not change).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from afsmc_pin.controllers.sliding_mode import SlidingVariable
from afsmc_pin.controllers.sliding_surface import SlidingSurface


class ReferenceMotion(NamedTuple):
    """Reference joint velocity and acceleration, and the projector rates they use.

    Shapes: n joints, m task coordinates.

    Attributes
    ----------
    qdot_r : q̇_r [rad/s], shape (n,).
    qddot_r : q̈_r = d/dt q̇_r [rad/s^2], shape (n,).
    J_plus_rate : d(J⁺)/dt [rad/(m·s)], shape (n, m).
    J_minus_rate : d(J⁻)/dt [1/s], shape (n, n).
    """

    qdot_r: np.ndarray
    qddot_r: np.ndarray
    J_plus_rate: np.ndarray
    J_minus_rate: np.ndarray


def pseudo_inverse_rate(Jdot: np.ndarray, J_plus: np.ndarray, J_minus: np.ndarray) -> np.ndarray:
    """Time derivative of J⁺ = Jᵀ(JJᵀ)⁻¹ for a full-row-rank J.

    d(J⁺)/dt = −J⁺ J̇ J⁺ + J⁻ J̇ᵀ (JJᵀ)⁻¹, with (JJᵀ)⁻¹ = J⁺ᵀ J⁺ (product rule on Jᵀ and
    (JJᵀ)⁻¹, d(A⁻¹) = −A⁻¹ Ȧ A⁻¹). Exact where J⁺ is undamped; inside the damping band of
    :func:`~afsmc_pin.controllers.decomposition.damped_pseudo_inverse` (σ_min(J) below its
    threshold) the rate of the damping factor is neglected.

    Parameters
    ----------
    Jdot : J̇ [m/(rad·s)], shape (m, n).
    J_plus : J⁺ [rad/m], shape (n, m).
    J_minus : J⁻ = I − J⁺J, shape (n, n).
    """
    return -J_plus @ Jdot @ J_plus + J_minus @ Jdot.T @ (J_plus.T @ J_plus)


def reference_motion(
    sliding: SlidingVariable,
    force_surface: SlidingSurface,
    position_surface: SlidingSurface,
    posture_surface: SlidingSurface,
) -> ReferenceMotion:
    """q̇_r and q̈_r at the instant of ``sliding``, before the integrals are advanced.

    Parameters
    ----------
    sliding : the sliding variable of this control step (errors, references, J, K̂).
    force_surface, position_surface, posture_surface : the controller's sliding surfaces
        (λ and the error integrals ∫F̃, ∫x̃, ∫q̃ of eq. 13).
    """
    dec = sliding.decomposition
    J, Jdot = sliding.state.J, sliding.state.Jdot
    # Eq. (17): η̇_r = η̇_d − 2λη̃ − λ²∫η̃ and its derivative η̈_r = η̈_d − 2λη̃̇ − λ²η̃.
    force_rate_r = force_surface.reference_rate(sliding.force_reference.rate, sliding.force_error)
    position_rate_r = position_surface.reference_rate(
        sliding.position_reference.rate, sliding.position_error
    )
    posture_rate_r = posture_surface.reference_rate(
        sliding.posture_reference.rate, sliding.posture_error
    )
    force_acceleration_r = force_surface.reference_acceleration(
        sliding.force_reference.acceleration, sliding.force_error, sliding.force_error_rate
    )
    position_acceleration_r = position_surface.reference_acceleration(
        sliding.position_reference.acceleration,
        sliding.position_error,
        sliding.position_error_rate,
    )
    posture_acceleration_r = posture_surface.reference_acceleration(
        sliding.posture_reference.acceleration,
        sliding.posture_error,
        sliding.posture_error_rate,
    )
    # Task-space reference velocity and acceleration: K⁺Ḟ_r + K⁻ẋ_r and K⁺F̈_r + K⁻ẍ_r.
    task_rate_r = dec.K_plus @ force_rate_r + dec.K_minus @ position_rate_r
    task_acceleration_r = dec.K_plus @ force_acceleration_r + dec.K_minus @ position_acceleration_r
    J_plus_rate = pseudo_inverse_rate(Jdot, dec.J_plus, dec.J_minus)
    J_minus_rate = -(J_plus_rate @ J + dec.J_plus @ Jdot)  # d/dt (I − J⁺J)
    qdot_r = dec.J_plus @ task_rate_r + dec.J_minus @ posture_rate_r
    qddot_r = (
        J_plus_rate @ task_rate_r
        + dec.J_plus @ task_acceleration_r
        + J_minus_rate @ posture_rate_r
        + dec.J_minus @ posture_acceleration_r
    )
    return ReferenceMotion(qdot_r, qddot_r, J_plus_rate, J_minus_rate)
