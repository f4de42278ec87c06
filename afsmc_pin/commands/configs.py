"""``afsmc-pin configs``: list the shipped configs, or copy one to edit."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``configs``."""
    parser = subparsers.add_parser(
        "configs",
        help="list the shipped configs, or copy one to edit (--copy NAME [DEST])",
        description="List the configs shipped with afsmc_pin (run one by name: "
        "'afsmc-pin run arms/ur5_wall'), or copy one into DEST (default: the working "
        "directory) with the files it names rewritten to absolute paths.",
    )
    parser.add_argument(
        "--copy", metavar="NAME", default=None, help="shipped config to copy, e.g. arms/ur5_wall"
    )
    parser.add_argument(
        "destination", nargs="?", type=Path, default=None, help="file or directory (--copy)"
    )
    return parser


def main(args: argparse.Namespace) -> int:
    """Print the table, or copy."""
    from afsmc_pin.exceptions import ConfigError
    from afsmc_pin.shipped import SHIPPED_CONFIGS, copy_config, shipped_configs

    if args.copy is None:
        if args.destination is not None:
            raise ConfigError("configs", "DEST is only used with --copy NAME")
        configs = shipped_configs()
        width = max(len(config.name) for config in configs)
        print(f"{len(configs)} shipped configs in {SHIPPED_CONFIGS}")
        for config in configs:
            print(f"  {config.name:<{width}}  {config.description}")
        print("run one: afsmc-pin run arms/ur5_wall; copy one: afsmc-pin configs --copy NAME")
        return 0
    target = copy_config(args.copy, args.destination or Path.cwd())
    print(f"copied {args.copy} to {target}")
    return 0
