"""Drawing of contact surfaces in meshcat: plane, sphere and cylinder.

Unbounded surfaces are drawn as a patch sized to the scene: a plane as a thin square slab on
its material side, a cylinder as a segment of its axis around the scene's centre.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import meshcat
import meshcat.geometry as mg
import numpy as np

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.viz.camera import SceneExtent
from afsmc_pin.viz.shapes import rotation_aiming_y

SURFACE_COLOR = 0xB4BCC8
SURFACE_OPACITY = 0.6
#: Size of a drawn patch of an unbounded surface, in scene radii.
PATCH_SIZE = 2.5


class SurfacePatch(NamedTuple):
    """A meshcat geometry and where to put it.

    Attributes
    ----------
    geometry : the meshcat geometry.
    pose : its placement in the world, (4, 4).
    """

    geometry: mg.Geometry
    pose: np.ndarray


def _pose(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = rotation
    pose[:3, 3] = translation
    return pose


def _vector(surface: Surface, name: str) -> np.ndarray:
    if not hasattr(surface, name):
        raise ConfigError(
            "environment.surface",
            f"surface '{surface.registered_name}' has no attribute '{name}' to draw it with",
        )
    return np.asarray(getattr(surface, name), dtype=float)


def plane_patch(surface: Surface, extent: SceneExtent) -> SurfacePatch:
    """A square slab of the plane around the scene, its face on the plane."""
    point, normal = _vector(surface, "point"), _vector(surface, "normal")
    normal = normal / np.linalg.norm(normal)
    side = PATCH_SIZE * extent.radius
    thickness = 0.02 * extent.radius
    foot = extent.center - ((extent.center - point) @ normal) * normal
    center = foot - 0.5 * thickness * normal
    return SurfacePatch(mg.Box([side, thickness, side]), _pose(rotation_aiming_y(normal), center))


def sphere_patch(surface: Surface, extent: SceneExtent) -> SurfacePatch:
    """The whole sphere."""
    center, radius = _vector(surface, "center"), float(_vector(surface, "radius"))
    return SurfacePatch(mg.Sphere(radius), _pose(np.eye(3), center))


def cylinder_patch(surface: Surface, extent: SceneExtent) -> SurfacePatch:
    """A segment of the cylinder centred on the scene's projection onto its axis."""
    point, axis = _vector(surface, "point"), _vector(surface, "axis")
    radius = float(_vector(surface, "radius"))
    axis = axis / np.linalg.norm(axis)
    center = point + ((extent.center - point) @ axis) * axis
    height = PATCH_SIZE * extent.radius
    return SurfacePatch(mg.Cylinder(height, radius), _pose(rotation_aiming_y(axis), center))


#: Surface type name -> the function that draws it.
SURFACE_PATCHES: dict[str, Callable[[Surface, SceneExtent], SurfacePatch]] = {
    "plane": plane_patch,
    "sphere": sphere_patch,
    "cylinder": cylinder_patch,
}


def surface_patch(surface: Surface, extent: SceneExtent) -> SurfacePatch:
    """The drawing of ``surface``; a ConfigError names the drawable types for any other."""
    name = surface.registered_name or type(surface).__name__
    if name not in SURFACE_PATCHES:
        raise ConfigError(
            "environment.surface.type",
            f"the viewer cannot draw surface '{name}' (drawable: "
            f"{', '.join(sorted(SURFACE_PATCHES))})",
        )
    return SURFACE_PATCHES[name](surface, extent)


def draw_surface(node: meshcat.Visualizer, surface: Surface, extent: SceneExtent) -> None:
    """Draw ``surface`` at meshcat node ``node``, semi-transparent."""
    patch = surface_patch(surface, extent)
    material = mg.MeshPhongMaterial(color=SURFACE_COLOR, opacity=SURFACE_OPACITY, transparent=True)
    node.set_object(patch.geometry, material)
    node.set_transform(patch.pose)
