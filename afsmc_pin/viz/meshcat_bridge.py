"""meshcat's server, bound to one address and gone with the process that started it.

``python -m afsmc_pin.viz.meshcat_bridge --host 127.0.0.1 --parent-pid PID`` runs meshcat's
ZMQ/websocket bridge with two changes: its web server listens on ``--host`` only (meshcat's
own listens on every interface, 0.0.0.0 and [::]), and it exits as soon as the process
``--parent-pid`` is gone, so a killed viewer (SIGKILL included) leaves no server behind.
Its ZMQ control socket always stays on 127.0.0.1.
"""

from __future__ import annotations

import argparse
import os
from typing import Any

from meshcat.servers.zmqserver import ZMQWebSocketBridge

#: Interval of the check that the parent process is still alive [ms].
PARENT_CHECK_MS = 250


class LocalBridge(ZMQWebSocketBridge):
    """meshcat's bridge whose web server listens on ``listen_host`` only.

    Parameters
    ----------
    listen_host : address of the web server (``127.0.0.1``: this machine only).
    """

    web_url: str  # set by meshcat's constructor

    def __init__(self, listen_host: str) -> None:
        self.listen_host = listen_host
        super().__init__(host="127.0.0.1")  # the ZMQ control socket: local only
        if listen_host not in ("127.0.0.1", "localhost"):
            self.web_url = self.web_url.replace("127.0.0.1", listen_host, 1)

    def make_app(self) -> Any:
        """Meshcat's tornado app, with ``listen`` bound to :attr:`listen_host`."""
        app = super().make_app()
        listen = app.listen

        def listen_on_host(port: int, **kwargs: Any) -> Any:
            return listen(port, address=self.listen_host, **kwargs)

        app.listen = listen_on_host
        return app


def main() -> None:
    """Run the bridge until the parent process exits (or SIGTERM)."""
    import tornado.ioloop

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
