"""The executor that runs a study's tasks in this process (``--workers 1``)."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

from afsmc_pin.experiments.executors.executor import Executor, Task


class SerialExecutor(Executor):
    """Runs every task in this process, in order."""

    workers = 1

    @property
    def description(self) -> str:
        """The phrase ``this process``."""
        return "this process"

    def run(self, tasks: Sequence[Task]) -> Iterator[tuple[int, Any]]:
        """Run the tasks one after the other."""
        for index, task in enumerate(tasks):
            yield index, task.function(*task.args)

    def close(self) -> None:
        """Nothing to stop: there are no workers."""
