"""Command-line interface: ``afsmc-pin <command>``.

Each command lives in ``afsmc_pin/commands/<name>.py`` with ``add_parser(subparsers)`` and
``main(args) -> int``. Errors in the user's input print one line and exit with code 2.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from afsmc_pin.exceptions import AfsmcError

#: Sub-commands, in the order ``--help`` lists them.
COMMANDS = (
    "run", "inspect", "compare", "compare-plants", "acceptance", "friction", "bench", "sweep",
    "montecarlo", "reproduce", "viz",
)  # fmt: skip

EXIT_OK, EXIT_FAILED_RUN, EXIT_BAD_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The parser with every sub-command registered."""
    parser = _Parser(
        prog="afsmc-pin",
        description="Hybrid force/position control with adaptive fuzzy sliding-mode control.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    for name in COMMANDS:
        module = importlib.import_module(f"afsmc_pin.commands.{name.replace('-', '_')}")
        sub = module.add_parser(subparsers)
        sub.set_defaults(handler=module.main)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``afsmc-pin`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.handler(args))
    except AfsmcError as error:
        print(f"afsmc-pin: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("afsmc-pin: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader of our output went away (``afsmc-pin run | head``): stop quietly, and
        # point stdout at devnull so the interpreter's final flush does not raise again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except OSError as error:
        if error.filename is None:
            raise
        # A path the user gave that cannot be written or read (--out is a file, ...).
        print(f"afsmc-pin: error: '{error.filename}': {error.strerror}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
