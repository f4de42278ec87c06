"""Reference joint motion q̇_r, q̈_r of the sliding-mode family (eqs. 14-20, ERRATA).

With s = q̇ − q̇_r (eq. 15, ERRATA 3), eq. (16) and Ḟ = K ẋ (K⁺K + K⁻ = I, eq. 8) give

    q̇_r = J⁺ (K⁺ Ḟ_r + K⁻ ẋ_r) + J⁻ q̇_{r,q},

where Ḟ_r, ẋ_r, q̇_{r,q} are the reference rates of eq. (17), η̇_r = η̇_d − 2λη̃ − λ² I_η.
Its time derivative is

    q̈_r = d(J⁺)/dt (K⁺ Ḟ_r + K⁻ ẋ_r) + J⁺ (K⁺ F̈_r + K⁻ ẍ_r) + d(J⁻)/dt q̇_{r,q} + J⁻ q̈_{r,q},

with η̈_r = η̈_d − 2λη̃̇ − λ² İ_η, İ_η the integrand the controller integrates (F̃, K⁻x̃,
J⁻q̃: :func:`~afsmc_pin.controllers.sliding_mode.sliding_variable_into`), so that q̈_r is
the exact time derivative of q̇_r whatever part of the error is integrated. The dynamics
read M ṡ + C s = τ − Jᵀ F̄ − z with z = M q̈_r + C q̇_r + G (eqs. 19-20). The reference
accelerations use the error rates (never a measured q̈), and K̂ is taken constant over a
control period (exact for a plane, whose normal does not change).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from afsmc_pin.compiled import fill_vector, kernel, layout
from afsmc_pin.controllers.decomposition import recombine_into
from afsmc_pin.controllers.sliding_mode import SlidingVariable, sliding_views
from afsmc_pin.controllers.sliding_surface import (
    SlidingSurface,
    reference_acceleration_into,
    reference_rate_into,
)
from afsmc_pin.controllers.small_linalg import matvec_add
from afsmc_pin.references.reference_grid import reference_views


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


@layout
def motion_views(vectors, matrices, n, m, l):
    """The named arrays of a reference-motion buffer pair (n joints, m task axes, l forces).

    Returns q̇_r, q̈_r (n each); Ḟ_r, ẋ_r, q̇_{r,q} and F̈_r, ẍ_r, q̈_{r,q} of eq. (17);
    K⁺Ḟ_r + K⁻ẋ_r, K⁺F̈_r + K⁻ẍ_r (m each) — views of ``vectors``
    (:func:`motion_size`) — and d(J⁺)/dt (n, m), d(J⁻)/dt (n, n), then the scratch of
    :func:`pseudo_inverse_rate_into`: J⁺J̇J⁺ (n, m), J⁻J̇ᵀ(JJᵀ)⁻¹ (n, m), J⁺J̇ (n, n),
    J⁺ᵀJ⁺ (m, m) — views of ``matrices`` (n, 4m + 2n).
    """
    a = 2 * n
    b = a + 2 * (l + m + n)
    return (
        vectors[0:n], vectors[n:a],
        vectors[a : a + l], vectors[a + l : a + l + m], vectors[a + l + m : a + l + m + n],
        vectors[a + l + m + n : a + 2 * l + m + n],
        vectors[a + 2 * l + m + n : a + 2 * l + 2 * m + n], vectors[a + 2 * l + 2 * m + n : b],
        vectors[b : b + m], vectors[b + m : b + 2 * m],
        matrices[:, 0:m], matrices[:, m : m + n],
        matrices[:, m + n : 2 * m + n], matrices[:, 2 * m + n : 3 * m + n],
        matrices[:, 3 * m + n : 3 * m + 2 * n], matrices[0:m, 3 * m + 2 * n : 4 * m + 2 * n],
    )  # fmt: skip


@layout
def motion_size(n, m, l):
    """Floats in the vector buffer of a reference motion (see :func:`motion_views`)."""
    return 4 * n + 2 * l + 4 * m


@layout
def motion_columns(n, m):
    """Columns of the (n, ·) matrix buffer of a reference motion (see :func:`motion_views`)."""
    return 4 * m + 2 * n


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


def pseudo_inverse_rate(Jdot: np.ndarray, J_plus: np.ndarray, J_minus: np.ndarray) -> np.ndarray:
    """Time derivative of J⁺ = Jᵀ(JJᵀ)⁻¹ for a full-row-rank J.

    d(J⁺)/dt = −J⁺ J̇ J⁺ + J⁻ J̇ᵀ (JJᵀ)⁻¹, with (JJᵀ)⁻¹ = J⁺ᵀ J⁺ (product rule on Jᵀ and
    (JJᵀ)⁻¹, d(A⁻¹) = −A⁻¹ Ȧ A⁻¹). Exact where J⁺ is undamped; inside the damping band of
    :func:`~afsmc_pin.controllers.decomposition.damped_pseudo_inverse` (σ_min(J) below its
    threshold) the rate of the damping factor is neglected. The kernel is
    :func:`pseudo_inverse_rate_into`.

    Parameters
    ----------
    Jdot : J̇ [m/(rad·s)], shape (m, n).
    J_plus : J⁺ [rad/m], shape (n, m).
    J_minus : J⁻ = I − J⁺J, shape (n, n).
    """
    n, m = J_plus.shape
    out, first, second = np.empty((n, m)), np.empty((n, m)), np.empty((n, m))
    pseudo_inverse_rate_into(
        np.asarray(Jdot, dtype=float), np.asarray(J_plus, dtype=float),
        np.asarray(J_minus, dtype=float), out, first, second, np.empty((n, n)),
        np.empty((m, m)),
    )  # fmt: skip
    return out


@kernel(inline=True)
def reference_motion_into(
    sliding, sliding_matrices, J, Jdot, references, row, integrals, lam, vectors, matrices
):
    """q̇_r, q̈_r (module docstring) and d(J⁺)/dt, d(J⁻)/dt into a reference-motion buffer.

    Parameters
    ----------
    sliding, sliding_matrices : the step's sliding variable (:func:`sliding_views`): the
        errors, their rates and J⁺, J⁻, K⁺, K⁻.
    J, Jdot : task Jacobian and its rate (m, n).
    references, row : a reference-grid table and the row of this instant.
    integrals : I_F, I_x, I_q before this step's advance, in one array (l + m + n).
    lam : λ of eq. (13) [1/s].
    vectors, matrices : the reference-motion buffers (:func:`motion_views`).
    """
    m, n = J.shape
    l = integrals.size - m - n
    (
        force_error, force_error_rate, _, position_error, position_error_rate,
        posture_error, posture_error_rate, _, _, _, _, _, position_integrand, posture_integrand,
        J_plus, J_minus, K_plus, K_minus, _,
    ) = sliding_views(sliding, sliding_matrices, n, m, l)  # fmt: skip
    _, F_d_rate, F_d_acceleration, _, x_d_rate, x_d_acceleration, _, q_d_rate, q_d_acceleration = (
        reference_views(references, row, l, m, n)
    )
    (
        qdot_r, qddot_r, force_rate_r, position_rate_r, posture_rate_r,
        force_acceleration_r, position_acceleration_r, posture_acceleration_r,
        task_rate_r, task_acceleration_r,
        J_plus_rate, J_minus_rate, first, second, J_plus_Jdot, gram_inverse,
    ) = motion_views(vectors, matrices, n, m, l)  # fmt: skip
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
    pseudo_inverse_rate_into(Jdot, J_plus, J_minus, J_plus_rate, first, second, J_plus_Jdot,
                             gram_inverse)  # fmt: skip
    product_into(J_plus_rate, J, J_minus_rate)
    for i in range(n):  # d/dt (I − J⁺J) = −(d(J⁺)/dt J + J⁺ J̇)
        for j in range(n):
            J_minus_rate[i, j] = -(J_minus_rate[i, j] + J_plus_Jdot[i, j])
    fill_vector(qddot_r, 0.0)
    matvec_add(J_plus_rate, task_rate_r, qddot_r)
    matvec_add(J_plus, task_acceleration_r, qddot_r)
    matvec_add(J_minus_rate, posture_rate_r, qddot_r)
    matvec_add(J_minus, posture_acceleration_r, qddot_r)


def motion_of(vectors: np.ndarray, matrices: np.ndarray, n: int, m: int, l: int) -> ReferenceMotion:
    """The :class:`ReferenceMotion` views of a reference-motion buffer pair."""
    views = motion_views(vectors, matrices, n, m, l)
    return ReferenceMotion(views[0], views[1], views[10], views[11])


def reference_motion(
    sliding: SlidingVariable,
    force_surface: SlidingSurface,
    position_surface: SlidingSurface,
    posture_surface: SlidingSurface,
) -> ReferenceMotion:
    """q̇_r and q̈_r at the instant of ``sliding``, before the integrals are advanced.

    New arrays, from the kernel of the control step (:func:`reference_motion_into`).

    Parameters
    ----------
    sliding : the sliding variable of this control step (errors, references, J, K̂).
    force_surface, position_surface, posture_surface : the controller's sliding surfaces
        (λ and the integral states I_F, I_x, I_q of eq. 13), one λ.
    """
    surfaces = (force_surface, position_surface, posture_surface)
    if len({surface.lam for surface in surfaces}) != 1:
        raise ValueError(f"the surfaces have different lambdas {[s.lam for s in surfaces]}")
    state = sliding.state
    l, m, n = force_surface.size, position_surface.size, posture_surface.size
    integrals = np.concatenate([surface.error_integral for surface in surfaces])
    vectors, matrices = np.zeros(motion_size(n, m, l)), np.zeros((n, motion_columns(n, m)))
    reference_motion_into(
        sliding.vectors, sliding.matrices, state.J, state.Jdot, sliding.grid.table, sliding.row,
        integrals, force_surface.lam, vectors, matrices,
    )  # fmt: skip
    return motion_of(vectors, matrices, n, m, l)
