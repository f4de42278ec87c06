"""``docs/developer/adding_a_controller.md``, followed to the letter.

The guide's module is saved as ``gravity_force.py`` in an empty directory, its command is run
there, and the run does what the guide says it does. ``tests/plugins/gravity_force.py`` is
the same text (the other tests may import it).
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys

import numpy as np
import yaml

from afsmc_pin.experiments import load_config, run_experiment
from afsmc_pin.experiments.config import PROJECT_ROOT

GUIDE = PROJECT_ROOT / "docs" / "developer" / "adding_a_controller.md"
PLUGIN = PROJECT_ROOT / "tests" / "plugins" / "gravity_force.py"


def _blocks(language: str) -> list[str]:
    text = GUIDE.read_text(encoding="utf-8")
    return re.findall(rf"^```{language}\n(.*?)^```$", text, flags=re.MULTILINE | re.DOTALL)


def test_the_guide_s_module_is_the_tested_plugin():
    assert _blocks("python")[0] == PLUGIN.read_text(encoding="utf-8")


def test_the_guide_s_controller_runs_from_the_command_it_gives(tmp_path):
    (tmp_path / "gravity_force.py").write_text(_blocks("python")[0], encoding="utf-8")
    (command,) = _blocks("console")
    words = shlex.split(command.removeprefix("$ ").strip())
    assert words[:2] == ["PYTHONPATH=.", "afsmc-pin"]
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join([".", str(PROJECT_ROOT)])}
    process = subprocess.run(
        [sys.executable, "-m", "afsmc_pin.cli", *words[2:]], cwd=tmp_path, env=environment,
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    out = tmp_path / "gravity_force_run"
    assert (out / "log.npz").is_file(), process.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    # What the guide says: F settles at F_d = 20 N (20.0004 N at 2 s), and the task is
    # missed for the tangential position only (the law does not move along the wall).
    assert abs(metrics["force_final_N"] - 20.0) < 0.01
    assert metrics["task"] == "missed"
    assert all("tangential position" in reason for reason in metrics["task_reasons"])
    assert "tangential position error reached 0.43" in process.stderr


def test_the_guide_s_controller_runs_from_a_yaml_section_through_run_experiment(monkeypatch):
    monkeypatch.syspath_prepend(str(PLUGIN.parent))
    (section,) = _blocks("yaml")
    controller = yaml.safe_load(section)["controller"]
    overrides = [f"controller={json.dumps(controller)}", "simulation.duration=1"]
    config, base_dir = load_config("paper/nominal", overrides)
    result = run_experiment(config, base_dir, plots=False)
    assert result.meta["controller"] == "gravity_force:GravityForce"
    assert result.status == "completed"
    assert abs(result.arrays["F"][-1, 0] - 20.0) < 0.05
    np.testing.assert_array_equal(result.arrays["ctrl_x_hat"][0], result.arrays["x"][0])
