"""Nothing lost: a study's finished tasks in an append-only journal, files replaced atomically.

A study (sweep, comparison, Monte Carlo) appends one JSON line per finished task to
``results.jsonl`` as it finishes, flushed and fsynced, so a study killed at any point keeps
every task that finished; ``--resume`` reads the journal back and runs only the rest. A
line cut short by the kill is ignored (its task runs again). Each record carries the key of
its task's config, so a record of another config (the study file changed) is not reused.

Tables derived from the journal (``results.csv``, ``rows.csv``) are written atomically
(:mod:`afsmc_pin.output_files`), so a reader sees the old file or the new one, never half of
one. A full disk while a record is appended is an
:class:`~afsmc_pin.output_files.OutputWriteError` (the records before it are kept).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from pathlib import Path
from typing import Any

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.output_files import atomic_write_text, output_errors

#: The journal's file name inside a study's results directory.
JOURNAL_NAME = "results.jsonl"


def task_key(data: Any) -> str:
    """A short, stable digest of a task's inputs (JSON with sorted keys)."""
    text = json.dumps(data, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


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
        atomic_write_text(
            self.path,
            "".join(json.dumps(r, default=_json_default) + "\n" for r in self.records.values()),
        )
        with output_errors(self.path):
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
        with output_errors(self.path):
            self._stream.write(json.dumps(record, default=_json_default) + "\n")
            self._stream.flush()
            os.fsync(self._stream.fileno())

    def close(self) -> None:
        """Close the file (a record it could not write is reported by :meth:`append`)."""
        with contextlib.suppress(OSError):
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
