"""``afsmc-pin sweep``: run one experiment over a grid or a list of cases, in parallel."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from afsmc_pin.commands.common import (
    add_out_argument,
    add_override_argument,
    add_workers_argument,
    executor_from_args,
)

#: Columns printed per case (the full table is in results.csv).
SUMMARY_COLUMNS = (
    "force_overshoot_percent",
    "force_settling_time_s",
    "force_steady_mean_abs_error_N",
    "force_max_N",
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``sweep``."""
    parser = subparsers.add_parser(
        "sweep",
        help="run an experiment over a grid or a list of cases (parallel)",
        description="Run every case of a sweep file (base experiment, common overrides, "
        "cases and/or a grid of dotted keys) in worker processes; write results.csv (one row "
        "per case: overrides, status, metrics), sweep.yaml and case_NNN/ directories. A case "
        "that diverges or loses contact is a row with that status. Results are written as "
        "cases finish (results.jsonl, then results.csv, atomically); --resume continues an "
        "interrupted sweep. Exit code 0 if every case "
        "was built and run, 1 if some could not be built, 2 for bad input.",
    )
    parser.add_argument("sweep", type=Path, help="sweep YAML file")
    add_workers_argument(parser)
    add_out_argument(parser, "runs/sweeps/NAME")
    add_override_argument(
        parser, help="override a config value in every case, e.g. --set simulation.duration=2"
    )
    parser.add_argument(
        "--resume",
        action="store_true",
        help="continue an interrupted sweep in --out: cases already finished (same config) "
        "are kept, the others run",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(args: argparse.Namespace) -> int:
    """Run the sweep and print one line per case."""
    from afsmc_pin.experiments.studies.sweep import Sweep
    from afsmc_pin.experiments.studies.sweep_case import STATUS_ERROR, status_counts
    from afsmc_pin.experiments.studies.sweep_runner import run_sweep
    from afsmc_pin.output_files import locked_output_dir

    sweep = Sweep.from_yaml(args.sweep, args.overrides)
    out_dir = args.out if args.out is not None else Path("runs") / "sweeps" / sweep.name
    cases = sweep.expand()
    with locked_output_dir(out_dir), executor_from_args(args, len(cases)) as executor:
        print(f"sweep '{sweep.name}': {len(cases)} cases on {executor.description}", flush=True)
        table = run_sweep(
            sweep, out_dir=out_dir, progress=not args.quiet, executor=executor, resume=args.resume
        )
    for result in table.results:
        values = "  ".join(
            f"{name}={_format(result.metrics.get(name))}" for name in SUMMARY_COLUMNS
        )
        line = f"  [{result.case.index}] {result.case.label}: {result.status}"
        print(f"{line}  {values}" if result.metrics else f"{line} ({result.message})")
    counts = ", ".join(
        f"{count} {status}" for status, count in status_counts(table.results).items()
    )
    print(f"{counts}; results in {out_dir}/results.csv")
    return 1 if any(result.status == STATUS_ERROR for result in table.results) else 0


def _format(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)
