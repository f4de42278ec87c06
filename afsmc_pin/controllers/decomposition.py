"""Subspace decomposition of eqs. (5)-(6): J⁺, J⁻, K⁺, K⁻."""

from __future__ import annotations

from functools import cache
from typing import NamedTuple

import numpy as np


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


@cache
def identity(size: int) -> np.ndarray:
    """The read-only identity matrix of ``size`` (made once per size, shared)."""
    eye = np.eye(size)
    eye.flags.writeable = False
    return eye


def right_pseudo_inverse(A: np.ndarray, damping: float = 0.0) -> np.ndarray:
    """Aᵀ(AAᵀ + damping·I)⁻¹ for a full-row-rank A of shape (r, c), r ≤ c, as one solve."""
    rows = A.shape[0]
    gram = A @ A.T
    if rows == 1:
        return A.T / (gram[0, 0] + damping)
    return np.linalg.solve(gram + damping * identity(rows), A).T


def damped_pseudo_inverse(
    J: np.ndarray, singular_threshold: float = 0.05, max_damping: float = 0.05
) -> np.ndarray:
    """Right pseudo-inverse Jᵀ(JJᵀ + μ²I)⁻¹, damped only near singularities.

    μ² = max_damping² (1 − (σ_min/ε)²)² when the smallest singular value σ_min < ε, else 0:
    Nakamura's variable damping with the factor squared, so that μ² and its slope are both
    zero at σ_min = ε (no kink in J⁺ when σ_min crosses the threshold) and μ grows smoothly
    to ``max_damping`` at σ_min = 0, so J⁺ stays bounded through a singularity (for
    ε = max_damping its largest gain is 1.07/ε, at σ_min ≈ 0.7 ε). J⁺ is exact away from
    singularities.

    Parameters
    ----------
    J : full-row-rank or nearly singular matrix, shape (m, n) with m ≤ n.
    singular_threshold : ε, the singular value below which damping starts [same units as J].
    max_damping : μ at σ_min = 0 [same units as J].
    """
    sigma_min_squared = max(float(np.linalg.eigvalsh(J @ J.T)[0]), 0.0)
    damping = 0.0
    if sigma_min_squared < singular_threshold**2:
        damping = max_damping**2 * (1.0 - sigma_min_squared / singular_threshold**2) ** 2
    return right_pseudo_inverse(J, damping)


def decompose(
    J: np.ndarray, K: np.ndarray, singular_threshold: float = 0.05, max_damping: float = 0.05
) -> Decomposition:
    """Eq. (6): pseudo-inverses and null-space projectors of J (m×n) and K (l×m).

    Parameters
    ----------
    J : task Jacobian, shape (m, n).
    K : environment stiffness estimate K̂, shape (l, m), full row rank.
    singular_threshold : where the damping of J⁺ starts (see :func:`damped_pseudo_inverse`).
    max_damping : damping of J⁺ at a singularity.
    """
    n = J.shape[1]
    m = J.shape[0]
    J_plus = damped_pseudo_inverse(J, singular_threshold, max_damping)
    J_minus = identity(n) - J_plus @ J
    K_plus = right_pseudo_inverse(K)
    K_minus = identity(m) - K_plus @ K
    return Decomposition(J_plus, J_minus, K_plus, K_minus)
