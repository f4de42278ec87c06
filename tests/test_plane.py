"""Plane geometry."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.contacts import Plane
from afsmc_pin.exceptions import ConfigError


def test_signed_distance_and_normal():
    table = Plane(np.array([0.0, 0.0, 0.4]), np.array([0.0, 0.0, 2.0]))
    assert table.signed_distance(np.array([0.3, -0.2, 0.5])) == pytest.approx(0.1)
    assert table.penetration(np.array([0.3, -0.2, 0.39])) == pytest.approx(0.01)
    np.testing.assert_allclose(table.normal_at(np.zeros(3)), [0.0, 0.0, 1.0])


def test_zero_normal_is_a_config_error():
    with pytest.raises(ConfigError, match="environment.surface.normal: normal .* zero length"):
        Plane(np.zeros(3), np.zeros(3))
