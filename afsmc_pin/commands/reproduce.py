"""``afsmc-pin reproduce``: run the paper's section 4 and write a report of it."""

from __future__ import annotations

import argparse
import shlex
from pathlib import Path
from typing import Any

from afsmc_pin.commands.common import add_out_argument, add_workers_argument, executor_from_args


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``reproduce``."""
    parser = subparsers.add_parser(
        "reproduce",
        help="run every experiment of the paper's section 4 and write a report",
        description="Run Figs. 4-10 and Table 3 (configs/paper/) in worker processes and "
        "write report.md, a self-contained report.html, the figures, table3.csv (paper, "
        "ours, relative error) and claims.csv (each claim of section 4, our numbers, a "
        "verdict). Exit code 0 when the report is written, 2 for bad input.",
    )
    add_out_argument(parser, "runs/reproduce")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="1 ms plant step and control period, horizons cut to 3 s (about a minute)",
    )
    add_workers_argument(parser)
    parser.add_argument(
        "--resume",
        action="store_true",
        help="continue an interrupted reproduction in --out (finished runs are kept)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(args: argparse.Namespace) -> int:
    """Run, write the report, print the headline numbers."""
    from afsmc_pin.output_files import locked_output_dir
    from afsmc_pin.reproduce import FULL, QUICK

    mode = QUICK if args.quick else FULL
    out_dir = args.out if args.out is not None else Path("runs") / "reproduce"
    with locked_output_dir(out_dir):
        return _reproduce(args, mode, out_dir)


def _reproduce(args: argparse.Namespace, mode: Any, out_dir: Path) -> int:
    """Run into the locked ``out_dir``, write the report, print the headline numbers."""
    from afsmc_pin.reproduce import run_reproduction, write_report
    from afsmc_pin.reproduce.claims import NOT_REPRODUCED
    from afsmc_pin.reproduce.table3 import TABLE3_COLUMNS

    with executor_from_args(args) as executor:
        reproduction = run_reproduction(
            out_dir, mode, progress=not args.quiet, executor=executor, resume=args.resume
        )
    command = "afsmc-pin reproduce" + "".join(
        f" {flag}"
        for flag, given in (
            ("--quick", args.quick),
            (f"--workers {args.workers}", args.workers != 1),
            (f"--out {shlex.quote(str(out_dir))}", args.out is not None),
        )
        if given
    )
    files = write_report(reproduction, out_dir, command, args.workers)
    print(f"reproduction ({mode.name}): {reproduction.wall_time_s:.1f} s of runs")
    for table in files.tables3:
        errors = ", ".join(
            f"{name} {error * 100:.1f} %"
            for (name, _, _), error in zip(TABLE3_COLUMNS, table.mean_relative_error(), strict=True)
        )
        print(f"  Table 3 (Ḟ {table.force_rate}) mean relative error: {errors}")
    for result in files.claims:
        print(f"  [{result.verdict}] {result.claim.statement}")
    failed = sum(result.verdict == NOT_REPRODUCED for result in files.claims)
    for key, why in reproduction.skipped.items():
        print(f"  skipped {key}: {why}")
    print(f"{len(files.claims)} claims, {failed} not reproduced; report in {files.markdown}")
    return 0
