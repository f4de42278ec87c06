"""``afsmc-pin compare``: several controllers on one experiment, one metrics table."""

from __future__ import annotations

import argparse
from typing import Any

from afsmc_pin.commands.common import (
    add_config_arguments,
    add_out_argument,
    add_workers_argument,
    executor_from_args,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``compare``."""
    parser = subparsers.add_parser(
        "compare",
        help="run several controllers on the same experiment and tabulate them",
        description="Run each controller of --controllers on the experiment CONFIG (same "
        "robot, environment, estimates, references, metrics); print a markdown table and "
        "write results.csv (every metric), comparison.md, overlay plots (force.png, "
        "force_error.png, position.png, torques.png) and one case_NNN/ run directory per "
        "controller. A label is a registered controller or a label of the config's "
        "'controllers' mapping. Exit code 0 if every run completed, 1 if one diverged or "
        "lost contact, 2 for bad input.",
    )
    add_config_arguments(parser)
    parser.add_argument(
        "--controllers",
        default=None,
        metavar="A,B,...",
        help="comma-separated controllers (default: every registered controller and the "
        "config's 'controllers' labels)",
    )
    add_out_argument(parser, "runs/NAME_compare")
    add_workers_argument(parser)
    parser.add_argument("--no-plots", action="store_true", help="skip the overlay plots")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(args: argparse.Namespace) -> int:
    """Run the comparison and print its table."""
    from afsmc_pin.experiments.studies.compare import compare_controllers
    from afsmc_pin.experiments.studies.sweep_case import STATUS_ERROR

    labels = None
    if args.controllers is not None:
        labels = [label.strip() for label in args.controllers.split(",") if label.strip()]
    with executor_from_args(args) as executor:
        comparison = compare_controllers(
            args.config,
            args.overrides,
            labels,
            args.out,
            progress=not args.quiet,
            plots=not args.no_plots,
            executor=executor,
        )
    print(comparison.markdown())
    for label, result in comparison.results.items():
        if result.status != "completed":
            print(f"  {label}: {result.status}: {result.message}")
    print(f"results in {comparison.out_dir}/ (results.csv, comparison.md, case_NNN/, plots)")
    failed = [r for r in comparison.results.values() if r.status == STATUS_ERROR]
    if failed:
        return 2
    return 0 if all(r.status == "completed" for r in comparison.results.values()) else 1
