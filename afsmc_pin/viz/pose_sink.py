"""Where a frame's node poses go: straight to a meshcat viewer, or into an animation frame.

The scene computes every node pose once per frame and hands it to a sink, so the live view
and the recorded replay place things with the same code.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence

import meshcat
import numpy as np
from meshcat.animation import Animation


class PoseSink(ABC):
    """Receives node placements of one frame."""

    @abstractmethod
    def place(
        self,
        path: str,
        pose: np.ndarray,
        scale: Sequence[float] | np.ndarray,
        animate_scale: bool = False,
    ) -> None:
        """Put node ``path`` at the rigid ``pose`` (4, 4) with per-axis ``scale``.

        Parameters
        ----------
        path : meshcat node path.
        pose : homogeneous rigid transform, world frame [m].
        scale : scale along the node's local x, y, z.
        animate_scale : whether the scale changes over time (only then is it recorded in an
            animation; a constant scale is set once when the node is created).
        """


class LiveSink(PoseSink):
    """Sends placements to a meshcat viewer now.

    Parameters
    ----------
    viewer : the meshcat visualizer.
    """

    def __init__(self, viewer: meshcat.Visualizer) -> None:
        self.viewer = viewer

    def place(
        self,
        path: str,
        pose: np.ndarray,
        scale: Sequence[float] | np.ndarray,
        animate_scale: bool = False,
    ) -> None:
        """Set the node's transform (scale included)."""
        matrix = np.array(pose, dtype=float)
        matrix[:3, :3] = matrix[:3, :3] * np.asarray(scale, dtype=float)[None, :]
        self.viewer[path].set_transform(matrix)


class AnimationSink(PoseSink):
    """Records placements as the keyframe of one animation frame.

    Parameters
    ----------
    animation : the meshcat animation being built.
    viewer : the visualizer whose node paths the animation refers to.
    frame : the keyframe time, in frames of the animation's frame rate.
    """

    def __init__(self, animation: Animation, viewer: meshcat.Visualizer, frame: float) -> None:
        self.frame = animation.at_frame(viewer, frame)

    def place(
        self,
        path: str,
        pose: np.ndarray,
        scale: Sequence[float] | np.ndarray,
        animate_scale: bool = False,
    ) -> None:
        """Record position and orientation, and the scale if it is animated."""
        node = self.frame[path]
        node.set_transform(np.asarray(pose, dtype=float))
        if animate_scale:
            node.set_property("scale", "vector3", [float(s) for s in scale])
