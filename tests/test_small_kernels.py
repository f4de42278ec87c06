"""The compiled small-matrix algebra and SO(3) maps against NumPy and Pinocchio."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from afsmc_pin.controllers.small_linalg import (
    cholesky_solve_transposed,
    gram_into,
    matvec_add,
    smallest_eigenvalue,
)
from afsmc_pin.robot.so3 import exp3_into, log3_into, rotation_error_into

#: Each test draws from its own generator: the draws do not depend on which tests ran before
#: in the process (with pytest -n 2 that changes from run to run).
SEED = 11


@pytest.mark.parametrize("k", [1, 2, 3, 4, 6])
def test_smallest_eigenvalue_matches_lapack(k):
    rng = np.random.default_rng([SEED, k])
    for _ in range(20):
        A = rng.normal(size=(k, k + 2))
        A[0] *= rng.choice([1.0, 1e-4])  # some nearly singular cases
        S = A @ A.T
        expected = np.linalg.eigvalsh(S)[0]
        got = smallest_eigenvalue(S, np.empty((k, k)))
        assert got == pytest.approx(expected, rel=1e-9, abs=1e-13 * np.abs(S).max())


@pytest.mark.parametrize("k", [1, 2, 3, 6])
def test_cholesky_solve_and_gram_match_numpy(k):
    rng = np.random.default_rng([SEED, 100 + k])
    A = rng.normal(size=(k, 7))
    S = np.empty((k, k))
    gram_into(A, S)
    # Sums in another order than NumPy's: the rounding of 7 terms that may cancel (a 0.116
    # sum of terms up to ±10 was 1.5e-14 off relatively), bounded by the terms' size.
    bound = 8 * np.finfo(float).eps
    np.testing.assert_allclose(S, A @ A.T, rtol=0, atol=bound * (np.abs(A) @ np.abs(A).T).max())
    B = rng.normal(size=(k, 5))
    out = np.empty((5, k))
    cholesky_solve_transposed(S, B, np.empty((k, k)), out)
    np.testing.assert_allclose(out, np.linalg.solve(S, B).T, rtol=1e-9, atol=1e-12)
    y, x = np.ones(k), np.arange(7.0)
    matvec_add(A, x, y)
    np.testing.assert_allclose(y, 1.0 + A @ x, rtol=0, atol=bound * (1.0 + np.abs(A) @ x).max())


def random_rotation_vectors(seed):
    """Angles from 0 to π, with the edge cases near 0 and near π."""
    rng = np.random.default_rng([SEED, seed])
    angles = np.concatenate(
        [rng.uniform(0, np.pi, 200), rng.uniform(0, 1e-5, 20), np.pi - rng.uniform(0, 1e-2, 40)]
    )
    axes = rng.normal(size=(len(angles), 3))
    return axes / np.linalg.norm(axes, axis=1, keepdims=True) * angles[:, None]


def test_exp3_and_log3_match_pinocchio():
    R, phi = np.empty((3, 3)), np.empty(3)
    for rotation_vector in random_rotation_vectors(1):
        exp3_into(rotation_vector, R)
        np.testing.assert_allclose(R, pin.exp3(rotation_vector), atol=1e-15)
        log3_into(pin.exp3(rotation_vector), phi)
        expected = pin.log3(pin.exp3(rotation_vector))
        if np.linalg.norm(rotation_vector) > np.pi - 1e-6:  # ±π: both are the same rotation
            np.testing.assert_allclose(pin.exp3(phi), pin.exp3(expected), atol=1e-9)
        else:
            np.testing.assert_allclose(phi, expected, atol=1e-10)


def test_rotation_error_is_the_log_of_r_rd_transposed():
    error, scratch = np.empty(3), np.empty((3, 9))
    for phi, phi_desired in zip(
        random_rotation_vectors(2), random_rotation_vectors(3), strict=True
    ):
        rotation_error_into(phi * 0.9, phi_desired * 0.5, scratch, error)
        expected = pin.log3(pin.exp3(phi * 0.9) @ pin.exp3(phi_desired * 0.5).T)
        if np.linalg.norm(expected) < np.pi - 1e-3:
            np.testing.assert_allclose(error, expected, atol=1e-10)
