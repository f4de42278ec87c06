"""Start and stop meshcat's local server (zmq + websocket on 127.0.0.1, nothing beyond)."""

from __future__ import annotations

import contextlib
import io
from collections.abc import Iterator

import meshcat

from afsmc_pin.exceptions import AfsmcError


class ViewerError(AfsmcError):
    """The meshcat server could not be started."""


def start_viewer() -> meshcat.Visualizer:
    """A visualizer with its own meshcat server process, listening on localhost.

    The server stops when this Python process exits (or on :func:`stop_viewer`).
    """
    quiet = io.StringIO()
    try:
        with contextlib.redirect_stdout(quiet):
            return meshcat.Visualizer()
    except (RuntimeError, OSError) as error:
        raise ViewerError(f"cannot start the meshcat server: {error} {quiet.getvalue()}") from None


def stop_viewer(viewer: meshcat.Visualizer) -> None:
    """Stop the server process :func:`start_viewer` started."""
    process = getattr(viewer.window, "server_proc", None)
    viewer.window.zmq_socket.close(linger=0)
    if process is not None and process.poll() is None:
        process.kill()
        process.wait()


@contextlib.contextmanager
def meshcat_viewer() -> Iterator[meshcat.Visualizer]:
    """A visualizer whose server lives for the ``with`` block."""
    viewer = start_viewer()
    try:
        yield viewer
    finally:
        stop_viewer(viewer)
