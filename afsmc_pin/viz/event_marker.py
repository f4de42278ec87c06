"""A marker of scheduled events in the replay: a ring at the tool while an event acts."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import meshcat
import meshcat.geometry as mg
import numpy as np

from afsmc_pin.viz.camera import SceneExtent
from afsmc_pin.viz.pose_sink import PoseSink
from afsmc_pin.viz.scene import HIDDEN_LENGTH, ROOT

EVENT_NODE = f"{ROOT}/event"
EVENT_COLOR = 0xFFB000
#: An event is shown for at least this long [s of simulated time], so that a 10 ms gap
#: stays visible at 30 frames per second.
MIN_SHOWN = 0.2


class EventMarker:
    """A sphere around the task frame, shown while a logged event is active.

    Parameters
    ----------
    viewer : the meshcat visualizer.
    events : the records of ``meta['events']`` (``start``, ``end`` [s] or None).
    extent : the scene extent (sizes the marker).
    """

    def __init__(
        self, viewer: meshcat.Visualizer, events: Sequence[dict[str, Any]], extent: SceneExtent
    ) -> None:
        self.intervals = [
            (float(e["start"]), float(e["start"]) + MIN_SHOWN if e.get("end") is None
             else max(float(e["end"]), float(e["start"]) + MIN_SHOWN))
            for e in events
        ]  # fmt: skip
        viewer[EVENT_NODE].set_object(
            mg.Sphere(0.06 * extent.radius),
            mg.MeshPhongMaterial(color=EVENT_COLOR, opacity=0.5, transparent=True),
        )

    def shown(self, t: float) -> bool:
        """Whether an event is shown at simulated time ``t`` [s]."""
        return any(start <= t < end for start, end in self.intervals)

    def place(self, sink: PoseSink, t: float, position_world: np.ndarray) -> None:
        """Put the marker at the task frame, full size while an event is shown, else hidden."""
        pose = np.eye(4)
        pose[:3, 3] = np.asarray(position_world, dtype=float)
        scale = 1.0 if self.shown(t) else HIDDEN_LENGTH
        sink.place(EVENT_NODE, pose, (scale, scale, scale), animate_scale=True)
