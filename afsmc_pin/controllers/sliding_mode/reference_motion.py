"""Reference joint motion q̇_r, q̈_r of the sliding-mode family (eqs. 14-20, ERRATA).

With s = q̇ − q̇_r (eq. 15, ERRATA 3), eq. (16) and Ḟ = K ẋ (K⁺K + K⁻ = I, eq. 8) give

    q̇_r = J⁺ (K⁺ Ḟ_r + K⁻ ẋ_r) + J⁻ q̇_{r,q},

where Ḟ_r, ẋ_r, q̇_{r,q} are the reference rates of eq. (17), η̇_r = η̇_d − 2λη̃ − λ² I_η.
Its time derivative is

    q̈_r = d(J⁺)/dt (K⁺ Ḟ_r + K⁻ ẋ_r) + J⁺ (K⁺ F̈_r + K⁻ ẍ_r) + d(J⁻)/dt q̇_{r,q} + J⁻ q̈_{r,q},

with η̈_r = η̈_d − 2λη̃̇ − λ² İ_η, İ_η the integrand the controller integrates (F̃, K⁻x̃,
J⁻q̃: :func:`.sliding_variable_into`), so that q̈_r is
the exact time derivative of q̇_r whatever part of the error is integrated. The dynamics
read M ṡ + C s = τ − Jᵀ F̄ − z with z = M q̈_r + C q̇_r + G (eqs. 19-20). The reference
accelerations use the error rates (never a measured q̈), and K̂ is taken constant over a
control period (exact for a plane, whose normal does not change).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.sliding_mode.decomposition import recombine_into
from afsmc_pin.controllers.sliding_mode.sliding_surface import (
    reference_acceleration_into,
    reference_rate_into,
)
from afsmc_pin.controllers.small_linalg import matvec_add
from afsmc_pin.references.reference_grid import reference_views
from afsmc_pin.workspace import fill_vector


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


class MotionBuffers(NamedTuple):
    """The layout of a reference motion's buffers (:func:`reference_motion_into`)."""

    qdot_r: Any = "n"
    qddot_r: Any = "n"
    force_rate_r: Any = "l"  # Ḟ_r of eq. (17)
    position_rate_r: Any = "m"  # ẋ_r
    posture_rate_r: Any = "n"  # q̇_{r,q}
    force_acceleration_r: Any = "l"  # F̈_r
    position_acceleration_r: Any = "m"  # ẍ_r
    posture_acceleration_r: Any = "n"  # q̈_{r,q}
    task_rate_r: Any = "m"  # K⁺Ḟ_r + K⁻ẋ_r
    task_acceleration_r: Any = "m"  # K⁺F̈_r + K⁻ẍ_r
    J_plus_rate: Any = ("n", "m")  # d(J⁺)/dt
    J_minus_rate: Any = ("n", "n")  # d(J⁻)/dt
    first: Any = ("n", "m")  # scratch of pseudo_inverse_rate_into: J⁺J̇J⁺
    second: Any = ("n", "m")  # J⁻J̇ᵀ(JJᵀ)⁻¹
    J_plus_Jdot: Any = ("n", "n")  # J⁺J̇
    gram_inverse: Any = ("m", "m")  # J⁺ᵀJ⁺


@kernel(inline=True)
def product_into(A, B, out):
    """Out = A B for A (r, k), B (k, c); out (r, c), distinct from A and B."""
    for i in range(A.shape[0]):
        for j in range(B.shape[1]):
            total = 0.0
            for k in range(A.shape[1]):
                total += A[i, k] * B[k, j]
            out[i, j] = total


@kernel(inline=True)
def pseudo_inverse_rate_into(Jdot, J_plus, J_minus, out, first, second, J_plus_Jdot, gram_inverse):
    """d(J⁺)/dt = −J⁺ J̇ J⁺ + J⁻ J̇ᵀ (JJᵀ)⁻¹ into ``out`` (n, m), (JJᵀ)⁻¹ = J⁺ᵀ J⁺.

    The time derivative of J⁺ = Jᵀ(JJᵀ)⁻¹ for a full-row-rank J (product rule on Jᵀ and
    (JJᵀ)⁻¹, d(A⁻¹) = −A⁻¹ Ȧ A⁻¹). Exact where J⁺ is undamped; inside the damping band of
    :func:`~afsmc_pin.controllers.sliding_mode.decomposition.damped_pseudo_inverse`
    (σ_min(J) below its threshold) the rate of the damping factor is neglected.

    ``first``, ``second`` (n, m), ``J_plus_Jdot`` (n, n) and ``gram_inverse`` (m, m) are
    scratch; ``J_plus_Jdot`` keeps J⁺ J̇ (d(J⁻)/dt needs it).
    """
    product_into(J_plus, Jdot, J_plus_Jdot)
    product_into(J_plus_Jdot, J_plus, first)  # J⁺ J̇ J⁺
    product_into(J_plus.T, J_plus, gram_inverse)
    product_into(Jdot.T, gram_inverse, out)  # J̇ᵀ (JJᵀ)⁻¹
    product_into(J_minus, out, second)
    for i in range(out.shape[0]):
        for j in range(out.shape[1]):
            out[i, j] = second[i, j] - first[i, j]


@kernel(inline=True)
def reference_motion_into(sliding, projectors, J, Jdot, references, row, integrals, lam, motion):
    """q̇_r, q̈_r (module docstring) and d(J⁺)/dt, d(J⁻)/dt into a reference motion's buffers.

    Parameters
    ----------
    sliding, projectors : the step's sliding variable
        (:class:`.SlidingSignals`, :class:`.SlidingMatrices`):
        the errors, their rates and J⁺, J⁻, K⁺, K⁻.
    J, Jdot : task Jacobian and its rate (m, n).
    references, row : a reference-grid table and the row of this instant.
    integrals : I_F, I_x, I_q before this step's advance, in one array (l + m + n).
    lam : λ of eq. (13) [1/s].
    motion : the reference motion's buffers (:class:`MotionBuffers`).
    """
    m, n = J.shape
    l = integrals.size - m - n
    S, P, R = sliding, projectors, motion
    force_error, force_error_rate = S.force_error, S.force_error_rate
    position_error, position_error_rate = S.position_error, S.position_error_rate
    posture_error, posture_error_rate = S.posture_error, S.posture_error_rate
    position_integrand, posture_integrand = S.position_integrand, S.posture_integrand
    J_plus, J_minus, K_plus, K_minus = P.J_plus, P.J_minus, P.K_plus, P.K_minus
    reference = reference_views(references, row, l, m, n)
    F_d_rate, F_d_acceleration = reference.F_d_rate, reference.F_d_acceleration
    x_d_rate, x_d_acceleration = reference.x_d_rate, reference.x_d_acceleration
    q_d_rate, q_d_acceleration = reference.q_d_rate, reference.q_d_acceleration
    qdot_r, qddot_r = R.qdot_r, R.qddot_r
    force_rate_r, position_rate_r, posture_rate_r = (
        R.force_rate_r, R.position_rate_r, R.posture_rate_r,
    )  # fmt: skip
    force_acceleration_r, position_acceleration_r, posture_acceleration_r = (
        R.force_acceleration_r, R.position_acceleration_r, R.posture_acceleration_r,
    )  # fmt: skip
    task_rate_r, task_acceleration_r = R.task_rate_r, R.task_acceleration_r
    J_plus_rate, J_minus_rate, J_plus_Jdot = R.J_plus_rate, R.J_minus_rate, R.J_plus_Jdot
    # Eq. (17): η̇_r = η̇_d − 2λη̃ − λ² I_η and its derivative η̈_r = η̈_d − 2λη̃̇ − λ² İ_η,
    # İ_η the integrand of I_η: F̃, K⁻x̃, J⁻q̃ (the sliding variable's, advance_surfaces').
    reference_rate_into(F_d_rate, force_error, integrals[0:l], lam, force_rate_r)
    reference_rate_into(x_d_rate, position_error, integrals[l : l + m], lam, position_rate_r)
    reference_rate_into(q_d_rate, posture_error, integrals[l + m :], lam, posture_rate_r)
    reference_acceleration_into(
        F_d_acceleration, force_error, force_error_rate, lam, force_acceleration_r
    )
    reference_acceleration_into(
        x_d_acceleration, position_integrand, position_error_rate, lam, position_acceleration_r
    )
    reference_acceleration_into(
        q_d_acceleration, posture_integrand, posture_error_rate, lam, posture_acceleration_r
    )
    # Task-space reference velocity K⁺Ḟ_r + K⁻ẋ_r, and q̇_r = J⁺(K⁺Ḟ_r + K⁻ẋ_r) + J⁻ q̇_r,q in
    # the form of eq. (16); the task-space reference acceleration K⁺F̈_r + K⁻ẍ_r.
    recombine_into(
        J_plus, J_minus, K_plus, K_minus, force_rate_r, position_rate_r, posture_rate_r,
        task_rate_r, qdot_r,
    )  # fmt: skip
    fill_vector(task_acceleration_r, 0.0)
    matvec_add(K_plus, force_acceleration_r, task_acceleration_r)
    matvec_add(K_minus, position_acceleration_r, task_acceleration_r)
    pseudo_inverse_rate_into(Jdot, J_plus, J_minus, J_plus_rate, R.first, R.second, J_plus_Jdot,
                             R.gram_inverse)  # fmt: skip
    product_into(J_plus_rate, J, J_minus_rate)
    for i in range(n):  # d/dt (I − J⁺J) = −(d(J⁺)/dt J + J⁺ J̇)
        for j in range(n):
            J_minus_rate[i, j] = -(J_minus_rate[i, j] + J_plus_Jdot[i, j])
    fill_vector(qddot_r, 0.0)
    matvec_add(J_plus_rate, task_rate_r, qddot_r)
    matvec_add(J_plus, task_acceleration_r, qddot_r)
    matvec_add(J_minus_rate, posture_rate_r, qddot_r)
    matvec_add(J_minus, posture_acceleration_r, qddot_r)


def motion_of(motion: MotionBuffers) -> ReferenceMotion:
    """The :class:`ReferenceMotion` views of a reference motion's buffers."""
    return ReferenceMotion(motion.qdot_r, motion.qddot_r, motion.J_plus_rate, motion.J_minus_rate)
