"""``afsmc-pin friction``: every controller on every arm with joint friction on the plant."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from afsmc_pin.commands.acceptance import DEFAULT_GLOBS
from afsmc_pin.commands.common import (
    add_out_argument,
    add_override_argument,
    add_workers_argument,
    arm_study_inputs,
    executor_from_args,
    positive_number,
    recorded_command,
)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``friction``."""
    parser = subparsers.add_parser(
        "friction",
        help="the joint-friction study: every controller on every arm, friction on the plant",
        description="Run each controller on each CONFIG (default: the acceptance configs) "
        "with the same joint friction and armature on every joint of the true plant "
        "(robot.friction, robot.armature), unknown to the controller unless --known, and "
        "judge each run as 'afsmc-pin acceptance' does. A failing cell gives the force's "
        "stick-slip (range, amplitude, frequency) and the joints that stick. Prints a "
        "markdown table, writes it to OUT/friction.md (one results.csv per arm) and, with "
        "--readme, into the block <!-- friction-study --> (or friction-study-known) of that "
        "file. Exit code 0 if every run passes, 1 if one fails, 2 for bad input.",
    )
    parser.add_argument("configs", nargs="*", metavar="CONFIG")
    parser.add_argument("--coulomb", type=float, default=1.0, help="F_c [N·m] (default 1)")
    parser.add_argument(
        "--static",
        type=float,
        default=None,
        help="breakaway F_s [N·m] (default: F_c)",
    )
    parser.add_argument("--viscous", type=float, default=0.1, help="b [N·m·s/rad] (default 0.1)")
    parser.add_argument("--armature", type=float, default=0.1, help="I_a [kg·m²] (default 0.1)")
    parser.add_argument(
        "--duration",
        type=positive_number,
        default=10.0,
        help="simulated time per run [s] (default 10)",
    )
    parser.add_argument(
        "--known",
        action="store_true",
        help="tell the controller (estimates.robot.friction, estimates.robot.armature) and "
        "switch its friction_compensation on",
    )
    parser.add_argument(
        "--controllers",
        default=None,
        metavar="A,B,...",
        help="comma-separated controllers (default: afsmc, smc1, smc2, ideal, hybrid_pid, "
        "impedance)",
    )
    add_out_argument(parser, "runs/friction, or runs/friction_known with --known")
    parser.add_argument(
        "--readme", type=Path, default=None, help="write the table into this file's block too"
    )
    parser.add_argument(
        "--resume",
        action="store_true",
        help="keep the runs OUT already holds (same config), run only the others",
    )
    add_workers_argument(parser)
    add_override_argument(parser, help="override a config value in every run (repeatable)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    return parser


def main(args: argparse.Namespace) -> int:
    """Run, judge, print and write the table."""
    from afsmc_pin.experiments.config import parse_override
    from afsmc_pin.experiments.studies.friction_study import (
        JointDynamics,
        replace_block,
        run_friction_study,
    )
    from afsmc_pin.output_files import atomic_write_text, locked_output_dir

    paths, controllers = arm_study_inputs(args, DEFAULT_GLOBS)
    overrides = dict(parse_override(text) for text in args.overrides)
    dynamics = JointDynamics(args.coulomb, args.static, args.viscous, args.armature)
    out = args.out or Path("runs") / ("friction_known" if args.known else "friction")
    tasks = len(paths) * len(controllers)
    with locked_output_dir(out), executor_from_args(args, tasks) as executor:
        study = run_friction_study(
            paths, dynamics, args.duration, args.known, controllers, args.workers, out,
            overrides, not args.quiet, executor, args.resume,
        )  # fmt: skip
    options = [
        f"--{name} {value:g}"
        for name, value in dynamics._asdict().items()
        if value is not None and value != JointDynamics._field_defaults[name]
    ]
    if args.duration != 10.0:
        options.append(f"--duration {args.duration:g}")
    options += ["--known"] if args.known else []
    options += [] if args.controllers is None else [f"--controllers {args.controllers}"]
    command = recorded_command("friction", args, options)
    text = f"`{command}`\n\n{study.markdown()}\n"
    atomic_write_text(out / "friction.md", text)
    print(study.markdown())
    print(f"table in {out / 'friction.md'}")
    if args.readme is not None:
        block = "friction-study-known" if args.known else "friction-study"
        document = args.readme.read_text(encoding="utf-8")
        atomic_write_text(args.readme, replace_block(document, block, text))
        print(f"and in {args.readme} (block {block})")
    passed, total = study.counts
    return 0 if passed == total else 1
