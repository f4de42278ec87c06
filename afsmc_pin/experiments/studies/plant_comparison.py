"""One experiment on several plants: Pinocchio, MuJoCo with the project's contact, MuJoCo's own.

Everything but the plant is the same (controller, estimates, references, sensing), so the
differences in the metrics are what the physics engine and its contact make of the run.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.config import load_config, parse_override
from afsmc_pin.experiments.reports.markdown import markdown_table
from afsmc_pin.experiments.runs.run import run_experiment

#: plant variant label → the overrides that select it
PLANT_VARIANTS: dict[str, tuple[str, ...]] = {
    "pinocchio": ("simulation.plant=pinocchio",),
    "mujoco/model": ("simulation.plant=mujoco", "simulation.mujoco.contact=model"),
    "mujoco/native": ("simulation.plant=mujoco", "simulation.mujoco.contact=native"),
}
_TRANSLATIONS = ("x", "y", "z")


class PlantComparisonRow(NamedTuple):
    """The metrics of one experiment on one plant.

    Attributes
    ----------
    experiment : config name.
    plant : plant variant label (see :data:`PLANT_VARIANTS`).
    status : how the run ended.
    metrics : the run's metrics (``metrics.json``).
    force_difference_percent : max |F − F_reference| over the run, in % of max |F_d|, against
        the first plant of the comparison (0 for that plant itself).
    """

    experiment: str
    plant: str
    status: str
    metrics: dict[str, Any]
    force_difference_percent: float


def tangential_error_m(metrics: dict[str, Any]) -> float | None:
    """Largest tangential position error after 3 s over the translational task axes [m]."""
    errors = metrics["position_max_abs_error_after_3s_m"]
    values = [errors[axis] for axis in _TRANSLATIONS if errors.get(axis) is not None]
    return max(values) if values else None


def check_overrides(overrides: Sequence[str], plants: Sequence[str]) -> None:
    """Refuse an override that a plant variant would set again (it would be ignored).

    ``--set simulation.plant=...`` (or ``simulation.mujoco.contact``, or a whole
    ``simulation`` mapping that names them) is what ``--plants`` chooses: silently replaced,
    it would look like a working option.

    Raises
    ------
    ConfigError
        Naming the override and the plants that set it.
    """
    for text in overrides:
        key, value = parse_override(text)
        for plant in plants:
            for variant_key in (item.partition("=")[0] for item in PLANT_VARIANTS[plant]):
                inside = variant_key.startswith(key + ".")
                if key == variant_key or (inside and _sets(value, variant_key[len(key) + 1 :])):
                    raise ConfigError(
                        "--set",
                        f"'{text}' sets {variant_key}, which --plants chooses for each run "
                        f"(plant '{plant}'); choose the plants with --plants "
                        f"({', '.join(PLANT_VARIANTS)})",
                    )


def _sets(value: Any, dotted: str) -> bool:
    """Whether the mapping ``value`` holds the dotted key ``dotted``."""
    node = value
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def compare_plants(
    configs: Sequence[str | Path | None],
    overrides: Sequence[str] = (),
    plants: Sequence[str] = tuple(PLANT_VARIANTS),
) -> list[PlantComparisonRow]:
    """Run every config on every plant variant.

    Parameters
    ----------
    configs : experiment YAML files (None: the paper's nominal case).
    overrides : ``KEY=VALUE`` applied to every run before the plant's own.
    plants : plant variant labels, the first one the reference of the force difference.
    """
    unknown = [plant for plant in plants if plant not in PLANT_VARIANTS]
    if unknown or not plants:
        raise ConfigError("--plants", f"unknown {unknown} (known: {', '.join(PLANT_VARIANTS)})")
    check_overrides(overrides, plants)
    rows = []
    for path in configs:
        reference: np.ndarray | None = None
        for plant in plants:
            config, base_dir = load_config(path, [*overrides, *PLANT_VARIANTS[plant]])
            result = run_experiment(config, base_dir, None, plots=False)
            force, desired = result.arrays["F"][:, 0], result.arrays["F_d"][:, 0]
            if reference is None:
                reference = force
            n = min(len(force), len(reference))
            scale = float(np.max(np.abs(desired))) or 1.0
            difference = float(np.max(np.abs(force[:n] - reference[:n]))) / scale * 100.0
            rows.append(
                PlantComparisonRow(config.name, plant, result.status, result.metrics, difference)
            )
    return rows


def _cell(value: float | None, form: str) -> str:
    return "—" if value is None else format(value, form)


def plant_comparison_table(rows: Sequence[PlantComparisonRow]) -> list[str]:
    """The markdown table of :func:`compare_plants`."""
    header = ("experiment", "plant", "status", "overshoot [%]", "settling [s]",
              "steady |F − F_d| [N]", "final F [N]", "tangential error [mm]",
              "max |ΔF| vs first [% F_d]", "wall s / sim s")  # fmt: skip
    cells = []
    for row in rows:
        metrics = row.metrics
        tangential = tangential_error_m(metrics)
        cells.append([
            row.experiment, row.plant, row.status,
            _cell(metrics["force_overshoot_percent"], ".1f"),
            _cell(metrics["force_settling_time_s"], ".3f"),
            _cell(metrics["force_steady_mean_abs_error_N"], ".4f"),
            _cell(metrics["force_final_N"], ".3f"),
            _cell(None if tangential is None else tangential * 1e3, ".3f"),
            f"{row.force_difference_percent:.3f}",
            _cell(metrics["wall_time_per_simulated_second"], ".2f"),
        ])  # fmt: skip
    return markdown_table(header, cells)
