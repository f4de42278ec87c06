"""Tasks on dask.distributed: a new ``LocalCluster`` or an existing scheduler.

dask and distributed are imported here only, inside the functions (the optional extra
``[study]``). The scheduler reruns the tasks of a worker that dies; each task's key is
unique to the run, and earlier tasks get a higher priority, so the longest cases (sorted
first by the sweep) start first.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator, Sequence
from typing import Any

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.executor import Executor, ExecutorError, Task, stop_with_parent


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
