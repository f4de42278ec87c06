"""Live view of a running simulation: the scene drawn once, then updated as rows are logged.

The simulator calls the view with every logged row (``Simulator.run(on_step=...)``). The view
sends a frame to meshcat at most ``fps`` times per wall-clock second (robot, tool frame,
force arrows, target marker), and only once the open browsers have read the frame before (a
browser that reads slowly skips frames instead of falling behind); it draws the whole
desired path before the run (on the surface for a path laid on it) and regrows the actual
one a few times per second, and, if a ``speed`` is given, sleeps so that simulated time
runs at ``speed`` times real time. Without a speed the simulation runs as fast as it can
and the view shows what it has reached.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import meshcat
import numpy as np

from afsmc_pin.experiments.runs.build import Experiment
from afsmc_pin.viz.frames import DEFAULT_FPS
from afsmc_pin.viz.meshcat_server import (
    DEFAULT_HOST,
    browsers_ready,
    start_viewer,
    stop_viewer,
)
from afsmc_pin.viz.pose_sink import LiveSink
from afsmc_pin.viz.replay import check_speed
from afsmc_pin.viz.run_data import desired_world_positions
from afsmc_pin.viz.scene import Scene, SceneState, desired_force_world

#: Wall-clock interval between redraws of the growing paths [s].
PATH_REDRAW_INTERVAL = 0.5
#: Smallest force the arrow is scaled for [N] (a run whose force reference is zero).
MIN_ARROW_FORCE = 1.0
#: Samples of the references per simulated second taken to draw the desired path.
REFERENCE_RATE = 50.0
#: Most samples of the desired path drawn before the run.
MAX_REFERENCE_SAMPLES = 6000


class LiveView:
    """Shows an experiment in meshcat while it runs.

    Parameters
    ----------
    viewer : the meshcat visualizer.
    experiment : the built experiment (its true robot and surface are drawn).
    speed : simulated seconds per wall-clock second, > 0, or None for as fast as possible.
    fps : most frames sent per wall-clock second [1/s].
    clock : wall clock [s] (``time.monotonic``); a test may give its own.
    sleep : how to wait [s] (``time.sleep``).
    """

    def __init__(
        self,
        viewer: meshcat.Visualizer,
        experiment: Experiment,
        speed: float | None = 1.0,
        fps: float = DEFAULT_FPS,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        self.speed = None if speed is None else check_speed(speed)
        self.frame_interval = 1.0 / float(fps)
        self.axes = tuple(experiment.task.axes)
        self._clock, self._sleep = clock, sleep
        start = experiment.plant.contact_state(experiment.q0, experiment.v0).position_world
        duration = experiment.config.simulation.duration
        count = int(min(max(duration * REFERENCE_RATE, 2), MAX_REFERENCE_SAMPLES))
        times = np.linspace(0.0, duration, count)
        samples = [experiment.references.sample(float(t)) for t in times]
        planned = desired_world_positions(
            np.array([position.value for _, position, _ in samples]),
            self.axes,
            np.tile(start, (len(times), 1)),
        )
        max_force = max(
            MIN_ARROW_FORCE, max(float(np.linalg.norm(force.value)) for force, _, _ in samples)
        )
        self.scene = Scene.framing(
            viewer,
            experiment.robot,
            experiment.contact_model.surface,
            experiment.q0[None, :],
            np.vstack([start, planned]),
            max_force,
            experiment.config.robot.frame_name,
            experiment.config.robot.frame_type,
        )
        self.surface = experiment.contact_model.surface
        #: the desired path over the whole run, world [m], (K, 3), drawn before the run
        self.planned = planned
        self.scene.draw_paths(planned, np.zeros((0, 3)))
        self._sink = LiveSink(viewer)
        self._actual: list[np.ndarray] = []
        self._started: float | None = None
        self._last_frame = -np.inf
        self._last_paths = -np.inf
        self._unshown: SceneState | None = None
        #: frames sent to meshcat so far
        self.frames_sent = 0
        #: frames not sent because a browser had not read the one before
        self.frames_skipped = 0

    def __call__(self, row: dict[str, Any]) -> None:
        """Take one logged row (``t``, ``q``, ``x_d``, ``position_world``, ``wrench``)."""
        now = self._clock()
        t = float(row["t"])
        if self._started is None:
            self._started = now - (0.0 if self.speed is None else t / self.speed)
        if self.speed is not None:
            lag = self._started + t / self.speed - now
            if lag > 0:
                self._sleep(lag)
                now = self._clock()
        position = np.array(row["position_world"], dtype=float)
        desired = desired_world_positions(
            np.asarray(row["x_d"], dtype=float)[None, :], self.axes, position[None, :]
        )[0]
        desired_force = desired_force_world(self.surface, position, row["F_d"])[0]
        state = SceneState(
            np.array(row["q"], dtype=float), position, desired, row["wrench"], desired_force
        )
        if now - self._last_frame < self.frame_interval:
            self._unshown = state
            return
        self._last_frame = now
        if not browsers_ready(self.scene.viewer):  # a browser is still reading: skip a frame
            self._unshown = state
            self.frames_skipped += 1
            return
        self._show(state)
        if now - self._last_paths >= PATH_REDRAW_INTERVAL:
            self._last_paths = now
            self.scene.draw_paths(None, np.array(self._actual))

    def _show(self, state: SceneState) -> None:
        self.scene.place(self._sink, state)
        self._unshown = None
        self._actual.append(state.position_world)
        self.frames_sent += 1

    def close(self) -> None:
        """:meth:`finish`, then stop the meshcat server the view draws into.

        :func:`~afsmc_pin.viz.meshcat_server.stop_viewer` first waits until the open browsers
        have read the last frame (or says on stderr which have not).
        """
        try:
            self.finish()
        finally:
            stop_viewer(self.scene.viewer)

    def finish(self) -> None:
        """Show the last row taken and the whole paths."""
        if self._unshown is not None:
            self._show(self._unshown)
        self.scene.draw_paths(None, np.array(self._actual))


def open_live_view(
    experiment: Experiment,
    speed: float | None,
    wait_for_enter: bool = False,
    host: str = DEFAULT_HOST,
) -> LiveView:
    """Start a meshcat server, draw ``experiment`` in it and print its URL.

    Parameters
    ----------
    experiment : the built experiment.
    speed : simulated seconds per wall-clock second, or None for as fast as possible.
    wait_for_enter : return only once Enter is pressed on stdin, so that the run can be
        watched from its start (a browser opened later shows the current state).
    host : address the meshcat server listens on (see :func:`start_viewer`).

    The server stops with :meth:`LiveView.close`.
    """
    viewer = start_viewer(host)
    try:
        view = LiveView(viewer, experiment, speed)
        pace = "as fast as possible" if speed is None else f"at {speed:g} x real time"
        print(f"live view at {viewer.url()} ({pace})", flush=True)
        if wait_for_enter:
            # The prompt is a whole line, so that a reader of stdout sees it at once.
            print("open it in a browser, then press Enter to start the run", flush=True)
            input()
    except BaseException:
        stop_viewer(viewer)
        raise
    return view
