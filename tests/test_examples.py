"""The examples run as scripts."""

from __future__ import annotations

import subprocess
import sys

from afsmc_pin.experiments.config import PROJECT_ROOT


def test_nominal_two_link_example_runs_and_plots(tmp_path):
    script = PROJECT_ROOT / "examples" / "nominal_two_link.py"
    out = tmp_path / "plot.png"
    process = subprocess.run(
        [sys.executable, str(script), "--duration", "0.3", "--out", str(out)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert process.returncode == 0, process.stderr
    assert process.stdout.startswith("completed: F(end) = ")
    assert out.stat().st_size > 1000
