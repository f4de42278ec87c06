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
#: Longest wait, when the viewer stops, for the browsers to read the frames sent so far [s].
FLUSH_TIMEOUT = 10.0
#: Extra wait for the server's answer beyond a flush's own timeout [s] (a busy machine).
REPLY_MARGIN = 5.0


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


def _ask(viewer: meshcat.Visualizer, command: str, timeout: float) -> str | None:
    """The server's answer to ``command``, or None if it gave none within ``timeout`` [s]."""
    socket = viewer.window.zmq_socket
    socket.send(command.encode("utf-8"))
    if not socket.poll(int(timeout * 1000)):
        return None
    return str(socket.recv().decode("utf-8"))


def browsers_ready(viewer: meshcat.Visualizer, timeout: float = 60.0) -> bool:
    """Whether every open browser has read what was sent before the last call answered True.

    A live view sends its next frame only then, so that a browser that reads slowly skips
    frames rather than falling behind (see :mod:`afsmc_pin.viz.meshcat_bridge`). True if no
    browser is open, or if the server is not :mod:`~afsmc_pin.viz.meshcat_bridge` (meshcat's
    own answers ``error: unrecognized comand``).
    """
    answer = _ask(viewer, "ready", timeout)
    if answer is None:
        raise ViewerError(f"the meshcat server did not answer within {timeout:g} s")
    return answer != "no"


def flush_browsers(viewer: meshcat.Visualizer, timeout: float = FLUSH_TIMEOUT) -> tuple[int, int]:
    """Wait until every open browser has read all that was sent, at most ``timeout`` [s].

    Returns (browsers that had not, browsers open); (0, 0) if the server did not answer or
    is not :mod:`~afsmc_pin.viz.meshcat_bridge`.
    """
    answer = _ask(viewer, f"flush {timeout:g}", timeout + REPLY_MARGIN)
    words = (answer or "").split()
    if len(words) == 2 and words[0] == "ok":
        return 0, int(words[1])
    if len(words) == 3 and words[0] == "late":
        return int(words[1]), int(words[2])
    return 0, 0


def stop_viewer(viewer: meshcat.Visualizer, flush_timeout: float = FLUSH_TIMEOUT) -> None:
    """Stop the server process :func:`start_viewer` started.

    First it waits, up to ``flush_timeout`` seconds, until every open browser has read all
    the server sent (:func:`flush_browsers`): the server acknowledges a drawing command
    before a browser has read it, and a browser on a busy machine may still be megabytes
    behind, the run's last frames among them. A browser still behind then is reported on
    stderr.
    """
    process = getattr(viewer.window, "server_proc", None)
    if process is not None and process.poll() is None and flush_timeout > 0:
        late, browsers = flush_browsers(viewer, flush_timeout)
        if late:
            print(
                f"warning: viewer: {late} of {browsers} browser(s) had not received the last "
                f"frames after {flush_timeout:g} s; stopping the viewer anyway (the page may "
                "show an earlier state)",
                file=sys.stderr,
                flush=True,
            )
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
