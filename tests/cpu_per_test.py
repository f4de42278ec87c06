"""CPU time of each test, for measuring the suite (opt-in: not loaded by default).

``PYTHONPATH=$PWD:$PWD/tests CPU_PER_TEST=out.jsonl python -m pytest -p cpu_per_test -n 2``
appends one JSON line per test: its id, the xdist worker, the wall time and the CPU time
(user + system, from ``getrusage``) of the worker process (``self``) and of the children it
waited for during the test (``children``: subprocesses, Chromium when its fixture closes).
Setup and teardown are included, so a module fixture counts in its first test.
"""

from __future__ import annotations

import json
import os
import resource
import time
from collections.abc import Iterator

import pytest


def _cpu() -> tuple[float, float]:
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime, children.ru_utime + children.ru_stime


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item: pytest.Item) -> Iterator[None]:
    own, children = _cpu()
    start = time.perf_counter()
    yield
    own_after, children_after = _cpu()
    out = os.environ.get("CPU_PER_TEST")
    if out:
        row = {
            "id": item.nodeid,
            "worker": os.environ.get("PYTEST_XDIST_WORKER", "main"),
            "wall": time.perf_counter() - start,
            "self": own_after - own,
            "children": children_after - children,
        }
        with open(out, "a", encoding="utf-8") as stream:
            stream.write(json.dumps(row) + "\n")
