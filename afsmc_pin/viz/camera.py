"""Framing: the part of the world worth showing, and a camera that looks at it.

The camera looks across the plane the robot moves in (the least-spread direction of its
frames' positions), from the free-space side of the contact surface and a little from above,
far enough for the whole scene to fit meshcat's 75° field of view.
"""

from __future__ import annotations

from typing import NamedTuple

import meshcat
import meshcat.transformations as tf
import numpy as np

#: Vertical field of view of meshcat's default camera [deg].
MESHCAT_FOV_DEG = 75.0


class SceneExtent(NamedTuple):
    """A sphere holding the interesting part of the scene.

    Attributes
    ----------
    center : world position [m], shape (3,).
    radius : [m], > 0.
    """

    center: np.ndarray
    radius: float

    @classmethod
    def around(cls, points: np.ndarray, minimum_radius: float = 0.1) -> SceneExtent:
        """A sphere around ``points`` (K, 3) [m].

        Its centre is the points' bounding-box centre, its radius the farthest point's
        distance (at least ``minimum_radius`` [m]).
        """
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        center = 0.5 * (points.min(axis=0) + points.max(axis=0))
        radius = float(np.max(np.linalg.norm(points - center, axis=1)))
        return cls(center, max(radius, minimum_radius))


def view_direction(points: np.ndarray, surface_normal: np.ndarray) -> np.ndarray:
    """Unit vector from the scene centre toward the camera, shape (3,).

    Parameters
    ----------
    points : positions the robot's frames pass through [m], shape (K, 3).
    surface_normal : outward unit normal of the contact surface at the contact point.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    spread = np.cov((points - points.mean(axis=0)).T) if len(points) > 1 else np.eye(3)
    _, vectors = np.linalg.eigh(np.atleast_2d(spread))
    across = vectors[:, 0]
    side = float(across @ surface_normal)
    if abs(side) > 1e-6:
        across = across * np.sign(side)
    elif across[1] > 0:
        across = -across  # a planar arm is seen from -y: x to the right, z up
    direction = across + 0.4 * np.asarray(surface_normal, dtype=float) + np.array([0, 0, 0.3])
    return direction / np.linalg.norm(direction)


def set_camera(viewer: meshcat.Visualizer, extent: SceneExtent, direction: np.ndarray) -> None:
    """Aim meshcat's default camera at ``extent`` from ``direction``.

    meshcat's orbit controls turn about the world origin of the page, so the drawing (and the
    grid and axes with it) is shifted by −centre: the scene centre sits at the page origin
    and orbiting turns about it.

    Parameters
    ----------
    viewer : the visualizer (its root node ``/meshcat`` holds the drawing).
    extent : what must be in view.
    direction : unit vector from the centre toward the camera.
    """
    shift = tf.translation_matrix(-np.asarray(extent.center, dtype=float))
    for node in (viewer, viewer["/Grid"], viewer["/Axes"]):
        node.set_transform(shift)
    distance = 1.3 * extent.radius / np.sin(np.radians(MESHCAT_FOV_DEG) / 2)
    offset = distance * np.asarray(direction, dtype=float)
    # The camera node is expressed in three.js's y-up axes: (x, z, -y) of the world.
    viewer["/Cameras/default/rotated/<object>"].set_property(
        "position", [float(offset[0]), float(offset[2]), float(-offset[1])]
    )
