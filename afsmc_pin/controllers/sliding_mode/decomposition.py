"""Subspace decomposition of eqs. (5)-(6): J⁺, J⁻, K⁺, K⁻.

Each quantity is computed by one compiled kernel that writes into given arrays
(:func:`decompose_into`), so a control step allocates nothing; :func:`decompose` and
:func:`damped_pseudo_inverse` are the same kernels returning new arrays.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.small_linalg import (
    cholesky_solve_transposed,
    gram_into,
    matvec_add,
    smallest_eigenvalue,
)
from afsmc_pin.workspace import fill_vector


class Decomposition(NamedTuple):
    """Projectors onto the force, position and redundant-joint subspaces.

    Attributes
    ----------
    J_plus : J⁺ = Jᵀ(JJᵀ)⁻¹ (damped near singularities), shape (n, m).
    J_minus : J⁻ = I − J⁺J, projector onto the null space of J, shape (n, n).
    K_plus : K⁺ = Kᵀ(KKᵀ)⁻¹, shape (m, l).
    K_minus : K⁻ = I − K⁺K, projector onto the null space of K, shape (m, m).
    """

    J_plus: np.ndarray
    J_minus: np.ndarray
    K_plus: np.ndarray
    K_minus: np.ndarray


@kernel(inline=True)
def right_pseudo_inverse_into(A, damping, out, scratch):
    """Out = Aᵀ(AAᵀ + damping·I)⁻¹ for a full-row-rank A of shape (r, c), r ≤ c; out (c, r).

    One Cholesky solve of the (r, r) system (positive definite for a full-row-rank A or a
    damping > 0); ``scratch`` is at least (r, 2r).
    """
    rows = A.shape[0]
    gram = scratch[0:rows, 0:rows]
    gram_into(A, gram)
    if rows == 1:
        for k in range(A.shape[1]):
            out[k, 0] = A[0, k] / (gram[0, 0] + damping)
        return
    for i in range(rows):
        gram[i, i] += damping
    factor = scratch[0:rows, rows : 2 * rows]
    cholesky_solve_transposed(gram, A, factor, out)


@kernel(inline=True)
def singular_damping(J, singular_threshold, max_damping, scratch):
    """μ² of the damped J⁺: max_damping² (1 − (σ_min/ε)²)² when σ_min < ε, else 0.

    Nakamura's variable damping with the factor squared, so that μ² and its slope are both
    zero at σ_min = ε (no kink in J⁺ when σ_min crosses the threshold) and μ grows smoothly
    to ``max_damping`` at σ_min = 0, so J⁺ stays bounded through a singularity (for
    ε = max_damping its largest gain is 1.07/ε, at σ_min ≈ 0.7 ε). σ_min² is the smallest
    eigenvalue of JJᵀ; ``scratch`` is at least (m, 2m).
    """
    rows = J.shape[0]
    gram = scratch[0:rows, 0:rows]
    gram_into(J, gram)
    eigen_scratch = scratch[0:rows, rows : 2 * rows]
    sigma_min_squared = max(smallest_eigenvalue(gram, eigen_scratch), 0.0)
    if sigma_min_squared < singular_threshold**2:
        return max_damping**2 * (1.0 - sigma_min_squared / singular_threshold**2) ** 2
    return 0.0


@kernel(inline=True)
def identity_minus_product(A, B, out):
    """Out = I − A B for A (k, r), B (r, k); out (k, k): a null-space projector (eq. 5)."""
    k, r = A.shape
    for i in range(k):
        for j in range(k):
            total = 0.0
            for p in range(r):
                total += A[i, p] * B[p, j]
            out[i, j] = (1.0 if i == j else 0.0) - total


@kernel(inline=True)
def decompose_into(
    J, K, singular_threshold, max_damping, J_plus, J_minus, K_plus, K_minus, scratch
):
    """Eq. (6) into the given arrays; ``scratch`` is at least (m, 2m).

    J⁺ (damped, :func:`singular_damping`), J⁻ = I − J⁺J, K⁺ = Kᵀ(KKᵀ)⁻¹, K⁻ = I − K⁺K.
    """
    damping = singular_damping(J, singular_threshold, max_damping, scratch)
    right_pseudo_inverse_into(J, damping, J_plus, scratch)
    identity_minus_product(J_plus, J, J_minus)
    right_pseudo_inverse_into(K, 0.0, K_plus, scratch)
    identity_minus_product(K_plus, K, K_minus)


@kernel(inline=True)
def recombine_into(J_plus, J_minus, K_plus, K_minus, force, position, posture, task, out):
    """The form of eq. (16): out = J⁺[K⁺ force + K⁻ position] + J⁻ posture.

    ``task`` (m,) receives K⁺ force + K⁻ position; a ``posture`` of size 0 drops the J⁻ term.
    """
    fill_vector(task, 0.0)
    matvec_add(K_plus, force, task)
    matvec_add(K_minus, position, task)
    fill_vector(out, 0.0)
    matvec_add(J_plus, task, out)
    if posture.size:
        matvec_add(J_minus, posture, out)


def damped_pseudo_inverse(
    J: np.ndarray, singular_threshold: float = 0.05, max_damping: float = 0.05
) -> np.ndarray:
    """Right pseudo-inverse Jᵀ(JJᵀ + μ²I)⁻¹, damped only near singularities.

    μ² from :func:`singular_damping`; J⁺ is exact away from singularities.

    Parameters
    ----------
    J : full-row-rank or nearly singular matrix, shape (m, n) with m ≤ n.
    singular_threshold : ε, the singular value below which damping starts [same units as J].
    max_damping : μ at σ_min = 0 [same units as J].
    """
    J = np.ascontiguousarray(J, dtype=float)
    out = np.empty((J.shape[1], J.shape[0]))
    scratch = np.empty((J.shape[0], 2 * J.shape[0]))
    damping = singular_damping(J, float(singular_threshold), float(max_damping), scratch)
    right_pseudo_inverse_into(J, damping, out, scratch)
    return out


def decompose(
    J: np.ndarray, K: np.ndarray, singular_threshold: float = 0.05, max_damping: float = 0.05
) -> Decomposition:
    """Eq. (6): pseudo-inverses and null-space projectors of J (m×n) and K (l×m).

    Parameters
    ----------
    J : task Jacobian, shape (m, n).
    K : environment stiffness estimate K̂, shape (l, m), full row rank.
    singular_threshold : where the damping of J⁺ starts (see :func:`singular_damping`).
    max_damping : damping of J⁺ at a singularity.
    """
    J = np.ascontiguousarray(J, dtype=float)
    K = np.ascontiguousarray(K, dtype=float)
    (m, n), l = J.shape, K.shape[0]
    result = Decomposition(np.empty((n, m)), np.empty((n, n)), np.empty((m, l)), np.empty((m, m)))
    scratch = np.empty((m, 2 * m))
    decompose_into(J, K, float(singular_threshold), float(max_damping), *result, scratch)
    return result
