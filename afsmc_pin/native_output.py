"""What compiled code prints on the process's stderr (file descriptor 2), kept off the terminal.

Pinocchio's URDF parser (urdfdom, C++) prints its own errors on file descriptor 2 before it
fails or carries on; the project's one-line error says the same thing, naming the link and
the value. :func:`captured_native_stderr` catches those lines so that the caller can fold
them into its message (or drop them when its own check explains the problem).
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator

#: Most bytes of native output kept (a parser may print a line per element).
MAX_CAPTURED_BYTES = 1 << 16


@contextlib.contextmanager
def captured_native_stderr() -> Iterator[list[str]]:
    """Yield a list that holds, after the block, the non-empty lines printed on fd 2 in it.

    File descriptor 2 points at a temporary file for the block (Python's ``sys.stderr``
    is flushed first); it is restored however the block ends.
    """
    lines: list[str] = []
    with contextlib.suppress(Exception):
        sys.stderr.flush()
    saved = os.dup(2)
    try:
        with tempfile.TemporaryFile() as sink:
            os.dup2(sink.fileno(), 2)
            try:
                yield lines
            finally:
                os.dup2(saved, 2)
                sink.seek(0)
                text = sink.read(MAX_CAPTURED_BYTES).decode("utf-8", errors="replace")
                lines.extend(line.strip() for line in text.splitlines() if line.strip())
    finally:
        os.close(saved)
