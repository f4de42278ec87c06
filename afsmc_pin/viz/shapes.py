"""Geometry helpers: tubes along polylines (paths) and rotations that aim an axis.

WebGL draws lines one pixel wide whatever width is asked, so paths are drawn as thin tubes.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class TubeMesh(NamedTuple):
    """Triangle mesh of a tube.

    Attributes
    ----------
    vertices : vertex positions [m], shape (V, 3).
    faces : vertex indices of each triangle, shape (F, 3).
    """

    vertices: np.ndarray
    faces: np.ndarray


def _perpendicular(vector: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to the unit ``vector``."""
    helper = np.eye(3)[int(np.argmin(np.abs(vector)))]
    side = np.cross(vector, helper)
    return side / np.linalg.norm(side)


def distinct_points(points: np.ndarray, tolerance: float = 1e-9) -> np.ndarray:
    """``points`` without the ones closer than ``tolerance`` [m] to the previous kept one."""
    points = np.asarray(points, dtype=float)
    if len(points) == 0:
        return points.reshape(0, 3)
    kept = [points[0]]
    for point in points[1:]:
        if np.linalg.norm(point - kept[-1]) > tolerance:
            kept.append(point)
    return np.array(kept)


def tube_mesh(points: np.ndarray, radius: float, sides: int = 8) -> TubeMesh | None:
    """A tube of ``radius`` [m] along the polyline ``points`` (K, 3); None if it has no length.

    The cross-section frame is carried along by parallel transport, so the tube does not
    twist.
    """
    points = distinct_points(points)
    if len(points) < 2:
        return None
    tangents = np.gradient(points, axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    normal = _perpendicular(tangents[0])
    angles = 2.0 * np.pi * np.arange(sides) / sides
    rings = []
    for tangent in tangents:
        normal = normal - (normal @ tangent) * tangent
        length = np.linalg.norm(normal)
        normal = normal / length if length > 1e-9 else _perpendicular(tangent)
        binormal = np.cross(tangent, normal)
        rings.append(np.outer(np.cos(angles), normal) + np.outer(np.sin(angles), binormal))
    vertices = (points[:, None, :] + radius * np.array(rings)).reshape(-1, 3)
    ring = np.arange(len(points) - 1)[:, None] * sides
    side = np.arange(sides)[None, :]
    a, b = ring + side, ring + (side + 1) % sides
    c, d = a + sides, b + sides
    faces = np.concatenate(
        [np.stack([a, b, d], axis=-1), np.stack([a, d, c], axis=-1)], axis=1
    ).reshape(-1, 3)
    return TubeMesh(vertices, faces)


def rotation_aiming_y(direction: np.ndarray) -> np.ndarray:
    """A rotation matrix (3, 3) whose second column is the unit ``direction``.

    Local y is the axis of three.js's cylinders, so this aims a cylinder along ``direction``.
    """
    y = np.asarray(direction, dtype=float)
    y = y / np.linalg.norm(y)
    x = _perpendicular(y)
    return np.column_stack([x, y, np.cross(x, y)])
