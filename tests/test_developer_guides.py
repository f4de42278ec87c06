"""The developer guides' examples run as written: each ``# file: NAME.py`` block of
``docs/developer/*.md`` is written to a directory on ``sys.path`` and used from a config.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments import load_config, run_experiment

GUIDES = Path(__file__).resolve().parents[1] / "docs" / "developer"
#: A fenced Python block whose first line names the file it is.
BLOCK = re.compile(r"```python\n# file: (\w+\.py)\n(.*?)```", re.DOTALL)


def guide_modules(guide: str) -> dict[str, str]:
    """File name → source of every ``# file:`` block of one guide."""
    return {name: code for name, code in BLOCK.findall((GUIDES / guide).read_text("utf-8"))}


@pytest.fixture
def guide_path(tmp_path: Path) -> Iterator[Path]:
    """A directory on ``sys.path`` for the guides' modules (removed afterwards)."""
    sys.path.insert(0, str(tmp_path))
    yield tmp_path
    sys.path.remove(str(tmp_path))
    for name in ("coated_wall", "lagged_plant", "secant_stiffness"):
        sys.modules.pop(name, None)


def write_modules(guide: str, directory: Path) -> None:
    modules = guide_modules(guide)
    assert modules, f"{guide} has no '# file:' block"
    for name, code in modules.items():
        (directory / name).write_text(code, encoding="utf-8")


def run(overrides: list[str], duration: float) -> dict[str, np.ndarray]:
    config, base_dir = load_config(None, [f"simulation.duration={duration}", *overrides])
    result = run_experiment(config, base_dir, plots=False)
    assert result.meta["status"] == "completed", result.meta["message"]
    return result.arrays


COATING = (
    "{type: 'coated_wall:CoatedWall', stiffness: 5000, substrate_stiffness: 50000, depth: 0.002"
)


def test_the_contact_law_plugin_runs_its_law(guide_path: Path) -> None:
    write_modules("adding_a_contact_law.md", guide_path)
    from coated_wall import CoatedWall  # type: ignore[import-not-found]

    for friction in ("", ", friction: {coulomb: 0.3, viscous: 2.0}"):
        arrays = run([f"environment.contact={COATING}{friction}}}"], 1.0)
        penetration = float(arrays["penetration"][-1])
        assert penetration > 0.002  # through the coating, into the substrate
        law = CoatedWall(None, 5000.0, 50000.0, 0.002).normal_force(penetration, 0.0)
        assert float(np.linalg.norm(arrays["F"][-1])) == pytest.approx(law, rel=1e-9)
        assert abs(float(arrays["F"][-1, 0]) - 20.0) < 2.0
    with pytest.raises(ConfigError, match=r"environment\.contact.*depth"):
        run([f"environment.contact={COATING.replace('0.002', '-1')}}}"], 0.1)


def test_the_plant_plugin_lags_the_torque(guide_path: Path) -> None:
    write_modules("adding_a_plant.md", guide_path)
    import lagged_plant  # type: ignore[import-not-found]

    plugin = ["simulation.plant=lagged_plant:LaggedActuatorPlant"]
    plain = run([], 0.3)
    lagged = run(plugin, 0.3)
    assert not np.array_equal(plain["q"], lagged["q"])  # the lag changes the motion
    lagged_plant.LaggedActuatorPlant.TIME_CONSTANT = 0.0
    try:
        instant = run(plugin, 0.3)
    finally:
        lagged_plant.LaggedActuatorPlant.TIME_CONSTANT = 5e-3
    np.testing.assert_array_equal(instant["q"], plain["q"])


def test_the_estimator_plugin_learns_the_stiffness(guide_path: Path) -> None:
    write_modules("adding_an_estimator.md", guide_path)
    arrays = run(
        [
            "estimates.stiffness_scale=2.0",
            "estimates.online={type: 'secant_stiffness:SecantStiffness', gain: 0.01}",
        ],
        2.0,
    )
    stiffness = arrays["est_stiffness"]
    assert stiffness[0] == pytest.approx(2.0e4)
    assert stiffness[-1] == pytest.approx(1.0e4, rel=0.02)
