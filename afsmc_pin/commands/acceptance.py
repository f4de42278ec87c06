"""``afsmc-pin acceptance``: every controller on every arm, judged, one markdown table."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from afsmc_pin.commands.common import (
    add_override_argument,
    add_workers_argument,
    arm_study_inputs,
    executor_from_args,
)

#: The arm configs judged by default: the shipped ones and one per example-robot-data arm.
DEFAULT_GLOBS = ("configs/arms/*.yaml", "configs/arms/example_robot_data/*.yaml")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``acceptance``."""
    parser = subparsers.add_parser(
        "acceptance",
        help="run every controller on every arm config and judge each run",
        description="Run each controller on each CONFIG (default: configs/arms/*.yaml and "
        "configs/arms/example_robot_data/*.yaml, where no gains are given) and judge each "
        "run: completed, contact kept, mean |F - F_d| over the last 2 s <= 5 % of F_d, "
        "tangential error after 3 s <= 5 mm, every joint inside its URDF range. Prints a "
        "markdown table (arms x controllers) and writes it to OUT/acceptance.md with one "
        "results.csv per arm. Exit code 0 if every run passes, 1 if one fails, 2 for bad "
        "input.",
    )
    parser.add_argument("configs", nargs="*", metavar="CONFIG")
    parser.add_argument(
        "--controllers",
        default=None,
        metavar="A,B,...",
        help="comma-separated controllers (default: afsmc, smc1, smc2, ideal, hybrid_pid, "
        "impedance)",
    )
    parser.add_argument(
        "--out", type=Path, default=Path("runs") / "acceptance", help="output directory"
    )
    add_workers_argument(parser)
    add_override_argument(parser, help="override a config value in every run (repeatable)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(args: argparse.Namespace) -> int:
    """Run, judge, print and write the table."""
    from afsmc_pin.experiments.acceptance import run_acceptance
    from afsmc_pin.experiments.config import parse_override

    paths, controllers = arm_study_inputs(args, DEFAULT_GLOBS)
    overrides = dict(parse_override(text) for text in args.overrides)
    with executor_from_args(args) as executor:
        table = run_acceptance(
            paths, controllers, args.workers, args.out, overrides, not args.quiet, executor
        )
    text = table.markdown()
    args.out.mkdir(parents=True, exist_ok=True)
    command = "afsmc-pin acceptance" + (f" --workers {args.workers}" if args.workers > 1 else "")
    (args.out / "acceptance.md").write_text(f"`{command}`\n\n{text}\n")
    print(text)
    print(f"table in {args.out / 'acceptance.md'}")
    return 0 if table.passed else 1
