"""Physical validity of a URDF's inertial parameters, checked before a model is used.

A zero, negative or NaN mass, or an inertia that no rigid body can have, is an input error:
left in, it shows up much later as a "divergence" (a singular or indefinite M(q)).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

from afsmc_pin.exceptions import RobotLoadError

#: Relative tolerance of the semi-definiteness and triangle-inequality checks.
INERTIA_TOLERANCE = 1e-9
_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


class InertialParameterError(RobotLoadError):
    """A link's mass or inertia is not physical.

    Parameters
    ----------
    link : URDF link name (or the moving body's joint).
    message : what is wrong and what is allowed.
    """

    def __init__(self, link: str, message: str) -> None:
        self.link = link
        super().__init__(f"URDF link '{link}': {message}")


def check_link_inertial(link: str, mass: float, inertia: np.ndarray) -> None:
    """Check one link's ``mass`` [kg] and rotational ``inertia`` about its COM [kg·m²], (3, 3).

    Allowed: a finite mass ≥ 0 (0 only for a massless marker link: zero inertia too), and a
    finite symmetric inertia that is positive semi-definite (a point mass has zero inertia)
    whose principal moments satisfy the triangle inequality I1 + I2 ≥ I3.

    Raises
    ------
    InertialParameterError
        Naming the link and the offending value.
    """
    if not math.isfinite(mass) or mass < 0:
        raise InertialParameterError(link, f"mass {mass} kg: must be finite and ≥ 0")
    if not np.all(np.isfinite(inertia)):
        raise InertialParameterError(link, f"inertia {inertia.tolist()} has non-finite entries")
    moments = np.linalg.eigvalsh(inertia)
    scale = max(float(np.max(np.abs(moments))), 1e-300)
    if mass == 0 and scale > 1e-300:
        raise InertialParameterError(
            link, f"mass 0 kg with a non-zero inertia {moments.tolist()} kg·m²: not physical"
        )
    if moments[0] < -INERTIA_TOLERANCE * scale:
        raise InertialParameterError(
            link,
            f"inertia has a negative principal moment {moments[0]:.6g} kg·m² (principal "
            f"moments {moments.tolist()}): it must be positive semi-definite",
        )
    if moments[0] + moments[1] < moments[2] - INERTIA_TOLERANCE * scale:
        raise InertialParameterError(
            link,
            f"principal moments {moments.tolist()} kg·m² violate the triangle inequality "
            "I1 + I2 ≥ I3 (no rigid body has them)",
        )


def _number(element: ET.Element, name: str, link: str) -> float:
    text = element.get(name, "0")
    try:
        return float(text)
    except ValueError:
        raise InertialParameterError(
            link, f"{element.tag} {name}='{text}' is not a number"
        ) from None


def check_urdf_xml(urdf_xml: str) -> ET.Element:
    """The parsed URDF document; :class:`RobotLoadError` (one line) if it is not XML.

    Checked before Pinocchio parses it: Pinocchio's parser prints its own errors on stderr.
    """
    try:
        return ET.fromstring(urdf_xml)
    except ET.ParseError as error:
        raise RobotLoadError(f"the URDF is not valid XML: {error}") from None


def check_inertial_parameters(urdf_xml: str, model: pin.Model) -> None:
    """Check the inertial block of every link a joint moves, and that every moving body has mass.

    Links fixed to the world (a base, an antenna on it) never enter M(q): they are not
    checked (example-robot-data's TIAGo has a base link with a slightly indefinite inertia).

    Parameters
    ----------
    urdf_xml : the URDF document (links are named in the errors).
    model : the Pinocchio model built from it: the links each joint moves (its subtree)
        must have a total mass > 0, else M(q) is singular.

    Raises
    ------
    InertialParameterError
        For the first link or body that is not physical.
    """
    root = check_urdf_xml(urdf_xml)
    moved = {
        frame.name
        for frame in model.frames
        if frame.type == pin.FrameType.BODY and frame.parentJoint != 0
    }
    for link in root.iter("link"):
        inertial = link.find("inertial")
        name = link.get("name", "?")
        if inertial is None or name not in moved:
            continue
        mass_element = inertial.find("mass")
        mass = 0.0 if mass_element is None else _number(mass_element, "value", name)
        inertia_element = inertial.find("inertia")
        values = (
            [0.0] * 6
            if inertia_element is None
            else [_number(inertia_element, key, name) for key in _INERTIA_KEYS]
        )
        ixx, ixy, ixz, iyy, iyz, izz = values
        inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        check_link_inertial(name, mass, inertia)
    for joint_id in range(1, model.njoints):
        mass = sum(float(model.inertias[child].mass) for child in model.subtrees[joint_id])
        if not mass > 0:
            raise InertialParameterError(
                f"moved by joint {model.names[joint_id]}",
                f"the links this joint moves have a total mass of {mass} kg: must be > 0 "
                "(else M(q) is singular; a massless gripper finger can be locked with "
                "robot.locked_joints)",
            )
