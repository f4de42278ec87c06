"""``afsmc-pin compare-plants``: experiments on the Pinocchio and MuJoCo plants, one table."""

from __future__ import annotations

import argparse
from typing import Any

from afsmc_pin.commands.common import add_override_argument


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``compare-plants``."""
    parser = subparsers.add_parser(
        "compare-plants",
        help="run experiments on the Pinocchio and MuJoCo plants and tabulate them",
        description="Run each CONFIG (default: the paper's nominal case) on each plant of "
        "--plants (same controller, estimates, references) and print a markdown table: "
        "force overshoot, settling time, steady force error, final force, tangential error, "
        "the largest force difference to the first plant, wall time per simulated second. "
        "Needs the mujoco extra for the MuJoCo plants. Exit code 0 if every run completed, "
        "1 otherwise, 2 for bad input.",
    )
    parser.add_argument("configs", nargs="*", default=[None], metavar="CONFIG")
    parser.add_argument(
        "--plants",
        default="pinocchio,mujoco/model,mujoco/native",
        metavar="A,B,...",
        help="plant variants: pinocchio, mujoco/model, mujoco/native (default: all three)",
    )
    add_override_argument(parser, help="override applied to every run (repeatable)")
    return parser


def main(args: argparse.Namespace) -> int:
    """Run every config on every plant and print the table."""
    from afsmc_pin.experiments.studies.plant_comparison import (
        compare_plants,
        plant_comparison_table,
    )

    plants = [plant.strip() for plant in args.plants.split(",") if plant.strip()]
    rows = compare_plants(args.configs, args.overrides, plants)
    print("\n".join(plant_comparison_table(rows)))
    return 0 if all(row.status == "completed" for row in rows) else 1
