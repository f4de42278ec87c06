"""Estimated robot models: the controller's belief, derived from a URDF with wrong lengths/masses.

A real controller never has the plant's exact model. Here the estimated model is built by
editing the plant URDF with yourdfpy: every joint origin is scaled by the length factor of
its parent link (so link lengths L̂ = factor·L), every centre of mass by its own link's
factor, and masses and rotational inertias by a mass factor.
"""

from __future__ import annotations

import io
import warnings
from collections.abc import Mapping

import numpy as np

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.robot.inertial_check import InertialWarning
from afsmc_pin.robot.robot_model import RobotModel, RobotSource

Scale = float | Mapping[str, float]


def _factors(scale: Scale, links: list[str], key: str) -> dict[str, float]:
    """Expand a scalar or per-link mapping of factors into one factor per link."""
    if isinstance(scale, Mapping):
        unknown = sorted(set(scale) - set(links))
        if unknown:
            raise ConfigError(
                key, f"links {unknown} are not in the URDF (links: {', '.join(links)})"
            )
        factors = {link: float(scale.get(link, 1.0)) for link in links}
    else:
        factors = dict.fromkeys(links, float(scale))
    for link, factor in factors.items():
        if not (np.isfinite(factor) and factor > 0):
            raise ConfigError(key, f"factor {factor} for link '{link}' must be finite and > 0")
    return factors


def scale_urdf(xml: str, link_length_scale: Scale = 1.0, mass_scale: Scale = 1.0) -> str:
    """Return URDF text with scaled link lengths and masses.

    Parameters
    ----------
    xml : URDF document.
    link_length_scale : factor on every link's length [-], or a mapping link name → factor.
    mass_scale : factor on every link's mass and rotational inertia [-], or a mapping.
    """
    # Imported here: yourdfpy imports trimesh (1-3 s of CPU), which every process importing
    # afsmc_pin.robot paid, the suite's subprocesses and dask workers included.
    import yourdfpy

    urdf = yourdfpy.URDF.load(
        io.BytesIO(xml.encode()),
        build_scene_graph=False,
        build_collision_scene_graph=False,
        load_meshes=False,
        load_collision_meshes=False,
    )
    links = [link.name for link in urdf.robot.links]
    length = _factors(link_length_scale, links, "estimates.robot.link_length_scale")
    mass = _factors(mass_scale, links, "estimates.robot.mass_scale")
    for joint in urdf.robot.joints:
        if joint.origin is not None:
            joint.origin = joint.origin.copy()
            joint.origin[:3, 3] *= length[joint.parent]
    for link in urdf.robot.links:
        if link.inertial is None:
            continue
        if link.inertial.origin is not None:
            link.inertial.origin = link.inertial.origin.copy()
            link.inertial.origin[:3, 3] *= length[link.name]
        if link.inertial.mass is not None:
            link.inertial.mass *= mass[link.name]
        if link.inertial.inertia is not None:
            link.inertial.inertia = link.inertial.inertia * mass[link.name]
    return urdf.write_xml_string().decode()


def estimated_robot(
    robot: RobotModel, link_length_scale: Scale = 1.0, mass_scale: Scale = 1.0
) -> RobotModel:
    """The controller's estimated model of ``robot`` with scaled lengths and masses.

    Parameters
    ----------
    robot : the true robot.
    link_length_scale : factor on link lengths [-] (scalar or per link).
    mass_scale : factor on masses [-] (scalar or per link).
    """
    xml = scale_urdf(robot.urdf_xml, link_length_scale, mass_scale)
    source = RobotSource(None, robot.source.package_dirs, robot.source.example_robot_data)
    with warnings.catch_warnings():  # the plant's URDF, scaled: its problems were reported
        warnings.simplefilter("ignore", InertialWarning)
        return RobotModel.from_urdf_string(xml, source, np.array(robot.model.gravity.linear))
