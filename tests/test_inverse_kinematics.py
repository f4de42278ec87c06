"""Initial configuration by position IK: the ERRATA's touching start."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot import RobotState, solve_position_ik


def test_ik_reaches_the_wall_contact_point_with_elbow_up(two_link, two_link_task):
    q = solve_position_ik(two_link, two_link_task, np.array([0.61, 0.0]), np.array([-0.787, 1.574]))
    state = RobotState(two_link, two_link_task, q, np.zeros(2))
    np.testing.assert_allclose(state.x, [0.61, 0.0], atol=1e-12)
    np.testing.assert_allclose(q, [-0.78694, 1.57387], atol=1e-4)


def test_unreachable_target_is_a_config_error(two_link, two_link_task):
    with pytest.raises(ConfigError, match="initial.task_position: no configuration reaches"):
        solve_position_ik(two_link, two_link_task, np.array([2.0, 0.0]), np.zeros(2))


def test_ik_that_lands_outside_the_joint_limits_is_an_input_error(capsys):
    from afsmc_pin.cli import main

    assert main(["inspect", "--set", "initial.q=[3.1, -0.5]"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        "afsmc-pin: error: initial.task_position: IK from initial.q reaches the target with "
        "joint 'joint1' at -5.49625 outside its URDF limits [-3.1416, 3.1416]: give initial.q "
        "nearer a posture that reaches it within the limits"
    )
