"""``afsmc-pin run``: one experiment, results written to a directory."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from afsmc_pin.commands.common import (
    add_config_arguments,
    add_out_argument,
    format_metrics,
    progress_bar,
)
from afsmc_pin.commands.interrupt import StopOnSignal
from afsmc_pin.commands.viz import add_host_argument, speed_argument
from afsmc_pin.exceptions import ConfigError

#: Exit code of a run that completed but missed its task (see the config's ``task``).
EXIT_TASK_MISSED = 3


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``run``."""
    parser = subparsers.add_parser(
        "run",
        help="run one experiment (default: the paper's nominal case)",
        description="Run one experiment and write log.npz, metrics.json, config.yaml and "
        "PNG plots into the output directory. Exit code 0 if the run completed and met its "
        "task (the config's 'task' criteria), 3 if it completed but missed the task, 1 if it "
        "diverged or stopped on contact loss, 2 for bad input, 130/143 if SIGINT/SIGTERM "
        "interrupted it (the partial log is kept, marked 'partial' in its meta).",
    )
    add_config_arguments(parser)
    add_out_argument(parser, "runs/NAME")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument(
        "--viz",
        action="store_true",
        help="show the run live in meshcat at the printed URL (from a terminal, the run "
        "starts when Enter is pressed)",
    )
    parser.add_argument(
        "--viz-speed",
        type=speed_argument,
        default=argparse.SUPPRESS,  # absent unless given: it needs --viz
        metavar="X",
        help="pace of the live view: simulated seconds per second (default 1: real time), "
        "or 'max' for as fast as possible",
    )
    add_host_argument(parser, "--viz-host")
    return parser


def main(args: argparse.Namespace) -> int:
    """Run the experiment and print its metrics."""
    from afsmc_pin.experiments.config import load_config
    from afsmc_pin.experiments.runs.build import build_experiment
    from afsmc_pin.experiments.runs.run import simulate_experiment
    from afsmc_pin.output_files import checked_output_dir, locked_output_dir

    if not args.viz and hasattr(args, "viz_speed"):
        raise ConfigError("--viz-speed", "only applies with --viz (the live view)")
    viz_speed = getattr(args, "viz_speed", 1.0)
    config, base_dir = load_config(args.config, args.overrides)
    out_dir = checked_output_dir(args.out if args.out is not None else Path("runs") / config.name)
    from afsmc_pin.compiled import cache_is_empty

    if cache_is_empty():
        print(
            "compiling the control and plant kernels for this machine: once (tens of "
            "seconds); later runs load them from the disk cache",
            file=sys.stderr,
            flush=True,
        )
    experiment = build_experiment(config, base_dir)
    simulation = config.simulation
    plant = "" if simulation.plant == "pinocchio" else f", plant {simulation.plant}"
    if simulation.plant == "mujoco":
        plant += f" (contact {simulation.mujoco.contact}, {simulation.mujoco.integrator})"
    print(
        f"running '{config.name}': controller {config.controller.get('type')}, "
        f"{simulation.duration:g} s simulated, step {simulation.step:g} s{plant}"
    )
    view = None
    if args.viz:
        from afsmc_pin.viz.live import open_live_view

        view = open_live_view(
            experiment, viz_speed, wait_for_enter=sys.stdin.isatty(), host=args.viz_host
        )
    progress, bar = progress_bar(config.simulation.duration, config.name, not args.quiet)
    try:
        with locked_output_dir(out_dir), StopOnSignal() as stop:
            result = simulate_experiment(
                experiment, out_dir, not args.no_plots, progress, on_step=view, stop=stop
            )
    finally:
        if bar is not None:
            bar.close()
        if view is not None:
            view.close()
    print(format_metrics({k: v for k, v in result.metrics.items() if k != "warnings"}))
    print(
        f"results in {out_dir}/ (log.npz, metrics.json, config.yaml"
        f"{', plots' if not args.no_plots else ''})"
    )
    for warning in result.metrics["warnings"]:
        print(f"warning: {warning}", file=sys.stderr)
    if result.meta["contact_loss_time"] is not None:
        print(
            f"warning: contact lost at t = {result.meta['contact_loss_time']:.4f} s",
            file=sys.stderr,
        )
    if stop():
        print(
            f"afsmc-pin: {stop.name}: {result.message} (partial log kept in {out_dir}/log.npz)",
            file=sys.stderr,
        )
        return stop.exit_code
    if result.status != "completed":
        print(
            f"afsmc-pin: {result.message} (log so far kept in {out_dir}/log.npz)", file=sys.stderr
        )
        return 1
    if result.metrics["task"] == "missed":
        print(
            f"afsmc-pin: task missed: {'; '.join(result.metrics['task_reasons'])}",
            file=sys.stderr,
        )
        return EXIT_TASK_MISSED
    return 0
