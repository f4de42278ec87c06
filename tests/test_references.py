"""References: values, analytic derivatives against finite differences, sizes."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.references import REFERENCES, Constant, Exponential, Ramp, Sine
from afsmc_pin.registry import build_plugin

SMOOTH = [
    Constant(np.array([20.0, -1.0])),
    Exponential(np.array([0.61, 0.0]), np.array([0.61, 0.5]), 1.0),
    Sine(np.array([0.1, 0.2]), np.array([0.05, 0.02]), 0.7, np.array([0.0, 1.0])),
]


@pytest.mark.parametrize("reference", SMOOTH, ids=lambda r: type(r).__name__)
def test_derivatives_match_finite_differences(reference):
    h = 1e-5
    for t in (0.3, 1.1, 2.7):
        minus, centre, plus = (reference.sample(t + d) for d in (-h, 0.0, h))
        np.testing.assert_allclose(centre.rate, (plus.value - minus.value) / (2 * h), atol=1e-7)
        np.testing.assert_allclose(
            centre.acceleration, (plus.rate - minus.rate) / (2 * h), atol=1e-6
        )


def test_paper_position_reference():
    reference = Exponential(np.array([0.61, 0.0]), np.array([0.61, 0.5]), 1.0)
    sample = reference.sample(2.0)
    np.testing.assert_allclose(sample.value, [0.61, 0.5 * (1 - np.exp(-2.0))])
    np.testing.assert_allclose(sample.rate, [0.0, 0.5 * np.exp(-2.0)])


def test_ramp_holds_before_and_after():
    ramp = Ramp(np.array([0.0]), np.array([10.0]), duration=2.0, start_time=1.0)
    assert ramp.sample(0.5).value[0] == 0.0
    assert ramp.sample(2.0).value[0] == pytest.approx(5.0)
    assert ramp.sample(2.0).rate[0] == pytest.approx(5.0)
    assert ramp.sample(4.0).value[0] == 10.0
    assert ramp.sample(4.0).rate[0] == 0.0


def build(section, size, start):
    return build_plugin(
        REFERENCES, section, "references.position", size=size, start=start,
        config_key="references.position",
    )  # fmt: skip


def test_scalars_broadcast_and_start_is_the_default():
    reference = build({"type": "exponential", "final": 1.0}, 3, np.array([0.1, 0.2, 0.3]))
    np.testing.assert_allclose(reference.sample(0.0).value, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(reference.sample(1e9).value, [1.0, 1.0, 1.0])


def test_wrong_size_is_a_config_error_naming_the_key():
    with pytest.raises(
        ConfigError, match=r"references.position.final: value has 3 entries, 2 needed"
    ):
        build({"type": "exponential", "final": [1.0, 2.0, 3.0]}, 2, np.zeros(2))
    with pytest.raises(ConfigError, match="references.position.time_constant"):
        build({"type": "exponential", "final": 1.0, "time_constant": -1.0}, 2, np.zeros(2))
