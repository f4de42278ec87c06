"""One process compiles a kernel, the others load it: a file lock per kernel around numba's compile.

With ``pytest -n 2`` both workers start on the same kernel families (the paper's arm, the
controllers of the registry) at about the same time, and without this each compiled every
kernel it needed itself, at the same moment as the other: the same 20-60 s of LLVM twice.
Here ``Dispatcher.compile`` of a cached package kernel first takes an exclusive ``flock`` on
``<kernel cache>/.compile_locks/<module>.<kernel>.lock``; numba's compile then looks in the
disk cache first, so a worker that waited for the other loads the machine code the other
just wrote instead of compiling it again (the cache keys are unchanged: the lock only
orders the compiles).

Locks nest the way compiles do (a kernel's compile compiles its callees, each under its own
lock). A process waits only for a kernel its own held kernels call, and calls have no
cycles, so two processes cannot wait for each other. A process already holding a kernel's
lock (a second signature compiled inside the first) takes it again without waiting.
Importing the module installs the lock (``tests/conftest.py`` imports it first).
"""

from __future__ import annotations

import fcntl
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from numba.core import dispatcher as numba_dispatcher
from numba.core import sigutils
from numba.core.compiler_lock import global_compiler_lock

from afsmc_pin.compiled import cache_root

#: Lock paths this process holds, with how many times (a compile inside a compile).
_held: dict[Path, int] = {}


def _lock_path(function: Any) -> Path:
    name = f"{function.__module__}.{function.__qualname__}".replace("<", "_").replace(">", "_")
    return cache_root() / ".compile_locks" / f"{name}.lock"


@contextmanager
def _exclusive(path: Path) -> Iterator[None]:
    """The lock of ``path`` for this process; called under numba's (re-entrant) compiler lock.

    numba's lock first: the threads of one process compile one at a time anyway, so only
    processes wait on the file lock, and a thread never holds it while another thread of
    its process holds the compiler lock.
    """
    descriptor = None
    if path in _held:
        _held[path] += 1
    else:
        path.parent.mkdir(parents=True, exist_ok=True)
        descriptor = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        fcntl.flock(descriptor, fcntl.LOCK_EX)
        _held[path] = 1
    try:
        yield
    finally:
        _held[path] -= 1
        if _held[path] == 0:
            del _held[path]
        if descriptor is not None:
            fcntl.flock(descriptor, fcntl.LOCK_UN)
            os.close(descriptor)


_compile = numba_dispatcher.Dispatcher.compile


def _compile_once(self: Any, sig: Any) -> Any:
    function = getattr(self, "py_func", None)
    if (
        function is None
        or not str(getattr(function, "__module__", "")).startswith("afsmc_pin.")
        or isinstance(self._cache, numba_dispatcher.NullCache)
        or tuple(sigutils.normalize_signature(sig)[0]) in self.overloads
    ):
        return _compile(self, sig)
    with global_compiler_lock, _exclusive(_lock_path(function)):
        return _compile(self, sig)


def install() -> None:
    """Route numba's compile of the package's cached kernels through the lock (idempotent)."""
    if numba_dispatcher.Dispatcher.compile is not _compile_once:
        numba_dispatcher.Dispatcher.compile = _compile_once  # type: ignore[method-assign]


install()
