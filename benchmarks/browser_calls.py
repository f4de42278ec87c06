"""pytest plugin: the time of each DevTools call per test, and Chromium's CPU (opt-in).

Chromium's processes are not children pytest waits for, so neither ``/usr/bin/time`` per
test nor ``tests/cpu_per_test.py`` counts their CPU. This wraps ``HeadlessChromium.call``,
sums its time per method (``Runtime.evaluate`` split by what the expression does), reads the
CPU of every process in the browsers' sessions from ``/proc`` before and after each test, and
appends one JSON line per test to ``$BROWSER_CALLS``::

    PYTHONPATH=$PWD:$PWD/tests:$PWD/benchmarks BROWSER_CALLS=calls.jsonl \\
        python -m pytest -n 0 -p no:cacheprovider -p browser_calls tests/test_viz_browser.py
"""

from __future__ import annotations

import collections
import json
import os
import time
from typing import Any

import pytest

from afsmc_pin.viz import browser

_calls: dict[str, list[float]] = collections.defaultdict(lambda: [0, 0.0])
_sessions: set[int] = set()
_call = browser.HeadlessChromium.call


def _kind(method: str, params: dict[str, Any] | None) -> str:
    if method != "Runtime.evaluate":
        return method
    expression = (params or {}).get("expression", "")
    for word, kind in (
        ("reduce(", "object count (loading)"),
        ("project(", "pixel_of"),
        ("set_property", "set_visible"),
        ("seek(", "show_time"),
        ("render()", "draw"),
    ):
        if word in expression:
            return f"evaluate: {kind}"
    return "evaluate: other"


def _timed_call(self: Any, method: str, params: dict[str, Any] | None = None) -> Any:
    _sessions.add(self._process.pid)  # the browser leads its own session
    start = time.perf_counter()
    try:
        return _call(self, method, params)
    finally:
        entry = _calls[_kind(method, params)]
        entry[0] += 1
        entry[1] += time.perf_counter() - start


browser.HeadlessChromium.call = _timed_call  # type: ignore[method-assign]


def _browser_cpu() -> float:
    ticks, total = os.sysconf("SC_CLK_TCK"), 0.0
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) in _sessions:  # session id; utime and stime follow
            total += (int(fields[11]) + int(fields[12])) / ticks
    return total


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item: pytest.Item):
    _calls.clear()
    cpu, start = _browser_cpu(), time.perf_counter()
    yield
    record = {
        "id": item.nodeid,
        "wall": time.perf_counter() - start,
        "browser_cpu": _browser_cpu() - cpu,  # of the processes alive at the end
        "calls": {kind: [int(n), round(s, 3)] for kind, (n, s) in _calls.items()},
    }
    with open(os.environ["BROWSER_CALLS"], "a") as stream:
        stream.write(json.dumps(record) + "\n")
