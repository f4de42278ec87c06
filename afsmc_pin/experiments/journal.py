"""Nothing lost: a study's finished tasks in an append-only journal, files replaced atomically.

A study (sweep, comparison, Monte Carlo) appends one JSON line per finished task to
``results.jsonl`` as it finishes, flushed and fsynced, so a study killed at any point keeps
every task that finished; ``--resume`` reads the journal back and runs only the rest. A
line cut short by the kill is ignored (its task runs again). Each record carries the key of
its task's config, so a record of another config (the study file changed) is not reused.

Tables derived from the journal (``results.csv``, ``rows.csv``) are written with
:func:`write_atomically`: a temporary file in the same directory, then ``os.replace``, so a
reader sees the old file or the new one, never half of one.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

from afsmc_pin.exceptions import ConfigError

#: The journal's file name inside a study's results directory.
JOURNAL_NAME = "results.jsonl"


def task_key(data: Any) -> str:
    """A short, stable digest of a task's inputs (JSON with sorted keys)."""
    text = json.dumps(data, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _temporary(path: Path) -> Path:
    return path.with_name(f".{path.name}.tmp-{os.getpid()}")


def write_atomically(path: Path, write: Callable[[TextIO], object]) -> Path:
    """Write a text file through ``write(stream)`` into a temporary file, then rename it."""
    path = Path(path)
    temporary = _temporary(path)
    try:
        with temporary.open("w", newline="") as stream:
            write(stream)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)
    return path


def write_text_atomically(path: Path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (see :func:`write_atomically`)."""
    return write_atomically(path, lambda stream: stream.write(text))


def replace_directory(temporary: Path, path: Path) -> None:
    """Move a fully written ``temporary`` directory to ``path``, replacing what was there."""
    if path.exists():
        shutil.rmtree(path)
    os.replace(temporary, path)


class Journal:
    """The append-only record of a study's finished tasks.

    Parameters
    ----------
    path : the journal file (created with its directory).
    resume : keep the records already in the file; otherwise start an empty journal.
    """

    def __init__(self, path: Path, resume: bool) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.records: dict[str, dict[str, Any]] = self._read() if resume else {}
        # Rewritten with the whole records only: a torn last line does not stay in the middle.
        write_text_atomically(
            self.path,
            "".join(json.dumps(r, default=_json_default) + "\n" for r in self.records.values()),
        )
        self._stream = self.path.open("a")

    def _read(self) -> dict[str, dict[str, Any]]:
        if not self.path.is_file():
            return {}
        records: dict[str, dict[str, Any]] = {}
        try:
            lines = self.path.read_text().splitlines()
        except UnicodeDecodeError:
            raise ConfigError("--resume", f"'{self.path}' is not a results journal") from None
        for number, line in enumerate(lines, start=1):
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                if number == len(lines):
                    continue  # the last line, cut short by a kill: that task runs again
                raise ConfigError(
                    "--resume", f"'{self.path}' line {number} is not a JSON record"
                ) from None
            if not isinstance(record, dict) or "id" not in record or "key" not in record:
                raise ConfigError(
                    "--resume", f"'{self.path}' line {number} is not a results record"
                )
            records[str(record["id"])] = record
        return records

    def done(self, task_id: str, key: str) -> dict[str, Any] | None:
        """The record of ``task_id`` if it finished with the same inputs ``key``, else None."""
        record = self.records.get(task_id)
        return record if record is not None and record["key"] == key else None

    def append(self, task_id: str, key: str, result: dict[str, Any]) -> None:
        """Record a finished task: one JSON line, flushed and fsynced before returning."""
        record = {"id": task_id, "key": key, **result}
        self.records[task_id] = record
        self._stream.write(json.dumps(record, default=_json_default) + "\n")
        self._stream.flush()
        os.fsync(self._stream.fileno())

    def close(self) -> None:
        """Close the file."""
        self._stream.close()

    def __enter__(self) -> Journal:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _json_default(value: Any) -> Any:
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")
