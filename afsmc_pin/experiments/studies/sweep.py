"""Sweeps: one experiment run many times with config keys changed, in parallel worker processes.

A sweep file is a YAML mapping (every key is checked; an unknown key is an error)::

    name: fig6_stiffness                 # results directory name (default: the file's stem)
    description: k̂ from 0.5k to 2k
    base: nominal.yaml                   # the experiment file, relative to this file
    overrides:                           # applied to every case (dotted keys)
      simulation.duration: 10.0
    cases:                               # an explicit list of cases (optional)
      - {controller.K_P0: 100, controller.K_I0: 100}
      - {controller.K_P0: 150, controller.K_I0: 100}
    grid:                                # a cartesian product (optional)
      estimates.stiffness_scale: [0.5, 1.0, 1.5, 2.0]
      sensing.force_rate: [model, filtered_derivative]

The cases are every entry of ``cases`` (one empty case if there is none) combined with every
point of ``grid`` (product in the order the keys are written, the last key varying fastest).
A key may name a whole section (``controller: {type: smc1, ...}``) to replace it. Each case's
config is validated before anything runs, so a misspelled key stops the sweep at once.

:func:`~afsmc_pin.experiments.studies.sweep_runner.run_sweep` runs the cases (results ordered
by case, whatever the order they finish in; each by
:func:`~afsmc_pin.experiments.studies.sweep_case.run_case`) and collects a
:class:`~afsmc_pin.experiments.studies.sweep_table.SweepTable`: one row per case with its
overrides, its status and its metrics. A case that diverges or loses contact is a row with
that status, not an error.
"""

from __future__ import annotations

import copy
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import pydantic
import yaml

from afsmc_pin.controllers.controller import CONTROLLERS
from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import (
    ExperimentConfig,
    check_output_name,
    parse_config,
    parse_override,
    set_dotted,
)
from afsmc_pin.experiments.runs.build import controller_section
from afsmc_pin.experiments.safe_yaml import read_yaml
from afsmc_pin.shipped import find_config
from afsmc_pin.validation import StrictModel, validate

#: Most cases of a sweep (explicit cases × grid points), counted before any is made.
MAX_CASES = 100_000


class SweepFile(StrictModel):
    """Schema of a sweep YAML file (see the module docstring)."""

    name: str | None = None
    description: str = ""
    base: str
    overrides: dict[str, Any] = {}
    grid: dict[str, list[Any]] = {}
    cases: list[dict[str, Any]] = []

    @pydantic.field_validator("grid")
    @classmethod
    def _non_empty_axes(cls, grid: dict[str, list[Any]]) -> dict[str, list[Any]]:
        for key, values in grid.items():
            if not values:
                raise ValueError(f"grid key '{key}' has no values")
        return grid

    @pydantic.field_validator("name")
    @classmethod
    def _safe_name(cls, value: str | None) -> str | None:
        return None if value is None else check_output_name(value)


@dataclass(frozen=True)
class SweepCase:
    """One case of a sweep.

    Attributes
    ----------
    index : position in the sweep (0-based); results are ordered by it.
    overrides : the dotted keys this case sets on top of the sweep's common overrides.
    """

    index: int
    overrides: dict[str, Any]

    @property
    def label(self) -> str:
        """``key=value, key=value`` (``base`` for a case that changes nothing)."""
        if not self.overrides:
            return "base"
        return ", ".join(f"{key}={_short(value)}" for key, value in self.overrides.items())

    @property
    def directory(self) -> str:
        """Name of the case's results directory inside the sweep's: ``case_000``..."""
        return f"case_{self.index:03d}"


@dataclass(frozen=True)
class Sweep:
    """An experiment file and the cases to run it with.

    Parameters
    ----------
    base_config_path : the experiment YAML file every case starts from.
    grid : dotted key -> values; every combination is a case (product, last key fastest).
    cases : explicit cases, each a mapping of dotted keys to values; combined with the grid.
    overrides : dotted key -> value applied to every case (before the case's own).
    name : results directory name.
    description : one line saying what the sweep studies.

    Raises
    ------
    ConfigError
        If the base file is missing or malformed, or any case's config is invalid (the key
        is prefixed with the case, e.g. ``case 3: controller.K_P0``).
    """

    base_config_path: Path
    grid: Mapping[str, Sequence[Any]] = field(default_factory=dict)
    cases: Sequence[Mapping[str, Any]] = ()
    overrides: Mapping[str, Any] = field(default_factory=dict)
    name: str = "sweep"
    description: str = ""

    def __post_init__(self) -> None:
        # Own copies: the caller's mappings may change after the sweep is made.
        object.__setattr__(self, "base_config_path", Path(self.base_config_path).resolve())
        object.__setattr__(self, "grid", {k: list(v) for k, v in dict(self.grid).items()})
        object.__setattr__(self, "cases", [dict(case) for case in self.cases])
        object.__setattr__(self, "overrides", copy.deepcopy(dict(self.overrides)))
        for key, values in self.grid.items():
            if not values:
                raise ConfigError(f"grid.{key}", "has no values")
        count = max(len(self.cases), 1) * math.prod(len(values) for values in self.grid.values())
        if count > MAX_CASES:
            raise ConfigError(
                "sweep", f"has {count} cases (cases × grid points): at most {MAX_CASES} run"
            )
        try:
            check_output_name(self.name)  # the results directory runs/sweeps/NAME stays inside
        except ValueError as error:
            raise ConfigError("sweep.name", str(error)) from None
        self._base_data()  # a missing base file fails here, not in a worker
        for case in self.expand():
            self.case_config(case)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_yaml(cls, path: str | Path, extra_overrides: Sequence[str] = ()) -> Sweep:
        """Load a sweep file; ``extra_overrides`` (``dotted.key=value``) apply to every case.

        The extra overrides come after the file's ``overrides`` and before each case's own,
        so a case still sets what it sweeps.
        """
        path = find_config(path)
        spec = validate(SweepFile, read_yaml(path), "sweep")
        overrides = dict(spec.overrides)
        overrides.update(parse_override(text) for text in extra_overrides)
        base = Path(spec.base).expanduser()
        base = base if base.is_absolute() else path.resolve().parent / base
        if not base.is_file():
            raise ConfigError(
                "sweep.base", f"file '{spec.base}' does not exist (looked for '{base}')"
            )
        return cls(
            base,
            grid=spec.grid,
            cases=spec.cases,
            overrides=overrides,
            name=spec.name or path.stem,
            description=spec.description,
        )

    def with_overrides(self, overrides: Mapping[str, Any]) -> Sweep:
        """Return the same sweep with more common overrides (applied after the existing ones)."""
        merged = {**self.overrides, **overrides}
        return Sweep(
            self.base_config_path, self.grid, self.cases, merged, self.name, self.description
        )

    # ------------------------------------------------------------------ cases
    def expand(self) -> list[SweepCase]:
        """Every case, in order: each explicit case combined with every grid point."""
        keys = list(self.grid)
        products = itertools.product(*self.grid.values())
        points = [dict(zip(keys, values, strict=True)) for values in products]
        explicit = self.cases or [{}]
        combined = [{**case, **point} for case in explicit for point in points]
        return [SweepCase(index, overrides) for index, overrides in enumerate(combined)]

    def case_data(self, case: SweepCase) -> dict[str, Any]:
        """Return the case's config mapping: base file, common overrides, then the case's own."""
        data = self._base_data()
        for key, value in itertools.chain(self.overrides.items(), case.overrides.items()):
            _set(data, key, value)
        return data

    def case_config(self, case: SweepCase) -> ExperimentConfig:
        """Validate the case's config and its controller's parameters; an error names the case."""
        try:
            config = parse_config(self.case_data(case))
            section = controller_section(config)
            controller_class = CONTROLLERS.get(str(section.pop("type")), "controller.type")
            validate(controller_class.Params, section, "controller")
            return config
        except ConfigError as error:
            key = f"case {case.index} ({case.label}): {error.key}"
            raise ConfigError(key, error.message) from None

    def _base_data(self) -> dict[str, Any]:
        return copy.deepcopy(self._base_file_data)

    @cached_property
    def _base_file_data(self) -> dict[str, Any]:
        """The base file, read once (a Monte Carlo study has thousands of cases)."""
        return read_yaml(self.base_config_path)

    @property
    def base_dir(self) -> Path:
        """Directory relative paths in the base file are resolved against."""
        return self.base_config_path.parent

    def to_yaml(self) -> str:
        """Write the sweep as a sweep file (base path absolute)."""
        data = {
            "name": self.name,
            "description": self.description,
            "base": str(self.base_config_path),
            "overrides": self.overrides,
            "grid": self.grid,
            "cases": self.cases,
        }
        return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)


# ---------------------------------------------------------------------- helpers
def _set(data: dict[str, Any], key: str, value: Any) -> None:
    if not isinstance(key, str) or not key or any(not part for part in key.split(".")):
        raise ConfigError("sweep", f"'{key}' is not a dotted config key")
    set_dotted(data, key, copy.deepcopy(value))


def _short(value: Any) -> str:
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {_short(v)}" for k, v in value.items()) + "}"
    return f"{value:g}" if isinstance(value, float) else str(value)
