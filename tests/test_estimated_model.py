"""Estimated models with scaled link lengths and masses (yourdfpy)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import L1, L2, M1, M2, closed_form_dynamics

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot import RobotState, TaskSpace, estimated_robot


def test_scaled_lengths_move_the_tool_and_the_masses(two_link):
    estimate = estimated_robot(two_link, link_length_scale=1.2)
    task = TaskSpace(estimate, "tool", ["x", "z"])
    state = RobotState(estimate, task, np.zeros(2), np.zeros(2))
    np.testing.assert_allclose(state.x, [1.2 * (L1 + L2), 0.0], atol=1e-12)
    # Point masses stay at the (scaled) link tips: M matches eq. (55) with 1.2 L.
    q = np.array([0.3, 0.9])
    M = RobotState(estimate, task, q, np.zeros(2)).M
    c2 = np.cos(q[1])
    l1, l2 = 1.2 * L1, 1.2 * L2
    expected = np.array(
        [
            [
                M2 * l2**2 + (M1 + M2) * l1**2 + 2 * M2 * l1 * l2 * c2,
                M2 * l2**2 + M2 * l1 * l2 * c2,
            ],
            [M2 * l2**2 + M2 * l1 * l2 * c2, M2 * l2**2],
        ]
    )
    np.testing.assert_allclose(M, expected, atol=1e-9)


def test_mass_scale_scales_m_and_g(two_link, two_link_task):
    estimate = estimated_robot(two_link, mass_scale=0.9)
    task = TaskSpace(estimate, "tool", ["x", "z"])
    q, v = np.array([0.2, -0.4]), np.array([0.5, 1.0])
    M, C, G = closed_form_dynamics(q, v)
    state = RobotState(estimate, task, q, v)
    np.testing.assert_allclose(state.M, 0.9 * M, atol=1e-9)
    np.testing.assert_allclose(state.G, 0.9 * G, atol=1e-9)
    # The plant's model is untouched.
    np.testing.assert_allclose(RobotState(two_link, two_link_task, q, v).M, M, atol=1e-9)


def test_per_link_length_scale(two_link):
    estimate = estimated_robot(two_link, link_length_scale={"link2": 1.5})
    task = TaskSpace(estimate, "tool", ["x", "z"])
    state = RobotState(estimate, task, np.zeros(2), np.zeros(2))
    np.testing.assert_allclose(state.x, [L1 + 1.5 * L2, 0.0], atol=1e-12)


def test_unknown_link_and_bad_factor_are_config_errors(two_link):
    with pytest.raises(ConfigError, match="link_length_scale.*'link9'"):
        estimated_robot(two_link, link_length_scale={"link9": 1.1})
    with pytest.raises(ConfigError, match="mass_scale.*must be finite and > 0"):
        estimated_robot(two_link, mass_scale=-1.0)
