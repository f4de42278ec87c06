"""The meshcat server: local unless exposed, and gone with the process that started it."""

from __future__ import annotations

import base64
import os
import re
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import meshcat.geometry
import pytest

from afsmc_pin.viz.meshcat_server import (
    browsers_ready,
    flush_browsers,
    meshcat_viewer,
    stop_viewer,
)

pytestmark = pytest.mark.skipif(
    not Path("/proc/net/tcp").exists(), reason="reads the listening sockets from /proc"
)


def listening_addresses(port: int) -> set[str]:
    """IPv4 addresses (dotted) with a socket listening on ``port``, from /proc/net/tcp."""
    addresses = set()
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        local, state = line.split()[1], line.split()[3]
        address, port_hex = local.split(":")
        if state == "0A" and int(port_hex, 16) == port:  # 0A: LISTEN
            addresses.add(".".join(str(int(address[i : i + 2], 16)) for i in (6, 4, 2, 0)))
    return addresses


def _port(url: str) -> int:
    return int(re.search(r":(\d+)/", url).group(1))


def test_the_server_listens_on_localhost_only_by_default():
    with meshcat_viewer() as viewer:
        assert viewer.url().startswith("http://127.0.0.1:")
        assert listening_addresses(_port(viewer.url())) == {"127.0.0.1"}
        assert urllib.request.urlopen(viewer.url(), timeout=10).status == 200


def test_the_server_can_be_exposed_on_every_interface():
    with meshcat_viewer("0.0.0.0") as viewer:
        assert listening_addresses(_port(viewer.url())) == {"0.0.0.0"}


def test_a_killed_viz_leaves_no_server_running(two_link_run):
    process = subprocess.Popen(
        [sys.executable, "-m", "afsmc_pin.cli", "viz", str(two_link_run)],
        stdout=subprocess.PIPE,
        text=True,
    )
    url = re.search(r"(http://127\.0\.0\.1:\d+/static/)", process.stdout.readline()).group(1)
    assert urllib.request.urlopen(url, timeout=10).status == 200
    process.kill()  # SIGKILL: no finally block runs in the viewer
    process.wait()
    for _ in range(200):  # the server checks for its parent every 0.25 s
        if not listening_addresses(_port(url)):
            break
        time.sleep(0.05)
    assert not listening_addresses(_port(url))
    with pytest.raises(urllib.error.URLError):
        urllib.request.urlopen(url, timeout=5)


class RawBrowser:
    """A websocket client on a plain socket: it reads, and answers pings, only when told."""

    def __init__(self, url: str) -> None:
        self.socket = socket.create_connection(("127.0.0.1", _port(url)), timeout=10)
        key = base64.b64encode(os.urandom(16)).decode()
        self.socket.sendall(
            f"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
            "Sec-WebSocket-Version: 13\r\n\r\n".encode()
        )
        self.buffer = b""
        while b"\r\n\r\n" not in self.buffer:
            self.buffer += self.socket.recv(4096)
        head, self.buffer = self.buffer.split(b"\r\n\r\n", 1)
        assert b" 101 " in head.split(b"\r\n")[0]

    def _read(self, n: int) -> bytes:
        while len(self.buffer) < n:
            self.buffer += self.socket.recv(1 << 16)
        data, self.buffer = self.buffer[:n], self.buffer[n:]
        return data

    def read_until_ping(self) -> int:
        """Read frames up to the next ping, answer it; the number of data frames read."""
        frames = 0
        while True:
            first, second = self._read(2)
            length = second & 0x7F
            if length == 126:
                length = int.from_bytes(self._read(2), "big")
            elif length == 127:
                length = int.from_bytes(self._read(8), "big")
            payload = self._read(length)
            if first & 0x0F == 0x9:  # ping: answer with a masked pong of the same payload
                mask = os.urandom(4)
                masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
                self.socket.sendall(bytes([0x8A, 0x80 | len(payload)]) + mask + masked)
                return frames
            frames += 1


def test_the_viewer_knows_whether_its_browsers_have_read_what_it_sent(capsys):
    with meshcat_viewer() as viewer:
        assert browsers_ready(viewer)  # no browser: nothing to wait for
        assert flush_browsers(viewer, 1.0) == (0, 0)
        browser = RawBrowser(viewer.url())
        for _ in range(100):  # the server registers the websocket on its own time
            if flush_browsers(viewer, 0.05) == (1, 1):  # it has not read that ping
                break
        else:
            raise AssertionError("the server never saw the browser")
        browser.read_until_ping()
        viewer["box"].set_object(meshcat.geometry.Box([0.1, 0.1, 0.1]))
        viewer["box"].set_transform()
        for _ in range(100):  # the pong reaches the server on its own time
            if browsers_ready(viewer):  # read up to the ping: ready, and pinged again
                break
        else:
            raise AssertionError("the server never saw the pong")
        viewer["box"].set_transform()
        assert not browsers_ready(viewer)  # the new ping is not answered yet
        assert browser.read_until_ping() == 2  # the box and its transform came before it
        stop_viewer(viewer, flush_timeout=0.2)  # the browser reads no more: it is named
        assert "1 of 1 browser(s) had not received the last frames after 0.2 s" in (
            capsys.readouterr().err
        )
        browser.socket.close()
