"""Tasks on dask.distributed: a new ``LocalCluster`` or an existing scheduler.

dask and distributed are imported here only, inside the functions (the optional extra
``[study]``). The scheduler reruns the tasks of a worker that dies; each task's key is
unique to the run, and earlier tasks get a higher priority, so the longest cases (sorted
first by the sweep) start first.

A scheduler address is checked before anything connects (:func:`checked_scheduler_address`),
and the port is asked whether it is a dask scheduler (:func:`probe_scheduler`): a scheduler
greets a new connection with its handshake at once; a port that stays silent, closes, or
answers anything else (an HTTP server) is a one-line error within
:data:`HANDSHAKE_TIMEOUT`, before dask's client would wait on it or read a web page's bytes
as a message length. The worker processes of a ``LocalCluster`` ignore Ctrl-C: the
terminal's SIGINT reaches the whole process group, and the command, not each worker, stops
the study (the workers go with the cluster, and with their parent if it dies). When the
command closes its cluster, a worker's heartbeat may find the scheduler gone first: that
expected failure is not logged (:class:`ShutdownHeartbeat`), so a Ctrl-C prints one line.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import socket
import struct
import uuid
from collections.abc import Iterator, Sequence
from typing import Any, NamedTuple
from urllib.parse import urlsplit

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.executors.executor import Executor, ExecutorError, Task, stop_with_parent

#: Address schemes a scheduler is reached by.
SCHEMES = ("tcp", "tls")
#: dask's default scheduler port.
DEFAULT_PORT = 8786
#: Seconds to connect to a scheduler, and again to get its first message (its handshake).
CONNECT_TIMEOUT = 10.0
HANDSHAKE_TIMEOUT = 5.0
#: Largest first message a scheduler's handshake can be [bytes] (a real one is under 100).
_HANDSHAKE_BYTES = 1 << 16


class SchedulerAddress(NamedTuple):
    """A checked scheduler address: ``scheme://host:port``."""

    scheme: str
    host: str
    port: int

    def __str__(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"{self.scheme}://{host}:{self.port}"


def checked_scheduler_address(text: str) -> SchedulerAddress:
    """``--scheduler``: ``tcp://host:port`` (or ``tls://``; the port defaults to 8786).

    Raises
    ------
    ConfigError
        Naming ``--scheduler``, the value and the form allowed.
    """
    form = "give tcp://host:port, e.g. tcp://127.0.0.1:8786"
    scheme, sep, _ = text.partition("://")
    if not sep:
        raise ConfigError("--scheduler", f"'{text}' is not an address: {form}")
    if scheme not in SCHEMES:
        raise ConfigError(
            "--scheduler",
            f"'{text}': unknown scheme '{scheme}' (allowed: {', '.join(SCHEMES)}); {form}",
        )
    parts = urlsplit(text)
    try:
        port = parts.port
    except ValueError:
        raise ConfigError(
            "--scheduler", f"'{text}': the port is not a number 1-65535; {form}"
        ) from None
    host = parts.hostname or ""
    if not host or parts.path not in ("", "/") or parts.query or parts.username:
        raise ConfigError("--scheduler", f"'{text}' is not host:port; {form}")
    if port == 0:
        raise ConfigError("--scheduler", f"'{text}': the port is not a number 1-65535; {form}")
    return SchedulerAddress(scheme, host, DEFAULT_PORT if port is None else port)


def probe_scheduler(address: SchedulerAddress) -> None:
    """Check that a dask scheduler listens at ``address``, within the timeouts above.

    Over ``tcp`` the scheduler's handshake is read: dask frames a message as an 8-byte
    little-endian length, then the frames; the handshake is a small msgpack mapping naming
    the ``pickle-protocol``. Over ``tls`` the connection alone is checked (the greeting is
    encrypted).

    Raises
    ------
    ExecutorError
        One line: unreachable, silent, closed, or not a dask scheduler.
    """
    where = f"the dask scheduler '{address}'"
    try:
        connection = socket.create_connection((address.host, address.port), CONNECT_TIMEOUT)
    except socket.gaierror as error:
        raise ExecutorError(f"cannot reach {where}: unknown host ({error.strerror})") from None
    except TimeoutError:
        raise ExecutorError(
            f"cannot reach {where}: no answer within {CONNECT_TIMEOUT:g} s"
        ) from None
    except OSError as error:
        raise ExecutorError(f"cannot reach {where}: {error.strerror or error}") from None
    with connection:
        if address.scheme != "tcp":
            return
        connection.settimeout(HANDSHAKE_TIMEOUT)
        greeting = b""
        try:
            while len(greeting) < 8:
                chunk = connection.recv(_HANDSHAKE_BYTES)
                if not chunk:
                    break
                greeting += chunk
        except TimeoutError:
            raise ExecutorError(
                f"{where} accepted the connection but sent no dask handshake within "
                f"{HANDSHAKE_TIMEOUT:g} s: it is not a dask scheduler (start one with "
                "'dask scheduler')"
            ) from None
        except OSError as error:
            raise ExecutorError(f"cannot reach {where}: {error.strerror or error}") from None
        if len(greeting) < 8:
            raise ExecutorError(
                f"{where} closed the connection without a dask handshake: it is not a dask "
                "scheduler"
            )
        (length,) = struct.unpack("<Q", greeting[:8])
        if greeting.startswith(b"HTTP/"):
            raise ExecutorError(f"{where} answers HTTP: it is a web server, not a dask scheduler")
        if not 0 < length <= _HANDSHAKE_BYTES:
            raise ExecutorError(
                f"{where} sent something other than a dask handshake: it is not a dask scheduler"
            )


@contextlib.contextmanager
def _sigint_ignored() -> Iterator[None]:
    """SIGINT ignored while processes are started: they inherit it (Ctrl-C spares them)."""
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


class DaskExecutor(Executor):
    """Tasks on dask.distributed: a new ``LocalCluster`` or an existing scheduler.

    Parameters
    ----------
    workers : worker processes of the ``LocalCluster`` (ignored with ``scheduler``).
    scheduler : address of a running scheduler, e.g. ``tcp://host:8786`` (checked and
        probed first, see the module docstring); None starts a ``LocalCluster`` of
        ``workers`` single-threaded processes (no dashboard), stopped by :meth:`close`.
    """

    def __init__(self, workers: int = 1, scheduler: str | None = None) -> None:
        address = None if scheduler is None else checked_scheduler_address(scheduler)
        try:
            import distributed
        except ImportError:
            raise ConfigError(
                "--scheduler",
                "dask.distributed is not installed (pip install 'afsmc_pin[study]')",
            ) from None
        self._cluster: Any = None
        self.client: Any = None
        self.scheduler = None if address is None else str(address)
        try:
            if address is None:
                with _sigint_ignored():
                    self._cluster = distributed.LocalCluster(
                        n_workers=workers,
                        threads_per_worker=1,
                        processes=True,
                        dashboard_address=None,
                        # The scheduler serves HTTP even without a dashboard, on 8787 by
                        # default: a second study would warn of a port in use. A free
                        # port, on the loopback only.
                        scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                        memory_limit=0,
                        silence_logs=40,  # logging.ERROR
                    )
                self.client = distributed.Client(self._cluster)
                self.client.register_plugin(ParentWatch(), name="afsmc-parent-watch")
            else:
                probe_scheduler(address)
                self.client = distributed.Client(str(address), timeout=CONNECT_TIMEOUT)
        except (OSError, ValueError) as error:
            self.close()
            reason = str(error).splitlines()[0] if str(error) else type(error).__name__
            raise ExecutorError(
                f"cannot reach the dask scheduler '{scheduler}': {reason}"
            ) from None
        except BaseException:
            self.close()
            raise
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
    that process's child, so it watches its parent pid (:func:`stop_with_parent`). It also
    ignores SIGINT: a Ctrl-C in the terminal reaches every process of the group, and the
    command that owns the cluster stops it (else each worker prints its own traceback).
    """

    def setup(self, worker: Any) -> None:
        """Start the watch in the worker process; ignore Ctrl-C there."""
        with contextlib.suppress(ValueError):  # not the main thread: nothing to replace
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        logging.getLogger("distributed.worker").addFilter(ShutdownHeartbeat())
        stop_with_parent(os.getppid())


class ShutdownHeartbeat(logging.Filter):
    """Drops a LocalCluster worker's "Failed to communicate with scheduler during heartbeat".

    The scheduler of a LocalCluster lives in the command's process and goes only when the
    command closes the cluster (or dies, and the workers with it): a heartbeat that fails
    then is the shutdown racing the worker's timer, and its traceback is noise. Installed
    by :class:`ParentWatch`, so only in the workers of a cluster this executor started.
    """

    def filter(self, record: logging.LogRecord) -> bool:
        """False for the heartbeat failure, True for every other record."""
        return not record.getMessage().startswith("Failed to communicate with scheduler")
