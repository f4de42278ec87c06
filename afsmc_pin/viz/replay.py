"""Replay of a logged run: the scene plus a meshcat animation time-synced with the log.

Keyframe k sits at the simulated time t_k of its log row; the clip's frame rate is the
frame rate times ``speed``, so one second of the clip is ``speed`` simulated seconds and the
replay plays at ``speed`` times real time (meshcat's "Animations" panel pauses, scrubs and
changes the time scale).
"""

from __future__ import annotations

from typing import NamedTuple

import meshcat
import numpy as np
from meshcat.animation import Animation

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.viz.event_marker import EventMarker
from afsmc_pin.viz.frames import DEFAULT_FPS, FrameSelection, select_frames
from afsmc_pin.viz.pose_sink import AnimationSink, LiveSink
from afsmc_pin.viz.run_data import RunData
from afsmc_pin.viz.scene import Scene, SceneState


class Replay(NamedTuple):
    """A run drawn in a viewer.

    Attributes
    ----------
    scene : the drawn scene.
    frames : the log rows shown, their times and the frame rate.
    speed : simulated seconds per second of playback.
    """

    scene: Scene
    frames: FrameSelection
    speed: float

    @property
    def clip_duration(self) -> float:
        """Length of the animation [s of playback]."""
        return float(self.frames.times[-1] - self.frames.times[0]) / self.speed


def check_speed(speed: float) -> float:
    """``speed`` if it is a finite number > 0, else a ConfigError naming ``--speed``."""
    if not (np.isfinite(speed) and speed > 0):
        raise ConfigError("--speed", f"playback speed must be > 0 (got {speed})")
    return float(speed)


def run_state(run: RunData, row: int) -> SceneState:
    """The scene state of log row ``row``."""
    return SceneState(
        run.q[row], run.position_world[row], run.desired_world[row], run.wrench[row],
        run.desired_force[row],
    )  # fmt: skip


def show_run(
    viewer: meshcat.Visualizer,
    run: RunData,
    fps: float = DEFAULT_FPS,
    speed: float = 1.0,
    play: bool = True,
    meshes: bool = True,
) -> Replay:
    """Draw ``run`` into ``viewer`` and give it the replay animation.

    Parameters
    ----------
    viewer : the visualizer.
    run : the loaded run.
    fps : frames per simulated second [1/s] (see :mod:`afsmc_pin.viz.frames`).
    speed : playback speed, simulated seconds per second [-], > 0.
    play : start playing as soon as a browser shows it.
    meshes : draw the URDF's visual meshes (False: joints and links as spheres and rods).
    """
    speed = check_speed(speed)
    frames = select_frames(run.t, fps)
    rows = frames.indices
    scene = Scene.framing(
        viewer,
        run.robot,
        run.surface,
        run.q[rows],
        np.vstack([run.desired_world[rows], run.position_world[rows]]),
        float(np.max(np.linalg.norm(run.wrench, axis=1))),
        run.config.robot.frame_name,
        run.config.robot.frame_type,
        meshes,
    )
    scene.draw_paths(run.desired_world[rows], run.position_world[rows])
    scene.place(LiveSink(viewer), run_state(run, int(rows[0])))
    events = run.meta.get("events") or []
    marker = EventMarker(viewer, events, scene.extent) if events else None  # scheduled events
    animation = Animation(default_framerate=frames.fps * speed)
    for row, time in zip(rows, frames.times, strict=True):
        key = (time - frames.times[0]) * frames.fps
        sink = AnimationSink(animation, viewer, float(key))
        scene.place(sink, run_state(run, int(row)))
        if marker is not None:
            marker.place(sink, float(time), run.position_world[row])
    viewer.set_animation(animation, play=play, repetitions=1)
    return Replay(scene, frames, speed)
