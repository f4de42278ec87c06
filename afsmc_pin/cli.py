"""Command-line interface: ``afsmc-pin <command>``.

Each command lives in ``afsmc_pin/commands/<name>.py`` with ``add_parser(subparsers)`` and
``main(args) -> int``. Errors in the user's input print one line and exit with code 2; an
output that cannot be written (a full or failing disk) prints one line naming the file and
exits with code 1.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from collections.abc import Sequence

from afsmc_pin.exceptions import AfsmcError, AfsmcWarning

#: Sub-commands, in the order ``--help`` lists them.
COMMANDS = (
    "run", "inspect", "compare", "compare-plants", "acceptance", "friction", "bench", "sweep",
    "montecarlo", "reproduce", "viz", "configs",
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


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Our warnings as one line, ``afsmc-pin: warning: ...``; others as Python shows them."""
    if issubclass(category, AfsmcWarning):
        print(f"afsmc-pin: warning: {message}", file=file or sys.stderr, flush=True)
    else:
        _python_show_warning(message, category, filename, lineno, file, line)


_python_show_warning = warnings.showwarning


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``afsmc-pin`` console script."""
    warnings.showwarning = _show_warning
    parser = build_parser()
    args = parser.parse_args(argv)
    from afsmc_pin.output_files import DISK_ERRNOS, OutputWriteError

    try:
        return int(args.handler(args))
    except OutputWriteError as error:
        print(f"afsmc-pin: error: {error}", file=sys.stderr)
        return EXIT_FAILED_RUN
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
        if error.errno in DISK_ERRNOS:
            # A full or failing disk under a write not of our own files (a library's).
            where = f"'{error.filename}': " if error.filename is not None else ""
            print(f"afsmc-pin: error: cannot write {where}{error.strerror}", file=sys.stderr)
            return EXIT_FAILED_RUN
        if error.filename is None:
            raise
        # A path the user gave that cannot be written or read (--out is a file, ...).
        print(f"afsmc-pin: error: '{error.filename}': {error.strerror}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
