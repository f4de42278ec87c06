"""``afsmc-pin acceptance``: every controller on every arm, judged, one markdown table."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from afsmc_pin.commands.common import (
    add_out_argument,
    add_override_argument,
    add_workers_argument,
    arm_study_inputs,
    executor_from_args,
    positive_number,
    recorded_command,
)

#: The arm configs judged by default (in the shipped configs): the arms and one per
#: example-robot-data arm.
DEFAULT_GLOBS = ("arms/*.yaml", "arms/example_robot_data/*.yaml")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``acceptance``."""
    parser = subparsers.add_parser(
        "acceptance",
        help="run every controller on every arm config and judge each run",
        description="Run each controller on each CONFIG (default: configs/arms/*.yaml and "
        "configs/arms/example_robot_data/*.yaml, where no gains are given) and judge each "
        "run: completed, contact kept, mean |F - F_d| over the last 2 s <= 5 % of F_d, "
        "tangential error after 3 s <= 5 mm, orientation error after 3 s <= 5 degrees "
        "(tasks with rotation axes), every joint inside its URDF range. Prints a "
        "markdown table (arms x controllers) and writes it to OUT/acceptance.md with one "
        "results.csv per arm. With --duration every run lasts that long and its last half is "
        "judged: max |F - F_d| within the task's force tolerance (5 % of F_d, at least "
        "0.5 N), tangential error <= 5 mm, orientation error <= 5 degrees, null-space "
        "posture drift <= 0.01 rad/min (measured between instants where the references "
        "repeat, or over a hold). Exit "
        "code 0 if every run passes, 1 if one fails, 2 for bad input.",
    )
    parser.add_argument("configs", nargs="*", metavar="CONFIG")
    parser.add_argument(
        "--duration",
        type=positive_number,
        default=None,
        metavar="SECONDS",
        help="long horizon: run every config for SECONDS (e.g. 120) and judge the last half",
    )
    parser.add_argument(
        "--controllers",
        default=None,
        metavar="A,B,...",
        help="comma-separated controllers (default: afsmc, smc1, smc2, ideal, hybrid_pid, "
        "impedance)",
    )
    add_out_argument(parser, "runs/acceptance")
    add_workers_argument(parser)
    add_override_argument(parser, help="override a config value in every run (repeatable)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(args: argparse.Namespace) -> int:
    """Run, judge, print and write the table."""
    from afsmc_pin.experiments.config import parse_override
    from afsmc_pin.experiments.studies.acceptance import run_acceptance
    from afsmc_pin.output_files import atomic_write_text, locked_output_dir

    paths, controllers = arm_study_inputs(args, DEFAULT_GLOBS)
    overrides = dict(parse_override(text) for text in args.overrides)
    out = args.out if args.out is not None else Path("runs") / "acceptance"
    tasks = len(paths) * len(controllers)
    with locked_output_dir(out), executor_from_args(args, tasks) as executor:
        table = run_acceptance(
            paths, controllers, args.workers, out, overrides, not args.quiet, executor,
            args.duration,
        )  # fmt: skip
        text = table.markdown()
        options = [] if args.controllers is None else ["--controllers", args.controllers]
        options += [] if args.workers == 1 else ["--workers", str(args.workers)]
        options += [] if args.duration is None else ["--duration", f"{args.duration:g}"]
        command = recorded_command("acceptance", args, options)
        atomic_write_text(out / "acceptance.md", f"`{command}`\n\n{text}\n")
    print(text)
    print(f"table in {out / 'acceptance.md'}")
    return 0 if table.passed else 1
