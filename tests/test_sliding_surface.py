"""Eq. (13) and the reference rates of eq. (17)."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.controllers import SlidingSurface


def test_evaluate_is_error_rate_plus_2_lambda_error_plus_lambda2_integral():
    surface = SlidingSurface(2, lam=1.5)
    surface.advance(np.array([0.2, -0.4]), dt=0.1)
    surface.advance(np.array([0.2, -0.4]), dt=0.1)
    np.testing.assert_allclose(surface.error_integral, [0.04, -0.08])
    s = surface.evaluate(np.array([0.1, 0.3]), np.array([-1.0, 2.0]))
    expected = np.array([-1.0, 2.0]) + 3.0 * np.array([0.1, 0.3]) + 2.25 * np.array([0.04, -0.08])
    np.testing.assert_allclose(s, expected, rtol=1e-12)


def test_s_equals_rate_minus_reference_rate():
    surface = SlidingSurface(1, lam=2.0)
    surface.advance(np.array([0.5]), dt=0.3)
    value, value_d, rate, rate_d = 1.2, 1.0, 0.7, 0.1
    error, error_rate = np.array([value - value_d]), np.array([rate - rate_d])
    s = surface.evaluate(error, error_rate)
    reference_rate = surface.reference_rate(np.array([rate_d]), error)
    np.testing.assert_allclose(s, rate - reference_rate, rtol=1e-12)


def test_lambda_must_be_positive():
    with pytest.raises(ValueError, match="lambda must be > 0"):
        SlidingSurface(1, lam=0.0)
