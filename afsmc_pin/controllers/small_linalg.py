"""Compiled linear algebra on the small matrices of a control step (m ≤ 6 task rows).

LAPACK through NumPy or numba costs microseconds of call overhead and workspace on a 2×2
system; these loops cost tens of nanoseconds. Each writes into given arrays.
"""

from __future__ import annotations

import math

from afsmc_pin.compiled import kernel
from afsmc_pin.workspace import copy_matrix


@kernel(inline=True)
def matvec_add(A, x, out):
    """Out += A x for A (r, c), x (c,), out (r,)."""
    for i in range(A.shape[0]):
        total = 0.0
        for k in range(A.shape[1]):
            total += A[i, k] * x[k]
        out[i] += total


@kernel(inline=True)
def gram_into(A, out):
    """Out = A Aᵀ for A (r, c); out (r, r)."""
    rows, columns = A.shape
    for i in range(rows):
        for j in range(i + 1):
            total = 0.0
            for k in range(columns):
                total += A[i, k] * A[j, k]
            out[i, j] = total
            out[j, i] = total


@kernel(inline=True)
def smallest_eigenvalue(S, scratch):
    """Smallest eigenvalue of a symmetric S (k, k); ``scratch`` (k, k) is overwritten.

    k = 1, 2 in closed form (λ_min = det/λ_max, no cancellation); larger k by cyclic Jacobi
    rotations until the off-diagonal part is below 1e-15 of the norm.
    """
    k = S.shape[0]
    if k == 1:
        return S[0, 0]
    if k == 2:
        a, b, c = S[0, 0], S[0, 1], S[1, 1]
        largest = 0.5 * (a + c) + math.hypot(0.5 * (a - c), b)
        if largest <= 0.0:
            return 0.5 * (a + c) - math.hypot(0.5 * (a - c), b)
        return (a * c - b * b) / largest
    copy_matrix(scratch, S)
    norm = 0.0
    for i in range(k):
        for j in range(k):
            norm += S[i, j] * S[i, j]
    for _sweep in range(50):
        off = 0.0
        for i in range(k):
            for j in range(i + 1, k):
                off += scratch[i, j] * scratch[i, j]
        if off <= 1e-30 * norm:
            break
        for p in range(k - 1):
            for q in range(p + 1, k):
                apq = scratch[p, q]
                if apq == 0.0:
                    continue
                theta = (scratch[q, q] - scratch[p, p]) / (2.0 * apq)
                t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for r in range(k):  # columns p, q
                    arp, arq = scratch[r, p], scratch[r, q]
                    scratch[r, p] = c * arp - s * arq
                    scratch[r, q] = s * arp + c * arq
                for r in range(k):  # rows p, q
                    apr, aqr = scratch[p, r], scratch[q, r]
                    scratch[p, r] = c * apr - s * aqr
                    scratch[q, r] = s * apr + c * aqr
    smallest = scratch[0, 0]
    for i in range(1, k):
        smallest = min(smallest, scratch[i, i])
    return smallest


@kernel(inline=True)
def cholesky_solve_transposed(S, B, factor, out):
    """Out = (S⁻¹ B)ᵀ for a symmetric positive definite S (k, k) and B (k, c); out (c, k).

    ``factor`` (k, k) receives the Cholesky factor L (S = L Lᵀ).
    """
    k, columns = B.shape
    for j in range(k):
        total = S[j, j]
        for p in range(j):
            total -= factor[j, p] * factor[j, p]
        diagonal = math.sqrt(total)
        factor[j, j] = diagonal
        for i in range(j + 1, k):
            total = S[i, j]
            for p in range(j):
                total -= factor[i, p] * factor[j, p]
            factor[i, j] = total / diagonal
    for column in range(columns):
        for i in range(k):  # L y = b
            total = B[i, column]
            for p in range(i):
                total -= factor[i, p] * out[column, p]
            out[column, i] = total / factor[i, i]
        for i in range(k - 1, -1, -1):  # Lᵀ x = y
            total = out[column, i]
            for p in range(i + 1, k):
                total -= factor[p, i] * out[column, p]
            out[column, i] = total / factor[i, i]
