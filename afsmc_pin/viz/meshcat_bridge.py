"""meshcat's server: bound to one address, gone with its parent, in step with its browsers.

``python -m afsmc_pin.viz.meshcat_bridge --host 127.0.0.1 --parent-pid PID`` runs meshcat's
ZMQ/websocket bridge with three changes: its web server listens on ``--host`` only (meshcat's
own listens on every interface, 0.0.0.0 and [::]); it exits as soon as the process
``--parent-pid`` is gone, so a killed viewer (SIGKILL included) leaves no server behind; and
it can tell whether the browsers have read what it sent them. Its ZMQ control socket always
stays on 127.0.0.1.

meshcat acknowledges a drawing command once it has handed it to the websockets, not once a
browser has read it. A browser that reads slowly (software WebGL on a busy machine) falls
behind by megabytes, held in the sockets' kernel buffers: the live view then shows a state
tens of seconds old, and the run's last frames only arrive long after the run has ended.
Two commands on the ZMQ socket, besides meshcat's, measure that with websocket pings: a
browser answers a ping (with a pong) once it has read every frame sent before it.

- ``ready``: ``yes`` if every browser has answered the last ping (it has read all but what
  was sent since), and then pings them again; ``no`` otherwise. The live view sends a frame
  only after a ``yes``, so a slow browser skips frames instead of falling behind.
- ``flush TIMEOUT``: pings every browser and answers once all have answered, or after
  TIMEOUT seconds: ``ok N`` (N browsers have read everything) or ``late K N`` (K of N had
  not).
"""

from __future__ import annotations

import argparse
import os
from typing import Any

import tornado.ioloop
import tornado.web
import tornado.websocket
from meshcat.servers.zmqserver import (
    VIEWER_HTML,
    VIEWER_ROOT,
    StaticFileHandlerNoCache,
    ZMQWebSocketBridge,
)
from meshcat.servers.zmqserver import WebSocketHandler as MeshcatWebSocketHandler

#: Interval of the check that the parent process is still alive [ms].
PARENT_CHECK_MS = 250
#: Interval at which ``flush`` looks whether every browser has answered [s].
FLUSH_POLL_S = 0.01


class BrowserSocket(MeshcatWebSocketHandler):
    """meshcat's websocket handler, counting the pings its browser has not answered yet."""

    unanswered = 0

    def open(self, *args: Any, **kwargs: Any) -> None:
        """Register with the bridge and send the scene (meshcat's handler)."""
        self.unanswered = 0
        super().open(*args, **kwargs)

    def send_ping(self) -> bool:
        """Ping the browser; False if its connection is closing."""
        try:
            self.ping(b"")
        except tornado.websocket.WebSocketClosedError:
            return False
        self.unanswered += 1
        return True

    def on_pong(self, data: bytes) -> None:
        """The browser has read every frame sent before the ping it answers."""
        self.unanswered = max(self.unanswered - 1, 0)

    def caught_up(self) -> bool:
        """Whether the browser has answered every ping (or its connection is gone)."""
        return self.unanswered == 0 or self.ws_connection is None


class LocalBridge(ZMQWebSocketBridge):
    """meshcat's bridge whose web server listens on ``listen_host`` only.

    Parameters
    ----------
    listen_host : address of the web server (``127.0.0.1``: this machine only).
    """

    web_url: str  # set by meshcat's constructor
    websocket_pool: set[BrowserSocket]

    def __init__(self, listen_host: str) -> None:
        self.listen_host = listen_host
        super().__init__(host="127.0.0.1")  # the ZMQ control socket: local only
        if listen_host not in ("127.0.0.1", "localhost"):
            self.web_url = self.web_url.replace("127.0.0.1", listen_host, 1)

    def make_app(self) -> Any:
        """Meshcat's tornado app with :class:`BrowserSocket`, ``listen`` bound to the host."""
        app: Any = tornado.web.Application(
            [
                (
                    r"/static/(.*)",
                    StaticFileHandlerNoCache,
                    {"path": VIEWER_ROOT, "default_filename": VIEWER_HTML},
                ),
                (r"/", BrowserSocket, {"bridge": self}),
            ]
        )
        listen = app.listen

        def listen_on_host(port: int, **kwargs: Any) -> Any:
            return listen(port, address=self.listen_host, **kwargs)

        app.listen = listen_on_host
        return app

    def handle_zmq(self, frames: list[bytes]) -> None:
        """Meshcat's commands, and ``ready`` and ``flush`` (see the module's docstring)."""
        command = frames[0].decode("utf-8")
        if command == "ready":
            ready = all(socket.caught_up() for socket in self.websocket_pool)
            if ready:
                for socket in list(self.websocket_pool):
                    socket.send_ping()
            self.zmq_socket.send(b"yes" if ready else b"no")
        elif command.startswith("flush"):
            self._flush(float(command.split()[1]) if " " in command else 0.0)
        else:
            super().handle_zmq(frames)

    def _flush(self, timeout: float) -> None:
        sockets = [socket for socket in self.websocket_pool if socket.send_ping()]
        deadline = self.ioloop.time() + timeout

        def answer_when_read() -> None:
            late = [socket for socket in sockets if not socket.caught_up()]
            if late and self.ioloop.time() < deadline:
                self.ioloop.call_later(FLUSH_POLL_S, answer_when_read)
                return
            reply = f"late {len(late)} {len(sockets)}" if late else f"ok {len(sockets)}"
            # Through the stream, not the socket: a reply sent later from a callback on
            # the socket itself leaves the stream deaf to the next command (meshcat's
            # send_image answers the same way).
            self.zmq_stream.send(reply.encode("utf-8"))

        answer_when_read()


def main() -> None:
    """Run the bridge until the parent process exits (or SIGTERM)."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--parent-pid", type=int, required=True)
    args = parser.parse_args()
    bridge = LocalBridge(args.host)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)

    def exit_if_orphaned() -> None:
        if os.getppid() != args.parent_pid:
            os._exit(0)

    tornado.ioloop.PeriodicCallback(exit_if_orphaned, PARENT_CHECK_MS).start()
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
