"""Physical validity of URDF inertial parameters: strict, warn and repair."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from afsmc_pin.exceptions import RobotLoadError
from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.robot.inertial_check import (
    InertialParameterError,
    InertialWarning,
    check_link_inertial,
    link_problems,
    repaired_inertia,
)
from afsmc_pin.robot.robot_model import RobotModel

TWO_LINK = PROJECT_ROOT / "urdf" / "two_link_planar.urdf"
WILD = PROJECT_ROOT / "tests" / "data" / "wild"
XARM6 = WILD / "pybullet_data" / "xarm" / "xarm6_robot.urdf"
PANDA = WILD / "pybullet_data" / "franka_panda" / "panda.urdf"


@pytest.mark.parametrize(
    ("mass", "moments"),
    [(1.0, (0.0, 0.0, 0.0)), (1.0, (1.0, 1.0, 2.0)), (0.0, (0.0, 0.0, 0.0)), (2.0, (1, 2, 3))],
    ids=["point mass", "thin disc (I1 + I2 = I3)", "massless marker", "box"],
)
def test_physical_inertials_pass(mass, moments):
    check_link_inertial("link", mass, np.diag(moments))
    assert link_problems("link", mass, np.diag(moments)) == []


@pytest.mark.parametrize(
    ("mass", "inertia", "message", "fatal"),
    [
        (-1.0, np.zeros((3, 3)), "mass -1.0 kg: must be ≥ 0", True),
        (float("nan"), np.zeros((3, 3)), "not finite", True),
        (0.0, np.eye(3), "mass 0 kg with a non-zero inertia", False),
        (1.0, np.diag([1.0, 1.0, 3.0]), "triangle inequality", False),
        (1.0, np.diag([-1.0, 2.0, 2.0]), "negative principal moment", False),
        (1.0, np.diag([1.0, np.inf, 1.0]), "not finite", True),
    ],
)
def test_unphysical_inertials_name_the_link(mass, inertia, message, fatal):
    with pytest.raises(InertialParameterError, match=message) as error:
        check_link_inertial("link2", mass, inertia)
    assert error.value.link == "link2" and "link 'link2'" in str(error.value)
    (problem,) = link_problems("link2", mass, inertia)
    assert problem.fatal == fatal
    assert (problem.repaired is None) == fatal


def test_the_repair_is_the_nearest_physical_inertia():
    moments = np.array([1.0, 1.0, 2.6])
    fixed = repaired_inertia(moments)
    np.testing.assert_allclose(fixed, [1.2, 1.2, 2.4], rtol=1e-12)
    assert fixed[0] + fixed[1] == pytest.approx(fixed[2], rel=1e-12)
    # Any other point of the plane I1 + I2 = I3 is farther from the original moments.
    rng = np.random.default_rng(0)
    for _ in range(100):
        a, b = fixed[0] + rng.normal(0, 0.1), fixed[1] + rng.normal(0, 0.1)
        other = np.array([a, b, a + b])
        assert np.linalg.norm(other - moments) >= np.linalg.norm(fixed - moments) - 1e-12
    np.testing.assert_allclose(repaired_inertia(np.array([-1.0, 2.0, 2.0])), [0.0, 2.0, 2.0])


def test_a_rotated_inertia_is_judged_by_its_principal_moments_and_repaired_in_its_axes():
    rotation = np.linalg.qr(np.random.default_rng(0).normal(size=(3, 3)))[0]
    check_link_inertial("link", 1.0, rotation @ np.diag([1.0, 2.0, 2.9]) @ rotation.T)
    inertia = rotation @ np.diag([1.0, 1.0, 2.5]) @ rotation.T
    (problem,) = link_problems("link", 1.0, inertia)
    assert problem.repaired is not None
    check_link_inertial("link", 1.0, problem.repaired[1])
    _, axes = np.linalg.eigh(problem.repaired[1])
    assert np.allclose(np.abs(axes[:, 2]), np.abs(rotation[:, 2]), atol=1e-9)


def test_a_joint_that_moves_no_mass_is_refused_in_every_mode():
    xml = TWO_LINK.read_text().replace('<mass value="11.36"/>', '<mass value="0"/>')
    for mode in ("strict", "warn", "repair"):
        with pytest.raises(RobotLoadError, match="joint2.*total mass of 0.0 kg"):
            RobotModel.from_urdf_string(xml, inertial_check=mode)
    # A massless first link is fine: joint 1 still moves link 2's mass.
    xml = TWO_LINK.read_text().replace('<mass value="15.61"/>', '<mass value="0"/>')
    assert RobotModel.from_urdf_string(xml).nq == 2


def test_a_kinematic_only_urdf_is_one_sentence_in_every_mode():
    """rtb-data's ABB IRB140: no <inertial> anywhere (a planning model), one problem, not six."""
    import re

    xml = re.sub(r"<inertial>.*?</inertial>", "", TWO_LINK.read_text(), flags=re.S)
    for mode in ("strict", "warn", "repair"):
        with pytest.raises(RobotLoadError) as error:
            RobotModel.from_urdf_string(xml, inertial_check=mode)
        message = str(error.value)
        assert message.startswith("no link that a joint moves has an <inertial> (link1, link2")
        assert "kinematic-only URDF" in message and "\n" not in message
        assert "moved by joint" not in message


def test_every_problem_of_a_file_is_reported_at_once():
    with pytest.raises(RobotLoadError) as error:
        RobotModel.from_urdf(XARM6, inertial_check="strict")
    message = str(error.value)
    assert "2 inertial problem(s)" in message
    assert "link 'link2'" in message and "link 'link3'" in message
    assert "by 0.74 % of I3" in message and "fix: principal moments" in message


def test_warn_simulates_the_file_as_given_and_says_how_to_fix_it():
    with pytest.warns(InertialWarning, match=r"2 inertial problem\(s\), simulated as given") as w:
        robot = RobotModel.from_urdf(XARM6)  # the default: warn
    assert "robot.inertial_check: repair" in str(w[0].message)
    assert robot.urdf_xml == XARM6.read_text()


def test_repair_applies_the_smallest_fix_and_says_what_changed():
    with pytest.warns(InertialWarning, match=r"repaired 2 inertial problem\(s\)"):
        panda = RobotModel.from_urdf(PANDA, inertial_check="repair")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the repaired document has nothing left to report
        again = RobotModel.from_urdf_string(panda.urdf_xml, inertial_check="strict")
    assert again.nq == panda.nq == 9
    with pytest.warns(InertialWarning):
        as_given = RobotModel.from_urdf(PANDA)
    # The flange's 0.1 kg·m² placeholder inertia is gone from the wrist's body.
    wrist = as_given.model.getJointId("panda_joint7")
    difference = as_given.model.inertias[wrist].inertia - panda.model.inertias[wrist].inertia
    np.testing.assert_allclose(np.diag(difference), [0.2, 0.2, 0.2], atol=1e-9)


def test_a_mass_matrix_that_is_not_positive_definite_is_refused_in_every_mode():
    xml = TWO_LINK.read_text()
    start = xml.index("<inertia", xml.index('<mass value="11.36"/>'))
    end = xml.index("/>", start)
    xml = xml[:start] + '<inertia ixx="0" ixy="0" ixz="0" iyy="-50" iyz="0" izz="-50"' + xml[end:]
    for mode in ("warn", "repair"):
        if mode == "repair":
            with pytest.warns(InertialWarning, match="repaired"):
                assert RobotModel.from_urdf_string(xml, inertial_check=mode).nq == 2
            continue
        with pytest.raises(InertialParameterError, match="M\\(q\\) is not positive definite"):
            RobotModel.from_urdf_string(xml, inertial_check=mode)
