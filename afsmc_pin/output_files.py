"""Results files written safely: atomic replacement, one writer per directory, checked paths.

A reader (or a crash) never sees half a file: each file is written to a unique temporary
name in the same directory, flushed, then renamed over the target (``os.replace`` is atomic
on POSIX and Windows). Two commands writing into one results directory are refused with a
clear error instead of interleaving their files (:func:`locked_output_dir`).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from afsmc_pin.exceptions import AfsmcError, ConfigError

#: Name of the lock file :func:`locked_output_dir` keeps in a results directory.
LOCK_NAME = ".afsmc-pin.lock"


class OutputDirectoryBusy(AfsmcError):
    """Another command is writing into the same results directory."""


@contextlib.contextmanager
def atomic_open(path: Path, mode: str = "wb") -> Iterator[IO]:
    """A file object whose content replaces ``path`` only if the ``with`` block completes.

    Parameters
    ----------
    path : the file to (re)place.
    mode : ``"wb"`` or ``"w"`` (text is UTF-8).

    On any exception (a signal's ``KeyboardInterrupt`` included) the temporary file is
    removed and ``path`` keeps its old content (or stays absent).
    """
    path = Path(path)
    descriptor, temporary = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=".tmp", dir=path.parent
    )
    try:
        encoding = None if "b" in mode else "utf-8"
        with os.fdopen(descriptor, mode, encoding=encoding) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_open`)."""
    with atomic_open(path, "w") as handle:
        handle.write(text)


def checked_output_dir(path: str | Path, key: str = "--out") -> Path:
    """``path`` as a results directory, checked before any work is done.

    Raises
    ------
    ConfigError
        If the path is empty, holds a NUL byte, or names an existing file (not a directory).
    """
    text = os.fspath(path)
    if not text:
        raise ConfigError(key, "is empty: give a directory")
    if "\0" in text:
        raise ConfigError(key, f"{text!r} holds a NUL byte: give a directory path")
    directory = Path(text)
    if directory.exists() and not directory.is_dir():
        raise ConfigError(key, f"'{directory}' is a file, not a directory")
    return directory


@contextlib.contextmanager
def locked_output_dir(path: str | Path, key: str = "--out") -> Iterator[Path]:
    """Create the results directory ``path`` and hold it for the ``with`` block.

    The lock is an exclusive ``flock`` on ``path/.afsmc-pin.lock``: the kernel releases it
    when the holder exits however it exits (SIGKILL included), so no stale lock remains.

    Raises
    ------
    ConfigError
        If ``path`` cannot be a directory (see :func:`checked_output_dir`) or be created.
    OutputDirectoryBusy
        If another process holds the directory.
    """
    import fcntl

    directory = checked_output_dir(path, key)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ConfigError(key, f"cannot create '{directory}': {error.strerror}") from None
    lock_path = directory / LOCK_NAME
    with open(lock_path, "a+") as lock:
        try:
            fcntl.flock(lock.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.seek(0)
            holder = lock.read().strip() or "unknown"
            raise OutputDirectoryBusy(
                f"{key}: '{directory}' is being written by another afsmc-pin command (pid "
                f"{holder}); wait for it to finish or choose another directory"
            ) from None
        lock.seek(0)
        lock.truncate()
        lock.write(f"{os.getpid()}\n")
        lock.flush()
        try:
            yield directory
        finally:
            fcntl.flock(lock.fileno(), fcntl.LOCK_UN)
