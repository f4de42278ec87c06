"""A pool of local worker processes (``--workers N``); a dead worker's tasks run again.

A worker that dies (killed, out of memory) breaks a ``ProcessPoolExecutor``: every task not
finished fails with ``BrokenProcessPool``. The pool is then made again and those tasks are
submitted again, up to :data:`MAX_POOL_RESTARTS` times, so no result is missing and none is
yielded twice.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from afsmc_pin.experiments.executors.executor import (
    Executor,
    ExecutorError,
    Task,
    checked_workers,
    stop_with_parent,
)

#: How many times a broken local pool is made again before the study gives up.
MAX_POOL_RESTARTS = 3


class ProcessExecutor(Executor):
    """A pool of ``workers`` local processes; a dead worker's tasks are run again.

    Parameters
    ----------
    workers : number of worker processes (1 to
        :data:`~afsmc_pin.experiments.executors.executor.MAX_LOCAL_WORKERS`); no more than there are
        tasks start.
    """

    def __init__(self, workers: int) -> None:
        self.workers = checked_workers(workers)
        self._pool: ProcessPoolExecutor | None = None

    @property
    def description(self) -> str:
        """``N local processes``."""
        return f"{self.workers} local process{'es' if self.workers > 1 else ''}"

    def _new_pool(self, tasks: int) -> ProcessPoolExecutor:
        self.close()
        self._pool = ProcessPoolExecutor(
            max_workers=max(1, min(self.workers, tasks)),
            initializer=stop_with_parent,
            initargs=(os.getpid(),),
        )
        return self._pool

    def run(self, tasks: Sequence[Task]) -> Iterator[tuple[int, Any]]:
        """Run the tasks on the pool; make the pool again if a worker dies.

        The first task of each :attr:`Task.kernels` key runs first (in parallel across
        keys), the others once those have finished: their kernels are then in the disk
        cache, compiled once rather than once per worker.
        """
        first: dict[str, int] = {}
        for index, task in enumerate(tasks):
            first.setdefault(task.kernels, index)
        compiling = sorted(first.values())
        rest = [index for index in range(len(tasks)) if index not in first.values()]
        if self._pool is None and tasks:  # sized for every task, not for the first wave
            self._new_pool(len(tasks))
        for wave in (compiling, rest):
            yield from self._run_indices(tasks, wave)

    def _run_indices(self, tasks: Sequence[Task], indices: list[int]) -> Iterator[tuple[int, Any]]:
        pending = list(indices)
        restarts = 0
        while pending:
            pool = self._new_pool(len(pending)) if self._pool is None else self._pool
            futures = {pool.submit(tasks[i].function, *tasks[i].args): i for i in pending}
            try:
                while futures:
                    finished, _ = wait(futures, return_when=FIRST_COMPLETED)
                    for future in sorted(finished, key=lambda f: futures[f]):
                        index = futures.pop(future)
                        result = future.result()
                        pending.remove(index)
                        yield index, result
            except BrokenProcessPool:
                restarts += 1
                if restarts > MAX_POOL_RESTARTS:
                    raise ExecutorError(
                        f"worker processes died {restarts} times; {len(pending)} task(s) not run"
                    ) from None
                self.close()

    def close(self) -> None:
        """Shut the pool down, cancelling tasks not started."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
