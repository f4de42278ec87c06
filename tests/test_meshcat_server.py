"""The meshcat server: local unless exposed, and gone with the process that started it."""

from __future__ import annotations

import re
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from afsmc_pin.viz.meshcat_server import meshcat_viewer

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
