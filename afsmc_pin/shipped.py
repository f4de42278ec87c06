"""The configs and URDFs shipped in the package (package data, read with importlib.resources).

In a source checkout ``configs/`` and ``urdf/`` at the repository root are links to
``afsmc_pin/configs`` and ``afsmc_pin/urdf``, so ``afsmc-pin run configs/arms/ur5_wall.yaml``
works there, and ``afsmc-pin run arms/ur5_wall`` (a shipped config by name) anywhere.
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path
from typing import NamedTuple

from afsmc_pin.exceptions import ConfigError

#: The shipped experiment, sweep and study files (``paper/nominal.yaml``...).
SHIPPED_CONFIGS = Path(str(resources.files("afsmc_pin") / "configs"))
#: The shipped URDFs (the paper's 2-link arm, the planar 3-link arm).
SHIPPED_URDFS = Path(str(resources.files("afsmc_pin") / "urdf"))
#: The experiment ``afsmc-pin run`` runs when given none: the paper's nominal case.
DEFAULT_CONFIG = SHIPPED_CONFIGS / "paper" / "nominal.yaml"

#: A top-level ``description:`` line of a config file.
#: The top-level ``description:`` and its indented continuation lines (a plain scalar that
#: YAML folds into one line).
_DESCRIPTION = re.compile(r"^description:[ \t]*(.*(?:\n[ \t]+\S.*)*)", re.MULTILINE)
#: A line naming a file relative to the config (``urdf: ../../urdf/x.urdf``, ``base: a.yaml``).
_RELATIVE_FILE = re.compile(r"^(\s*(?:urdf|base):\s*)([^\s#{}\[\]]+)(.*)$", re.MULTILINE)


class ShippedConfig(NamedTuple):
    """One shipped config: its name (``arms/ur5_wall``), file and description line."""

    name: str
    path: Path
    description: str


def shipped_configs() -> list[ShippedConfig]:
    """Every shipped config, sorted by name."""
    found = []
    for path in sorted(SHIPPED_CONFIGS.rglob("*.yaml")):
        match = _DESCRIPTION.search(path.read_text(encoding="utf-8"))
        description = " ".join(match.group(1).split()).strip("'\"") if match else ""
        name = path.relative_to(SHIPPED_CONFIGS).with_suffix("").as_posix()
        found.append(ShippedConfig(name, path, description))
    return found


def find_config(value: str | Path) -> Path:
    """A config file: ``value`` if it is a file, else the shipped config of that name.

    ``arms/ur5_wall`` and ``arms/ur5_wall.yaml`` name ``afsmc_pin/configs/arms/ur5_wall.yaml``;
    a file of the same relative path in the working directory wins. Neither: a ConfigError.
    """
    path = Path(value).expanduser()
    if path.is_file():
        return path
    name = str(value).removesuffix(".yaml")
    shipped = SHIPPED_CONFIGS / f"{name}.yaml"
    if not path.is_absolute() and ".." not in Path(name).parts and shipped.is_file():
        return shipped
    raise ConfigError(
        "config",
        f"file '{value}' does not exist, and no shipped config is named '{name}' "
        "('afsmc-pin configs' lists them)",
    )


def copy_config(name: str, destination: Path) -> Path:
    """Copy a shipped config to ``destination`` (a file, or a directory to put it in).

    The files it names relative to itself (``robot.urdf``, ``base``) are rewritten to the
    shipped files' absolute paths, comments and layout kept, so the copy runs where it is.
    Returns the written file; an existing file is not overwritten (ConfigError).
    """
    source = find_config(name) if not Path(name).is_absolute() else Path(name)
    if not source.resolve().is_relative_to(SHIPPED_CONFIGS.resolve()):
        raise ConfigError("configs --copy", f"'{name}' is not a shipped config")
    target = destination / source.name if destination.is_dir() else destination
    if target.exists():
        raise ConfigError("configs --copy", f"'{target}' exists: give another destination")

    def absolute(match: re.Match[str]) -> str:
        value = Path(match.group(2))
        if value.is_absolute():
            return match.group(0)
        return f"{match.group(1)}{(source.parent / value).resolve()}{match.group(3)}"

    text = _RELATIVE_FILE.sub(absolute, source.read_text(encoding="utf-8"))
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(text, encoding="utf-8")
    return target
