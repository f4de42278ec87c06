"""Physical validity of URDF inertial parameters."""

from __future__ import annotations

import numpy as np
import pytest

from afsmc_pin.exceptions import RobotLoadError
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.robot.inertial_check import InertialParameterError, check_link_inertial
from afsmc_pin.robot.robot_model import RobotModel

TWO_LINK = PROJECT_ROOT / "urdf" / "two_link_planar.urdf"


@pytest.mark.parametrize(
    ("mass", "moments"),
    [(1.0, (0.0, 0.0, 0.0)), (1.0, (1.0, 1.0, 2.0)), (0.0, (0.0, 0.0, 0.0)), (2.0, (1, 2, 3))],
    ids=["point mass", "thin disc (I1 + I2 = I3)", "massless marker", "box"],
)
def test_physical_inertials_pass(mass, moments):
    check_link_inertial("link", mass, np.diag(moments))


@pytest.mark.parametrize(
    ("mass", "inertia", "message"),
    [
        (-1.0, np.zeros((3, 3)), "mass -1.0 kg: must be finite and ≥ 0"),
        (float("nan"), np.zeros((3, 3)), "must be finite"),
        (0.0, np.eye(3), "mass 0 kg with a non-zero inertia"),
        (1.0, np.diag([1.0, 1.0, 3.0]), "triangle inequality"),
        (1.0, np.diag([-1.0, 2.0, 2.0]), "negative principal moment"),
        (1.0, np.diag([1.0, np.inf, 1.0]), "non-finite"),
    ],
)
def test_unphysical_inertials_name_the_link(mass, inertia, message):
    with pytest.raises(InertialParameterError, match=message) as error:
        check_link_inertial("link2", mass, inertia)
    assert error.value.link == "link2" and "URDF link 'link2'" in str(error.value)


def test_a_rotated_inertia_is_judged_by_its_principal_moments():
    rotation = np.linalg.qr(np.random.default_rng(0).normal(size=(3, 3)))[0]
    check_link_inertial("link", 1.0, rotation @ np.diag([1.0, 2.0, 2.9]) @ rotation.T)
    with pytest.raises(InertialParameterError, match="triangle"):
        check_link_inertial("link", 1.0, rotation @ np.diag([1.0, 1.0, 2.5]) @ rotation.T)


def test_a_joint_that_moves_no_mass_is_refused_by_the_robot_model():
    xml = TWO_LINK.read_text().replace('<mass value="11.36"/>', '<mass value="0"/>')
    with pytest.raises(RobotLoadError, match="joint2.*total mass of 0.0 kg"):
        RobotModel.from_urdf_string(xml)
    # A massless first link is fine: joint 1 still moves link 2's mass.
    xml = TWO_LINK.read_text().replace('<mass value="15.61"/>', '<mass value="0"/>')
    assert RobotModel.from_urdf_string(xml).nq == 2
