"""``afsmc-pin bench``: wall time per simulated second and per-step costs of experiments."""

from __future__ import annotations

import argparse
from typing import Any

from afsmc_pin.commands.common import add_override_argument


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``bench``."""
    parser = subparsers.add_parser(
        "bench",
        help="measure simulation speed",
        description="Time a short run of each CONFIG (default: the paper's nominal case) and "
        "its per-step pieces: controller compute_torque, one plant integration step, one "
        "RobotState. Prints a markdown table.",
    )
    parser.add_argument("configs", nargs="*", default=[None], metavar="CONFIG")
    parser.add_argument("--duration", type=float, default=2.0, help="timed horizon [s]")
    add_override_argument(parser, help="override applied to every config (repeatable)")
    return parser


def main(args: argparse.Namespace) -> int:
    """Benchmark each config and print the table."""
    from afsmc_pin.experiments.benchmark import benchmark_experiment
    from afsmc_pin.experiments.build import build_experiment
    from afsmc_pin.experiments.config import load_config
    from afsmc_pin.experiments.markdown import markdown_table

    rows = []
    for path in args.configs:
        config, base_dir = load_config(path, args.overrides)
        rows.append(benchmark_experiment(build_experiment(config, base_dir), args.duration))
    columns = ("experiment", "n", "wall s / sim s", "controller step [µs]", "plant step [µs]",
               "RobotState [µs]")  # fmt: skip
    cells = [
        [row.name, row.n_joints, f"{row.wall_time_per_simulated_second:.3f}",
         f"{row.controller_step_us:.1f}", f"{row.plant_step_us:.1f}", f"{row.robot_state_us:.1f}"]
        for row in rows
    ]  # fmt: skip
    print("\n".join(markdown_table(columns, cells)))
    return 0
