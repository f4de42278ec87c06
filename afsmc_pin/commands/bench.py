"""``afsmc-pin bench``: where the time of a run goes (``afsmc_pin.experiments.runs.benchmark``)."""

from __future__ import annotations

import argparse
from typing import Any

from afsmc_pin.commands.common import add_override_argument

#: Largest values of the timing options: ``--calls`` keeps one float per call (80 MB at
#: the cap), ``--duration`` is simulated several times.
LIMITS = {"--duration": 100.0, "--calls": 10_000_000, "--repeats": 1_000_000}


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``bench``."""
    parser = subparsers.add_parser(
        "bench",
        help="measure simulation speed",
        description="Time a short run of each CONFIG (default: the paper's nominal case) and "
        "its pieces: wall time per simulated second (the median of 3 runs after a warm-up "
        "run); controller compute_torque and one plant "
        "step, each beside the bare Pinocchio calls it needs and the ratio; p50/p99/max of "
        "compute_torque over --calls calls along the run's states, and a checked call over "
        "the same step without the boundary's checks (alternate samples); the start-up of a "
        "fresh "
        "process to its first step; one step of each plant (pinocchio, mujoco with the "
        "config's simulation.mujoco; '—' without the mujoco extra). Prints three markdown "
        "tables (medians).",
    )
    parser.add_argument("configs", nargs="*", default=[None], metavar="CONFIG")
    parser.add_argument(
        "--duration",
        type=float,
        default=2.0,
        help=f"horizon of each timed run [s] (at most {LIMITS['--duration']:g})",
    )
    parser.add_argument(
        "--calls",
        type=int,
        default=100_000,
        help=f"compute_torque calls of p50/p99/max (at most {LIMITS['--calls']:.0e})",
    )
    parser.add_argument(
        "--repeats",
        type=int,
        default=2000,
        help=f"samples of each per-step median (at most {LIMITS['--repeats']:.0e})",
    )
    parser.add_argument(
        "--no-startup", action="store_true", help="skip the fresh-process start-up timing"
    )
    add_override_argument(parser, help="override applied to every config (repeatable)")
    return parser


def main(args: argparse.Namespace) -> int:
    """Benchmark each config and print the tables."""
    from afsmc_pin.exceptions import ConfigError
    from afsmc_pin.experiments.config import load_config
    from afsmc_pin.experiments.reports.markdown import markdown_table
    from afsmc_pin.experiments.runs.benchmark import benchmark_experiment
    from afsmc_pin.experiments.runs.build import build_experiment

    for key, value in (("--duration", args.duration), ("--calls", args.calls),
                       ("--repeats", args.repeats)):  # fmt: skip
        if not 0 < value <= LIMITS[key]:
            raise ConfigError(key, f"must be > 0 and at most {LIMITS[key]:g} (got {value:g})")
    rows = []
    for path in args.configs:
        config, base_dir = load_config(path, args.overrides)
        startup = None if args.no_startup else (path, list(args.overrides))
        rows.append(
            benchmark_experiment(
                build_experiment(config, base_dir),
                args.duration,
                args.repeats,
                args.calls,
                startup,
            )  # fmt: skip
        )
    columns = ("experiment", "n", "wall s / sim s", "CPU s / sim s", "bare calls s / sim s",
               "controller step [µs]",
               "bare [µs]", "ratio", "plant step [µs]", "bare [µs]", "ratio",
               "start-up to first step [s]", "compile [s]")  # fmt: skip
    cells = [
        [row.name, row.n_joints, f"{row.wall_time_per_simulated_second:.3f}",
         f"{row.cpu_time_per_simulated_second:.3f}", f"{row.bare_per_simulated_second:.3f}",
         f"{row.controller_step_us:.1f}", f"{row.controller_bare_us:.1f}",
         f"{row.controller_ratio:.1f}", f"{row.plant_step_us:.1f}", f"{row.plant_bare_us:.1f}",
         f"{row.plant_ratio:.1f}", "-" if row.startup_s is None else f"{row.startup_s:.2f}",
         f"{row.compile_s:.1f}"]
        for row in rows
    ]  # fmt: skip
    print("\n".join(markdown_table(columns, cells)))
    print()
    jitter_columns = ("experiment", "compute_torque calls", "p50 [µs]", "p99 [µs]", "max [µs]",
                      "checked / unchecked call", "checks [µs]")  # fmt: skip
    jitter = [
        [row.name, row.calls, *(f"{value:.1f}" for value in row.torque_percentiles_us),
         f"{row.boundary_ratio:.3f}", f"{row.boundary_us:.2f}"]
        for row in rows
    ]  # fmt: skip
    print("\n".join(markdown_table(jitter_columns, jitter)))
    plants = list(rows[0].plant_steps_us) if rows else []
    print()
    print("\n".join(markdown_table(
        ("experiment", *(f"{plant} step [µs]" for plant in plants)),
        [[row.name, *("—" if row.plant_steps_us[p] is None else f"{row.plant_steps_us[p]:.1f}"
                      for p in plants)] for row in rows],
    )))  # fmt: skip
    return 0
