"""The study executor: where a study's tasks run, one interface for every study.

A study is data: each :class:`Task` is a module-level function and small, picklable
arguments (a config mapping, a case), and its result is a small record (status, metrics).
:meth:`Executor.run` starts the tasks in the order given and yields ``(index, result)`` as
each finishes; callers order the results by index, so a study's results do not depend on
the number of workers or on the order tasks finish in. :func:`make_executor` picks one:

- :class:`~afsmc_pin.experiments.executors.serial.SerialExecutor`: in this process
  (``--workers 1``).
- :class:`~afsmc_pin.experiments.executors.process_pool.ProcessExecutor`: a pool of local worker
  processes (``--workers N``); a worker that dies has its tasks run again.
- :class:`~afsmc_pin.experiments.executors.dask_cluster.DaskExecutor`: dask.distributed, a
  ``LocalCluster`` (``--dask --workers N``) or an existing scheduler (``--scheduler
  tcp://host:8786``).

Local worker processes stop within :data:`PARENT_POLL_PERIOD` when their parent dies
(:func:`stop_with_parent`).
"""

from __future__ import annotations

import os
import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Sequence
from typing import Any, NamedTuple

from afsmc_pin.exceptions import AfsmcError, ConfigError

#: How often a local worker process checks that its parent is alive [s].
PARENT_POLL_PERIOD = 0.2
#: Most local worker processes (``--workers``): four per CPU core; more only queue.
MAX_LOCAL_WORKERS = 4 * (os.cpu_count() or 1)


class ExecutorError(AfsmcError):
    """The workers could not be started or reached, or kept dying."""


class Task(NamedTuple):
    """One unit of work: ``function(*args)`` in a worker.

    Attributes
    ----------
    function : a module-level function (sent to workers by reference).
    args : plain, picklable arguments.
    kernels : which compiled kernels the task needs (tasks with the same key share them;
        e.g. the controller, plant and contact types of a case). A pool of local processes
        runs the first task of each key before the others: those compile the kernels once,
        into the disk cache, and the rest load them (every worker compiling the same
        kernels at once took a cold ``acceptance --workers 2`` 12 min 27 s).
    """

    function: Callable[..., Any]
    args: tuple[Any, ...]
    kernels: str = ""


class Executor(ABC):
    """Runs tasks, yielding ``(index, result)`` as each finishes.

    Use as a context manager (workers are stopped on exit).
    """

    #: Number of workers (for messages).
    workers: int = 1

    @abstractmethod
    def run(self, tasks: Sequence[Task]) -> Iterator[tuple[int, Any]]:
        """Start ``tasks`` in order; yield each one's index and result as it finishes."""

    @property
    def description(self) -> str:
        """One phrase saying where the tasks run, e.g. ``2 local processes``."""
        return f"{self.workers} worker(s)"

    @abstractmethod
    def close(self) -> None:
        """Stop the workers (idempotent)."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def checked_workers(workers: int) -> int:
    """``workers`` if it is in 1..:data:`MAX_LOCAL_WORKERS`, else a ConfigError naming it."""
    if not 1 <= workers <= MAX_LOCAL_WORKERS:
        raise ConfigError(
            "--workers",
            f"must be at least 1 and at most {MAX_LOCAL_WORKERS} (4 per CPU core of this "
            f"machine; got {workers})",
        )
    return workers


def make_executor(
    workers: int = 1, scheduler: str | None = None, dask: bool = False, tasks: int | None = None
) -> Executor:
    """The executor for ``--workers N`` / ``--scheduler ADDRESS``.

    Parameters
    ----------
    workers : number of local worker processes (1: this process, unless ``dask``), at most
        :data:`MAX_LOCAL_WORKERS`.
    scheduler : a dask scheduler address (``tcp://host:port``); given, the tasks go to that
        cluster (checked and reached before anything runs, see
        :func:`~afsmc_pin.experiments.executors.dask_cluster.checked_scheduler_address`).
    dask : use a dask ``LocalCluster`` of ``workers`` processes instead of a process pool.
    tasks : how many tasks will run, if known: no more local workers than that start.
    """
    checked_workers(workers)
    if tasks is not None:
        workers = max(1, min(workers, tasks))
    from afsmc_pin.experiments.executors.dask_cluster import DaskExecutor
    from afsmc_pin.experiments.executors.process_pool import ProcessExecutor
    from afsmc_pin.experiments.executors.serial import SerialExecutor

    if scheduler is not None:
        return DaskExecutor(workers, scheduler)
    if dask:
        return DaskExecutor(workers)
    return SerialExecutor() if workers == 1 else ProcessExecutor(workers)


# ---------------------------------------------------------------------- parent watch
def stop_with_parent(parent_pid: int) -> None:
    """In a worker process: exit as soon as ``parent_pid`` is no longer our parent.

    A daemon thread polls :func:`os.getppid` every :data:`PARENT_POLL_PERIOD`; when the
    parent dies the process is re-parented and exits at once (no cleanup to wait for: the
    parent that would have read the results is gone).
    """

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(PARENT_POLL_PERIOD)
        os._exit(1)

    threading.Thread(target=watch, name="afsmc-parent-watch", daemon=True).start()
