"""``mypy afsmc_pin`` is clean (the settings are pyproject.toml's ``[tool.mypy]``).

The check runs in the suite so that a type error fails it like any other test. Its cost:
about 16 s of CPU on a cold cache (a fresh clone), under a second once ``.mypy_cache`` is
warm (measured with ``mypy --cache-dir EMPTY afsmc_pin``, then again).
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from afsmc_pin.experiments.config import PROJECT_ROOT


def test_mypy_finds_no_issue_in_the_package():
    pytest.importorskip("mypy", reason="mypy is in the 'test' extra: pip install -e '.[test]'")
    process = subprocess.run(
        [sys.executable, "-m", "mypy", "afsmc_pin"],
        cwd=PROJECT_ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert process.returncode == 0, process.stdout + process.stderr
    assert process.stdout.startswith("Success: no issues found"), process.stdout
