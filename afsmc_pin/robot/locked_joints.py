"""Lock joints of a URDF (a gripper's fingers, say): each becomes a fixed joint at a position.

Editing the URDF text, rather than only reducing the Pinocchio model, keeps every consumer
of :attr:`RobotModel.urdf_xml` consistent: estimated models (scaled with yourdfpy), the
meshcat scene and the run's config all see the same n joints.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from afsmc_pin.exceptions import ConfigError

KEY = "robot.locked_joints"
_MOVABLE = ("revolute", "continuous", "prismatic")
_DROPPED_CHILDREN = ("axis", "limit", "dynamics", "mimic", "calibration", "safety_controller")


def _vector(element: ElementTree.Element | None, attribute: str, default: str) -> np.ndarray:
    text = default if element is None else element.get(attribute, default)
    return np.array([float(value) for value in text.split()])


def lock_joints(xml: str, locked: Mapping[str, float]) -> str:
    """URDF text with the joints of ``locked`` turned into fixed joints at the given positions.

    The fixed joint's origin is the old origin composed with the joint's motion at the
    locked position (a rotation about, or a translation along, its axis).

    Parameters
    ----------
    xml : URDF document.
    locked : joint name → position [rad or m].

    Raises
    ------
    ConfigError
        If a joint is not a movable joint of the URDF or the position is outside its limits.
    """
    root = ElementTree.fromstring(xml)
    # Only the robot's own <joint> elements: a <transmission> names its joint in a child
    # element also called <joint>, which is not a joint of the kinematic tree.
    joints = {str(joint.get("name")): joint for joint in root.findall("joint")}
    movable = [name for name, joint in joints.items() if joint.get("type") in _MOVABLE]
    if movable and set(movable) <= set(locked):
        raise ConfigError(KEY, f"locks every movable joint ({', '.join(movable)}): none left")
    for name, position in locked.items():
        if name not in movable:
            raise ConfigError(
                KEY, f"'{name}' is not a movable joint of the URDF (joints: {', '.join(movable)})"
            )
        joint = joints[name]
        limit = joint.find("limit")
        if limit is not None and joint.get("type") != "continuous":
            lower, upper = float(limit.get("lower", "0")), float(limit.get("upper", "0"))
            if not lower <= position <= upper:
                raise ConfigError(
                    KEY, f"{name} = {position} is outside its limits [{lower}, {upper}]"
                )
        origin_element = joint.find("origin")
        origin = pin.SE3(
            pin.rpy.rpyToMatrix(_vector(origin_element, "rpy", "0 0 0")),
            _vector(origin_element, "xyz", "0 0 0"),
        )
        axis = _vector(joint.find("axis"), "xyz", "1 0 0")
        axis = axis / np.linalg.norm(axis)
        if joint.get("type") == "prismatic":
            motion = pin.SE3(np.eye(3), position * axis)
        else:
            motion = pin.SE3(pin.AngleAxis(position, axis).matrix(), np.zeros(3))
        placement = origin * motion
        for child in list(joint):
            if child.tag in _DROPPED_CHILDREN or child.tag == "origin":
                joint.remove(child)
        new_origin = ElementTree.SubElement(joint, "origin")
        new_origin.set("xyz", " ".join(repr(float(value)) for value in placement.translation))
        new_origin.set(
            "rpy", " ".join(repr(float(value)) for value in pin.rpy.matrixToRpy(placement.rotation))
        )
        joint.set("type", "fixed")
    return ElementTree.tostring(root, encoding="unicode")


def locked_positions(locked: list[str] | Mapping[str, float]) -> dict[str, float]:
    """The ``robot.locked_joints`` option as name → position: a list locks each joint at 0."""
    if isinstance(locked, Mapping):
        return {str(name): float(value) for name, value in locked.items()}
    return dict.fromkeys((str(name) for name in locked), 0.0)
