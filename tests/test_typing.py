"""``mypy afsmc_pin`` is clean (the settings are pyproject.toml's ``[tool.mypy]``).

The check runs in the suite so that a type error fails it like any other test. Its cost:
about 24 s of CPU on a cold cache, under a second on a warm one (measured with ``mypy
--cache-dir EMPTY afsmc_pin``, then again). The cache is the user's, beside the kernels'
(``~/.cache/afsmc_pin/mypy``; ``$NUMBA_CACHE_DIR/mypy`` when that is set), not the clone's
``.mypy_cache``: a fresh clone of a tree this machine has checked costs under a second too
(0.6 s of CPU, measured with the cache of /work/main checking another worktree). mypy
checks each module's cached result against its file's path, size, time and hash, so a cache
written from another clone or an older commit only saves work.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from afsmc_pin.compiled import cache_root
from afsmc_pin.experiments.config import PROJECT_ROOT


def test_mypy_finds_no_issue_in_the_package():
    pytest.importorskip("mypy", reason="mypy is in the 'test' extra: pip install -e '.[test]'")
    cache = cache_root().parent / "mypy"
    process = subprocess.run(
        [sys.executable, "-m", "mypy", "--cache-dir", str(cache), "afsmc_pin"],
        cwd=PROJECT_ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert process.returncode == 0, process.stdout + process.stderr
    assert process.stdout.startswith("Success: no issues found"), process.stdout
