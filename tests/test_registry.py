"""Plugin names: ``package.module:Class`` is checked before anything is imported."""

from __future__ import annotations

import shutil
import sys

import pytest
import yaml

from afsmc_pin.cli import main
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.geometry.surface import SURFACES
from afsmc_pin.registry import PluginImportRefused

MARKER_MODULE = "afsmc_test_marker_plugin"
MARKER_SOURCE = """
from pathlib import Path
Path(__file__).with_name("imported").write_text("the plugin's code ran")
from afsmc_pin.geometry.plane import Plane as MarkedPlane
"""


@pytest.fixture
def marker_plugin(tmp_path, monkeypatch):
    """An importable module that leaves a file ``imported`` beside itself when imported."""
    (tmp_path / f"{MARKER_MODULE}.py").write_text(MARKER_SOURCE)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path / "imported"
    sys.modules.pop(MARKER_MODULE, None)


@pytest.mark.parametrize(
    "name", [".plane:Plane", "..x:Y", "a..b:C", "a b:C", "a.b:", ":C", "a:b:c", "a.1b:C"]
)
def test_a_name_that_is_not_an_absolute_module_path_is_refused_before_importing(name):
    with pytest.raises(ConfigError, match="is not a plugin path") as error:
        SURFACES.get(name, "environment.surface.type")
    assert error.value.key == "environment.surface.type"


def test_a_refused_import_runs_no_code(marker_plugin):
    with pytest.raises(PluginImportRefused, match="--trust-plugins"):
        SURFACES.get(f"{MARKER_MODULE}:MarkedPlane", "environment.surface.type", False)
    assert not marker_plugin.exists() and MARKER_MODULE not in sys.modules
    assert SURFACES.get(f"{MARKER_MODULE}:MarkedPlane").__name__ == "Plane"
    assert marker_plugin.exists()  # allowed: the module was imported, its code ran


@pytest.fixture(scope="module")
def plugin_run(tmp_path_factory):
    """A 10 ms run whose config.yaml names the marker module as its surface class."""
    out = tmp_path_factory.mktemp("plugin") / "run"
    assert main(["run", "--set", "simulation.duration=0.01", "--quiet", "--no-plots",
                 "--out", str(out)]) == 3  # fmt: skip
    data = yaml.safe_load((out / "config.yaml").read_text())
    data["environment"]["surface"]["type"] = f"{MARKER_MODULE}:MarkedPlane"
    (out / "config.yaml").write_text(yaml.safe_dump(data))
    return out


def test_viz_of_a_run_directory_imports_its_plugins_only_when_trusted(
    plugin_run, marker_plugin, tmp_path, capsys
):
    run = tmp_path / "run"
    shutil.copytree(plugin_run, run)
    html = tmp_path / "replay.html"
    assert main(["viz", str(run), "--html", str(html)]) == 2
    err = capsys.readouterr().err
    assert "environment.surface.type: names the plugin" in err and "--trust-plugins" in err
    assert not marker_plugin.exists() and not html.exists()
    assert main(["viz", str(run), "--html", str(html), "--trust-plugins", "--fps", "5"]) == 0
    assert marker_plugin.exists() and html.stat().st_size > 0
