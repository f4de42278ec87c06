"""TSK fuzzy system of eqs. (28)-(31) and the two readings of eq. (56)."""

from __future__ import annotations

import numpy as np
import pydantic
import pytest

from afsmc_pin.controllers import PAPER_AS_PRINTED, PAPER_STEEP, MembershipFunction, TSKFuzzy


@pytest.mark.parametrize("functions", [PAPER_STEEP, PAPER_AS_PRINTED])
def test_weights_sum_to_one_everywhere(functions):
    fuzzy = TSKFuzzy(functions)
    s = np.linspace(-50.0, 50.0, 20001)
    W = fuzzy.weights(s)
    assert W.shape == (s.size, 6)
    np.testing.assert_allclose(W.sum(axis=1), 1.0, rtol=1e-12)
    assert np.all(W >= 0.0)


def test_steep_reading_of_eq56():
    mu = TSKFuzzy(PAPER_STEEP).memberships(np.array([-1.0, 0.04, 1.0]))
    # NB = 1/(1 + exp(50 (s + 0.2))), PB = 1/(1 + exp(-50 (s - 0.2))): shoulders.
    assert mu[0, 0] == pytest.approx(1.0 / (1.0 + np.exp(50 * (-0.8))), rel=1e-12)
    assert mu[2, 5] == pytest.approx(1.0 / (1.0 + np.exp(-50 * 0.8)), rel=1e-12)
    assert mu[1, 3] == pytest.approx(1.0)  # PS centred at 0.04
    assert mu[1, 2] == pytest.approx(np.exp(-(0.08**2) / 0.0008), rel=1e-12)  # NS


def test_printed_reading_makes_the_shoulders_about_one_half():
    mu = TSKFuzzy(PAPER_AS_PRINTED).memberships(np.linspace(-1.0, 1.0, 11))
    np.testing.assert_allclose(mu[:, [0, 5]], 0.5, atol=0.01)


def test_output_is_theta_dot_w():
    fuzzy = TSKFuzzy(PAPER_STEEP)
    theta = np.tile(np.array([-7.5, -5.0, -2.5, 0.0, 2.5, 5.0]), (2, 1))
    s = np.array([0.04, 1.0])
    W = fuzzy.weights(s)
    np.testing.assert_allclose(fuzzy.output(theta, W), W @ theta[0], rtol=1e-12)
    assert fuzzy.output(theta, W)[1] == pytest.approx(5.0, abs=1e-6)  # PB dominates


def test_membership_shape_parameters_are_validated():
    with pytest.raises(
        pydantic.ValidationError, match="gaussian membership function takes 'sigma'"
    ):
        MembershipFunction(type="gaussian", center=0.0, slope=3.0)
    with pytest.raises(pydantic.ValidationError, match="sigmoid membership function takes 'slope'"):
        MembershipFunction(type="sigmoid", center=0.0)
