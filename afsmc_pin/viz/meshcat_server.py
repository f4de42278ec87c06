"""Start and stop meshcat's local server (zmq + websocket on 127.0.0.1 unless exposed)."""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
from collections.abc import Iterator

import meshcat

from afsmc_pin.exceptions import AfsmcError

#: Address the viewer's web server listens on by default: this machine only.
DEFAULT_HOST = "127.0.0.1"
#: Lines the server may print before its URLs (meshcat prints one per port it cannot take).
MAX_START_LINES = 100


class ViewerError(AfsmcError):
    """The meshcat server could not be started."""


def start_viewer(host: str = DEFAULT_HOST) -> meshcat.Visualizer:
    """A visualizer with its own meshcat server process (:mod:`afsmc_pin.viz.meshcat_bridge`).

    Parameters
    ----------
    host : address the web server listens on: ``127.0.0.1`` (default) serves this machine
        only; ``0.0.0.0`` exposes the viewer to the network (anyone who reaches the port
        sees the scene).

    The server stops on :func:`stop_viewer`, and by itself once this process is gone
    (killed included).
    """
    command = [sys.executable, "-u", "-m", "afsmc_pin.viz.meshcat_bridge"]
    command += ["--host", host, "--parent-pid", str(os.getpid())]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert process.stdout is not None  # noqa: S101 (stdout=PIPE)
    urls: dict[str, str] = {}
    output: list[str] = []
    while "web_url" not in urls:
        line = process.stdout.readline()
        if not line:
            process.wait()
            raise ViewerError(
                f"cannot start the meshcat server on {host}: {''.join(output[-5:]).strip()}"
            )
        output.append(line)
        if len(output) > MAX_START_LINES:  # meshcat tries port after port when it cannot bind
            process.kill()
            process.wait()
            raise ViewerError(f"cannot start the meshcat server on {host}: {output[-1].strip()}")
        key, sep, value = line.strip().partition("=")
        if sep and key in ("zmq_url", "web_url"):
            urls[key] = value
    quiet = io.StringIO()
    try:
        with contextlib.redirect_stdout(quiet):
            viewer = meshcat.Visualizer(zmq_url=urls["zmq_url"])
    except (RuntimeError, OSError) as error:
        process.kill()
        raise ViewerError(f"cannot connect to the meshcat server: {error}") from None
    viewer.window.server_proc = process
    viewer.window.web_url = urls["web_url"]
    return viewer


def stop_viewer(viewer: meshcat.Visualizer) -> None:
    """Stop the server process :func:`start_viewer` started."""
    process = getattr(viewer.window, "server_proc", None)
    viewer.window.zmq_socket.close(linger=0)
    if process is not None and process.poll() is None:
        process.kill()
        process.wait()


@contextlib.contextmanager
def meshcat_viewer(host: str = DEFAULT_HOST) -> Iterator[meshcat.Visualizer]:
    """A visualizer whose server lives for the ``with`` block (see :func:`start_viewer`)."""
    viewer = start_viewer(host)
    try:
        yield viewer
    finally:
        stop_viewer(viewer)
