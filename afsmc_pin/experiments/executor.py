"""One executor for every study: this process, a local process pool, or dask.distributed.

A study is data: each :class:`Task` is a module-level function and small, picklable
arguments (a config mapping, a case), and its result is a small record (status, metrics).
:meth:`Executor.run` starts the tasks in the order given and yields ``(index, result)`` as
each finishes; callers order the results by index, so a study's results do not depend on
the number of workers or on the order tasks finish in.

- :class:`SerialExecutor`: in this process (``--workers 1``).
- :class:`ProcessExecutor`: a pool of local worker processes (``--workers N``). A worker
  that dies (killed, out of memory) breaks the pool: the pool is made again and the tasks
  that had not finished are run again, so no result is missing or duplicated.
- :class:`DaskExecutor`: a ``dask.distributed`` cluster, either a ``LocalCluster`` of N
  single-threaded worker processes or an existing scheduler (``--scheduler
  tcp://host:8786``). The scheduler reruns the tasks of a worker that dies.

Workers of a parent that dies (SIGKILL, a lost terminal) stop within
:data:`PARENT_POLL_PERIOD`: each local worker process polls its parent's pid.
"""

from __future__ import annotations

import os
import threading
import time
import uuid
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, NamedTuple

from afsmc_pin.exceptions import AfsmcError, ConfigError

#: How often a local worker process checks that its parent is alive [s].
PARENT_POLL_PERIOD = 0.2
#: How many times a broken local pool is made again before the study gives up.
MAX_POOL_RESTARTS = 3


class ExecutorError(AfsmcError):
    """The workers could not be started or reached, or kept dying."""


class Task(NamedTuple):
    """One unit of work: ``function(*args)`` in a worker.

    Attributes
    ----------
    function : a module-level function (sent to workers by reference).
    args : plain, picklable arguments.
    """

    function: Callable[..., Any]
    args: tuple[Any, ...]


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

    def close(self) -> None:  # noqa: B027 (nothing to stop by default)
        """Stop the workers (idempotent)."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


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


class ProcessExecutor(Executor):
    """A pool of ``workers`` local processes; a dead worker's tasks are run again.

    Parameters
    ----------
    workers : number of worker processes (at least 1).
    """

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise ConfigError("--workers", f"must be at least 1 (got {workers})")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None

    @property
    def description(self) -> str:
        """``N local processes``."""
        return f"{self.workers} local process{'es' if self.workers > 1 else ''}"

    def _new_pool(self) -> ProcessPoolExecutor:
        self.close()
        self._pool = ProcessPoolExecutor(
            max_workers=self.workers, initializer=stop_with_parent, initargs=(os.getpid(),)
        )
        return self._pool

    def run(self, tasks: Sequence[Task]) -> Iterator[tuple[int, Any]]:
        """Run the tasks on the pool; make the pool again if a worker dies."""
        pending = list(range(len(tasks)))
        restarts = 0
        while pending:
            pool = self._new_pool() if self._pool is None else self._pool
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


class DaskExecutor(Executor):
    """Tasks on dask.distributed: a new ``LocalCluster`` or an existing scheduler.

    Parameters
    ----------
    workers : worker processes of the ``LocalCluster`` (ignored with ``scheduler``).
    scheduler : address of a running scheduler, e.g. ``tcp://host:8786``; None starts a
        ``LocalCluster`` of ``workers`` single-threaded processes (no dashboard), stopped
        by :meth:`close`.
    """

    def __init__(self, workers: int = 1, scheduler: str | None = None) -> None:
        try:
            import distributed
        except ImportError:
            raise ConfigError(
                "--scheduler",
                "dask.distributed is not installed (pip install 'afsmc_pin[study]')",
            ) from None
        self._cluster: Any = None
        self.scheduler = scheduler
        try:
            if scheduler is None:
                self._cluster = distributed.LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    memory_limit=0,
                    silence_logs=40,  # logging.ERROR
                )
                self.client = distributed.Client(self._cluster)
                self.client.register_plugin(ParentWatch(), name="afsmc-parent-watch")
            else:
                self.client = distributed.Client(scheduler, timeout=10)
        except OSError as error:
            self.close()
            raise ExecutorError(f"cannot reach the dask scheduler '{scheduler}': {error}") from None
        self.workers = len(self.client.scheduler_info()["workers"]) or workers

    @property
    def description(self) -> str:
        """``dask LocalCluster of N processes`` or ``dask scheduler ADDRESS (N workers)``."""
        if self.scheduler is None:
            return f"dask LocalCluster of {self.workers} process(es)"
        return f"dask scheduler {self.scheduler} ({self.workers} worker(s))"

    def run(self, tasks: Sequence[Task]) -> Iterator[tuple[int, Any]]:
        """Submit every task (earlier ones first in priority); yield them as they finish."""
        import distributed

        token = uuid.uuid4().hex[:8]
        futures = {
            self.client.submit(
                task.function,
                *task.args,
                key=f"afsmc-{token}-{index}",
                pure=False,
                priority=len(tasks) - index,
            ): index
            for index, task in enumerate(tasks)
        }
        try:
            for future in distributed.as_completed(futures):
                yield futures[future], future.result()
        finally:
            for future in futures:
                future.release()

    def close(self) -> None:
        """Close the client, and the LocalCluster if this executor started it."""
        client = getattr(self, "client", None)
        if client is not None:
            client.close()
            self.client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None


def make_executor(workers: int = 1, scheduler: str | None = None, dask: bool = False) -> Executor:
    """The executor for ``--workers N`` / ``--scheduler ADDRESS``.

    Parameters
    ----------
    workers : number of local worker processes (1: this process, unless ``dask``).
    scheduler : a dask scheduler address; given, the tasks go to that cluster.
    dask : use a dask ``LocalCluster`` of ``workers`` processes instead of a process pool.
    """
    if workers < 1:
        raise ConfigError("--workers", f"must be at least 1 (got {workers})")
    if scheduler is not None:
        if "://" not in scheduler:
            raise ConfigError(
                "--scheduler", f"'{scheduler}' is not an address like tcp://host:8786"
            )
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


def _dask_plugin_base() -> type:
    try:
        from distributed.diagnostics.plugin import WorkerPlugin
    except ImportError:  # dask not installed: DaskExecutor refuses to start anyway
        return object
    return WorkerPlugin


class ParentWatch(_dask_plugin_base()):  # type: ignore[misc]
    """Dask worker plugin: a worker process of a LocalCluster stops when its parent dies.

    The LocalCluster's nannies live in the process that started it; each worker process is
    that process's child, so it watches its parent pid (:func:`stop_with_parent`).
    """

    def setup(self, worker: Any) -> None:
        """Start the watch in the worker process."""
        stop_with_parent(os.getppid())
