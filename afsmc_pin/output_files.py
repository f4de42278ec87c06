"""Results files written safely: atomic replacement, one writer per directory, checked paths.

Every file a command writes goes through :func:`atomic_open`: it is written to a unique
temporary name in the same directory (``.NAME.XXXXXXXX.afsmc-tmp``), flushed and fsynced,
then renamed over the target (``os.replace`` is atomic on POSIX and Windows, and replaces a
symbolic link itself, never its target). A reader, a crash, a kill or a full disk never
leaves half a file: the old content stays until the new one is whole. A case directory is
written the same way (:func:`atomic_directory`), and several files that belong together (a
run's log, metrics, config and plots) can be renamed only once all of them are written
(:func:`staged_outputs`).

A disk that is full or failing (``ENOSPC``, ``EIO``, ``EDQUOT``, ``EFBIG``, ``EROFS``) is an
:class:`OutputWriteError` naming the file: its temporaries are removed, the previous
outputs are kept, and the command exits with code 1.

Two commands writing into one results directory are refused with a clear error instead of
interleaving their files (:func:`locked_output_dir`).
"""

from __future__ import annotations

import contextlib
import contextvars
import errno
import os
import re
import shlex
import shutil
import stat
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any, TextIO, cast

from afsmc_pin.exceptions import AfsmcError, ConfigError

#: Name of the lock file :func:`locked_output_dir` keeps in a results directory.
LOCK_NAME = ".afsmc-pin.lock"
#: Suffix of every temporary file and directory (stale ones are removed under the lock).
TEMPORARY_SUFFIX = ".afsmc-tmp"
#: ``errno`` values of a disk that cannot take the output (full, failing, read-only).
DISK_ERRNOS = frozenset({errno.ENOSPC, errno.EIO, errno.EDQUOT, errno.EFBIG, errno.EROFS})
#: Longest lock file accepted [bytes] (a pid and a command line).
_LOCK_BYTES = 4096
_LOCK_CONTENT = re.compile(rb"(\d+)( [^\n]*)?\n?")


def _process_umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


#: Permissions of the files and directories written (as ``open`` and ``mkdir`` would give;
#: ``mkstemp`` and ``mkdtemp`` make them private to the user).
_UMASK = _process_umask()
FILE_MODE, DIRECTORY_MODE = 0o666 & ~_UMASK, 0o777 & ~_UMASK


class OutputDirectoryBusy(AfsmcError):
    """Another command is writing into the same results directory."""


class OutputWriteError(AfsmcError):
    """A results file could not be written: the disk is full, failing or read-only.

    Parameters
    ----------
    path : the file or directory that could not be written.
    reason : the system's reason (``No space left on device``).
    """

    def __init__(self, path: str | Path, reason: str) -> None:
        self.path = Path(path)
        self.reason = reason
        super().__init__(
            f"cannot write '{self.path}': {reason} (its temporary files are removed and the "
            "previous outputs kept)"
        )

    def __reduce__(self) -> tuple[Any, ...]:
        # Raised in a worker process, it crosses back pickled: rebuild it from its fields.
        return (type(self), (self.path, self.reason))


@contextlib.contextmanager
def output_errors(path: str | Path) -> Iterator[None]:
    """Turn a disk-full or I/O ``OSError`` inside the block into :class:`OutputWriteError`."""
    try:
        yield
    except OSError as error:
        if error.errno in DISK_ERRNOS:
            raise OutputWriteError(path, error.strerror or os.strerror(error.errno)) from None
        raise


# ------------------------------------------------------------------------------ atomic files
#: The staging area of :func:`staged_outputs`, if one is open in this context.
_STAGE: contextvars.ContextVar[list[tuple[str, Path]] | None] = contextvars.ContextVar(
    "afsmc_pin_output_stage", default=None
)


def _remove(path: str | Path) -> None:
    """Remove a temporary file or directory, whatever it is (never following a link)."""
    path = Path(path)
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        with contextlib.suppress(FileNotFoundError):
            path.unlink()


@contextlib.contextmanager
def atomic_open(path: Path, mode: str = "wb", newline: str | None = None) -> Iterator[IO[Any]]:
    """A file object whose content replaces ``path`` only if the ``with`` block completes.

    Parameters
    ----------
    path : the file to (re)place (a symbolic link there is replaced, not followed).
    mode : ``"wb"`` or ``"w"`` (text is UTF-8).
    newline : as for :func:`open` (text mode; ``""`` for the csv module).

    On any exception (a signal's ``KeyboardInterrupt`` included) the temporary file is
    removed and ``path`` keeps its old content (or stays absent); a full or failing disk is
    an :class:`OutputWriteError`. Inside :func:`staged_outputs` the rename waits for the
    end of the stage.
    """
    path = Path(path)
    with output_errors(path):
        descriptor, temporary = tempfile.mkstemp(
            prefix=f".{path.name}.", suffix=TEMPORARY_SUFFIX, dir=path.parent
        )
    try:
        with output_errors(path):
            encoding = None if "b" in mode else "utf-8"
            with os.fdopen(descriptor, mode, encoding=encoding, newline=newline) as handle:
                os.fchmod(descriptor, FILE_MODE)
                yield handle
                handle.flush()
                os.fsync(handle.fileno())
            stage = _STAGE.get()
            if stage is None:
                os.replace(temporary, path)
            else:
                stage.append((temporary, path))
    except BaseException:
        _remove(temporary)
        raise


def atomic_write_text(path: Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_open`); return it."""
    with atomic_open(path, "w") as handle:
        handle.write(text)
    return Path(path)


def atomic_write(path: Path, write: Callable[[TextIO], object]) -> Path:
    """Write the text file ``path`` through ``write(stream)`` atomically; return it.

    The stream is UTF-8 with ``newline=""`` (what the csv module wants).
    """
    with atomic_open(path, "w", newline="") as handle:
        write(cast(TextIO, handle))
    return Path(path)


def atomic_savefig(figure: Any, path: Path, **options: Any) -> Path:
    """Save a matplotlib ``figure`` to ``path`` atomically (format from the suffix)."""
    path = Path(path)
    with atomic_open(path, "wb") as handle:
        figure.savefig(handle, format=path.suffix.lstrip(".") or "png", **options)
    return path


@contextlib.contextmanager
def staged_outputs() -> Iterator[None]:
    """Files written with :func:`atomic_open` in the block replace their targets together.

    Each file is written whole to its temporary name; only when the block completes are they
    renamed, in the order written. On any error none is renamed and every temporary is
    removed: the previous outputs (a run directory's log, metrics and plots) stay as they
    were, never half old and half new. Files written inside the block cannot be read back
    before it ends.
    """
    stage: list[tuple[str, Path]] = []
    token = _STAGE.set(stage)
    try:
        yield
    except BaseException:
        for temporary, _ in stage:
            _remove(temporary)
        raise
    finally:
        _STAGE.reset(token)
    for temporary, path in stage:
        os.replace(temporary, path)


def replace_directory(temporary: Path, path: Path) -> None:
    """Move a fully written ``temporary`` directory to ``path``, replacing what was there.

    The old directory is renamed aside first and removed after, so ``path`` always holds a
    whole directory; a symbolic link or a file at ``path`` is replaced, never followed.
    """
    path = Path(path)
    if path.is_symlink() or path.is_file():
        path.unlink()
    elif path.exists():
        aside = tempfile.mkdtemp(
            prefix=f".{path.name}.old.", suffix=TEMPORARY_SUFFIX, dir=path.parent
        )
        os.replace(path, Path(aside) / path.name)
        os.replace(temporary, path)
        shutil.rmtree(aside, ignore_errors=True)
        return
    os.replace(temporary, path)


@contextlib.contextmanager
def atomic_directory(path: Path) -> Iterator[Path]:
    """A temporary directory that replaces ``path`` only if the ``with`` block completes.

    Yields the temporary directory to write into; on any exception it is removed and
    ``path`` keeps what it held. A full disk is an :class:`OutputWriteError`.
    """
    path = Path(path)
    with output_errors(path):
        path.parent.mkdir(parents=True, exist_ok=True)
        temporary = Path(
            tempfile.mkdtemp(prefix=f".{path.name}.", suffix=TEMPORARY_SUFFIX, dir=path.parent)
        )
    try:
        temporary.chmod(DIRECTORY_MODE)
        with output_errors(path):
            yield temporary
            replace_directory(temporary, path)
    except OutputWriteError as error:
        _remove(temporary)
        if temporary in error.path.parents:  # name the file as it would have been
            raise OutputWriteError(path / error.path.relative_to(temporary), error.reason) from None
        raise
    except BaseException:
        _remove(temporary)
        raise


# ------------------------------------------------------------------------------ directories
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


def output_subdirectory(parent: Path, name: str, key: str = "--out", create: bool = True) -> Path:
    """``parent/name`` created (if ``create``) as a real directory to write results into.

    Raises
    ------
    ConfigError
        If ``parent/name`` is a symbolic link (writing through it would write outside
        ``parent``) or a file.
    """
    path = Path(parent) / name
    if path.is_symlink():
        raise ConfigError(
            key,
            f"'{path}' is a symbolic link: results are written only into real directories "
            "inside the output directory (remove the link)",
        )
    if path.exists() and not path.is_dir():
        raise ConfigError(key, f"'{path}' is a file, not a directory")
    if create:
        with output_errors(path):
            path.mkdir(parents=True, exist_ok=True)
    return path


#: Directories this process holds the lock of (resolved), with how often.
_HELD: dict[Path, int] = {}


def is_held(path: str | Path) -> bool:
    """Whether ``path`` is inside a results directory this process holds the lock of."""
    resolved = Path(path).resolve()
    return any(resolved == held or held in resolved.parents for held in _HELD)


def remove_stale_temporaries(directory: str | Path) -> list[Path]:
    """Remove the temporaries a killed writer left in ``directory``; return them.

    Only in a directory this process holds the lock of (:func:`is_held`): no other
    afsmc-pin command writes there then, so every ``*.afsmc-tmp`` entry is stale. Elsewhere
    nothing is removed.
    """
    directory = Path(directory)
    if not directory.is_dir() or not is_held(directory):
        return []
    stale = [
        entry
        for entry in directory.iterdir()
        if entry.name.startswith(".") and entry.name.endswith(TEMPORARY_SUFFIX)
    ]
    for entry in stale:
        _remove(entry)
    return stale


def _holder_command() -> str:
    """The command line of this process, as the lock names it (at most 200 characters)."""
    words = [Path(sys.argv[0]).name if sys.argv and sys.argv[0] else "python", *sys.argv[1:]]
    if words[0] in ("cli.py", "__main__.py", "-c"):
        words[0] = "afsmc-pin"
    text = shlex.join(words).replace("\n", " ")
    return text if len(text) <= 200 else text[:197] + "..."


def _open_lock(lock_path: Path, key: str) -> int:
    """Open (create) the lock file without following a link; refuse anything but ours."""
    flags = os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        descriptor = os.open(lock_path, flags, 0o644)
    except OSError as error:
        if error.errno == errno.ELOOP:
            raise ConfigError(
                key,
                f"'{lock_path}' is a symbolic link, not a lock file of afsmc-pin (the lock "
                "is never followed: remove the link)",
            ) from None
        if error.errno in DISK_ERRNOS:
            raise OutputWriteError(lock_path, error.strerror or str(error)) from None
        raise ConfigError(key, f"cannot open '{lock_path}': {error.strerror}") from None
    info = os.fstat(descriptor)
    if not stat.S_ISREG(info.st_mode) or info.st_nlink != 1:
        os.close(descriptor)
        raise ConfigError(
            key,
            f"'{lock_path}' is not a lock file of afsmc-pin (a hard link or not a regular "
            "file): remove it",
        )
    return descriptor


def _read_lock(descriptor: int) -> bytes:
    return os.pread(descriptor, _LOCK_BYTES + 1, 0)


@contextlib.contextmanager
def locked_output_dir(path: str | Path, key: str = "--out") -> Iterator[Path]:
    """Create the results directory ``path`` and hold it for the ``with`` block.

    The lock is an exclusive ``flock`` on ``path/.afsmc-pin.lock``: the kernel releases it
    when the holder exits however it exits (SIGKILL included), so no stale lock remains.
    The lock file is never followed (a symbolic link there is refused) and is rewritten
    only if it holds a lock's content (a pid and a command line); it then names its holder.
    Stale temporaries of a killed writer are removed once the lock is held.

    Raises
    ------
    ConfigError
        If ``path`` cannot be a directory (see :func:`checked_output_dir`) or be created,
        or its lock file is a link or something else than a lock file.
    OutputDirectoryBusy
        If another process holds the directory (the message names it).
    """
    import fcntl

    directory = checked_output_dir(path, key)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        if error.errno in DISK_ERRNOS:
            raise OutputWriteError(directory, error.strerror or str(error)) from None
        raise ConfigError(key, f"cannot create '{directory}': {error.strerror}") from None
    lock_path = directory / LOCK_NAME
    descriptor = _open_lock(lock_path, key)
    try:
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            match = _LOCK_CONTENT.fullmatch(_read_lock(descriptor))
            holder = "pid unknown"
            if match is not None:
                pid, command = (
                    match.group(1).decode(),
                    (match.group(2) or b"").decode(errors="replace"),
                )
                holder = f"pid {pid}" + (f": {command.strip()}" if command.strip() else "")
            raise OutputDirectoryBusy(
                f"{key}: '{directory}' is being written by another afsmc-pin command "
                f"({holder}); wait for it to finish or choose another directory"
            ) from None
        content = _read_lock(descriptor)
        if content and _LOCK_CONTENT.fullmatch(content) is None:
            raise ConfigError(
                key,
                f"'{lock_path}' holds something else than a lock of afsmc-pin: not "
                "overwritten (remove it)",
            )
        with output_errors(lock_path):
            os.ftruncate(descriptor, 0)
            os.pwrite(descriptor, f"{os.getpid()} {_holder_command()}\n".encode(), 0)
        resolved = directory.resolve()
        _HELD[resolved] = _HELD.get(resolved, 0) + 1
        try:
            remove_stale_temporaries(directory)
            yield directory
        finally:
            _HELD[resolved] -= 1
            if not _HELD[resolved]:
                del _HELD[resolved]
            fcntl.flock(descriptor, fcntl.LOCK_UN)
    finally:
        os.close(descriptor)
