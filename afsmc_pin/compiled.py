"""The one way the hot path compiles a kernel: numba, cached on disk, NumPy's float rules.

A kernel lives beside the equation it computes (``sliding_surface.py`` holds eq. 13's
kernel, ``tsk_fuzzy.py`` eq. 31's...), and the Python API of that module calls the same
kernel: there is no second, "fast" copy of an equation. ``cache=True`` writes the machine
code to a per-user cache (:func:`cache_root`), so only the first run on a machine
compiles; ``error_model='numpy'`` gives inf/NaN on a division by zero, as NumPy does, and
no ``fastmath``, so that results match the NumPy expressions to the last bit or so.

numba is imported when the first kernel module is, never by ``afsmc-pin --help``.

**Inlining is LLVM's, not numba's.** ``@kernel(inline=True)`` and ``@layout`` compile with
``forceinline=True`` (LLVM's ``alwaysinline``): the caller gets the same inlined machine
code as numba's IR inlining (``inline="always"``) gave, at a fraction of the compile time
(numba's IR inliner re-typed every callee at every call site, recursively: 84 s of the 95 s
cold compile of the paper's run went into it; see ``docs/developer/compile_time.md``).

**The cache is keyed per module and its dependencies.** numba's own cache notices an edit of
a kernel's file, not of the kernels it calls in other files (an edited ``sliding_surface``
would leave ``afsmc_step`` running its old machine code). :class:`KernelCacheLocator` gives
every kernel of a package module the *source stamp* :func:`module_stamp`: a hash of the
module's code and of the code of the package modules it imports (kernel modules
transitively), with docstrings and comments left out. Editing one module recompiles that
module's kernels and those of its dependents, nothing else; a docstring or comment edit
recompiles nothing; a checkout's new file times change nothing.

**Kernels can be shipped compiled.** A kernel missing from the machine's cache is looked up
in :func:`prebuilt_root` (``afsmc_pin/prebuilt_kernels``, built for a generic x86-64 CPU
with ``python benchmarks/prebuild_kernels.py`` before the wheel is built) before it is
compiled: a fresh machine's first run then loads instead of compiling. The same source
stamps, numba version and Python bytecode must match, else the kernel compiles as usual
(:class:`KernelCache`).
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import re
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import numba
import numba.core.event
from numba.core import caching, typeinfer
from numba.core.registry import CPUDispatcher

F = TypeVar("F", bound=Callable[..., Any])

PACKAGE = Path(__file__).resolve().parent
#: Marks a module that defines kernels (its imports are followed transitively).
KERNEL_MARKERS = ("@kernel", "@layout")
#: ``from afsmc_pin.a.b import ...`` / ``import afsmc_pin.a.b``: a package module imported.
_IMPORT = re.compile(r"^\s*(?:from|import)\s+afsmc_pin((?:\.\w+)+)", re.MULTILINE)


def cache_root() -> Path:
    """Where compiled kernels are cached: one sub-directory per package module.

    ``$NUMBA_CACHE_DIR/afsmc_pin`` if set, else ``$XDG_CACHE_HOME/afsmc_pin/kernels``
    (``~/.cache``).
    """
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"]) / "afsmc_pin"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache")
    return Path(base) / "afsmc_pin" / "kernels"


def prebuilt_root() -> Path | None:
    """Where kernels compiled ahead of time are shipped, if anywhere (same layout as the cache).

    ``$AFSMC_PIN_PREBUILT_KERNELS`` if set (empty: none), else ``afsmc_pin/prebuilt_kernels``.
    """
    chosen = os.environ.get("AFSMC_PIN_PREBUILT_KERNELS")
    if chosen is not None:
        return Path(chosen) if chosen else None
    return PACKAGE / "prebuilt_kernels"


#: The CPU the shipped kernels are compiled for (``NUMBA_CPU_NAME``; no ISA extension beyond
#: x86-64's SSE2: they run on any CPU of their architecture).
PREBUILT_CPU = "generic"


def _code_digest(path: Path, package: Path) -> tuple[str, list[str], bool]:
    """A module's code digest (docstrings and comments left out), its imports, kernel or not.

    The imports are paths relative to the package.
    """
    source = path.read_text(encoding="utf-8")
    tree = ast.parse(source)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (
            isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
            and body
            and isinstance(body[0], ast.Expr)
            and isinstance(body[0].value, ast.Constant)
            and isinstance(body[0].value.value, str)
        ):
            body[0] = ast.Pass()
    digest = hashlib.sha256(ast.dump(tree).encode()).hexdigest()
    imports = []
    for match in _IMPORT.finditer(source):
        parts = match.group(1).strip(".").split(".")
        for candidate in (package.joinpath(*parts).with_suffix(".py"),
                          package.joinpath(*parts, "__init__.py")):  # fmt: skip
            if candidate.is_file():
                imports.append(str(candidate.relative_to(package)))
                break
    return digest, imports, any(marker in source for marker in KERNEL_MARKERS)


class _SourceDigests:
    """:func:`_code_digest` of each module, memoised on disk by file time and size.

    Parsing the ~30 modules a kernel depends on costs ~0.2 s; a warm run reads one small
    JSON file instead (``<cache root>/sources.json``, rewritten atomically when it changes).
    """

    def __init__(self) -> None:
        self._entries: dict[str, list[Any]] | None = None
        self._changed = False

    def _path(self) -> Path:
        return cache_root() / "sources.json"

    def get(self, path: Path, package: Path) -> tuple[str, list[str], bool]:
        if self._entries is None:
            try:
                self._entries = json.loads(self._path().read_text(encoding="utf-8"))
            except (OSError, ValueError):
                self._entries = {}
        status = path.stat()
        key = str(path)
        entry = self._entries.get(key)
        if entry is None or entry[:2] != [status.st_mtime_ns, status.st_size]:
            entry = [status.st_mtime_ns, status.st_size, *_code_digest(path, package)]
            self._entries[key] = entry
            self._save()
        return entry[2], entry[3], entry[4]

    def _save(self) -> None:
        target = self._path()
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            temporary = target.with_name(f"{target.name}.{os.getpid()}.tmp")
            temporary.write_text(json.dumps(self._entries), encoding="utf-8")
            os.replace(temporary, target)
        except OSError:
            pass  # a read-only cache: digests are recomputed next time


_DIGESTS = _SourceDigests()


def _module_code(path: Path, package: Path) -> tuple[str, list[str], bool]:
    return _DIGESTS.get(path, package)


def module_dependencies(path: Path, package: Path = PACKAGE) -> list[Path]:
    """``path`` and the package modules whose code its kernels may compile in.

    Its direct package imports (constants, kernels) and, transitively, the imports of every
    kernel module among them (the kernels it calls call theirs). Sorted, ``path`` included.
    """
    path = Path(path).resolve()
    seen = {path}
    pending = [path]
    while pending:
        module = pending.pop()
        _, imports, is_kernel_module = _module_code(module, package)
        if module != path and not is_kernel_module:
            continue
        for name in imports:
            imported = package / name
            if imported not in seen:
                seen.add(imported)
                pending.append(imported)
    return sorted(seen)


def module_stamp(path: Path, package: Path = PACKAGE) -> str:
    """The source stamp of a module's kernels: the digest of :func:`module_dependencies`."""
    digest = hashlib.sha256()
    for module in module_dependencies(path, package):
        digest.update(str(module.relative_to(package)).encode() + b"\0")
        digest.update(_module_code(module, package)[0].encode() + b"\0")
    return digest.hexdigest()


class KernelCacheLocator(caching._CacheLocator):
    """numba's cache locator for the package's kernels (:func:`module_stamp`, :func:`cache_root`).

    A kernel is cached in ``<cache root>/<module path>/<stamp>``: versions of a module (two
    branches, two worktrees) keep their machine code side by side. The index of a kernel is
    named by its qualified name alone (numba's default adds the line number, so that a
    docstring edit above a kernel would miss the cache).
    """

    #: Stamps of the modules seen in this process, and the cache directories found writable
    #: (a module's kernels share both: computed and checked once, not once per kernel).
    _stamps: dict[Path, str] = {}
    _writable: set[str] = set()

    def __init__(self, py_func: Callable[..., Any], py_file: str) -> None:
        self._py_file = py_file
        path = Path(py_file).resolve()
        if path not in self._stamps:
            self._stamps[path] = module_stamp(path)
        self._stamp = self._stamps[path]
        #: the module's path in the package, without ``.py``: its directory in a cache
        self.relative_parts = path.relative_to(PACKAGE).with_suffix("").parts
        self._cache_path = str(cache_root().joinpath(*self.relative_parts, self._stamp[:16]))

    def get_cache_path(self) -> str:
        """The directory of this version of the module."""
        return self._cache_path

    def get_source_stamp(self) -> str:
        """:func:`module_stamp` of the kernel's module."""
        return self._stamp

    def get_disambiguator(self) -> str:
        """Qualified names are unique in a module: nothing to add."""
        return "k"

    def ensure_cache_path(self) -> None:
        """Create the directory and check it is writable (once per directory and process)."""
        if self._cache_path not in self._writable:
            super().ensure_cache_path()
            self._writable.add(self._cache_path)

    @classmethod
    def from_function(cls, py_func: Callable[..., Any], py_file: str) -> Any:
        """A locator for a function of this package; None for anyone else's (numba's own)."""
        try:
            Path(py_file).resolve().relative_to(PACKAGE)
        except ValueError:
            return None
        locator = cls(py_func, py_file)
        try:
            locator.ensure_cache_path()
        except OSError:  # not writable: numba falls back to its own locators
            return None
        return locator


class KernelCache(caching.FunctionCache):
    """numba's disk cache of a kernel, falling back on the kernels shipped compiled.

    A load that misses the machine's cache (:class:`KernelCacheLocator`) reads the same
    module directory under :func:`prebuilt_root`, for the key numba gives code compiled for
    :data:`PREBUILT_CPU` on this machine's architecture and OS. The index there must carry
    the module's source stamp and this numba version, the key this Python's bytecode of the
    kernel: anything else misses, and the kernel compiles into the machine's cache. The
    shipped files are only read.
    """

    def __init__(self, py_func: Callable[..., Any]) -> None:
        super().__init__(py_func)
        self._prebuilt: caching.IndexDataCacheFile | None = None
        locator = self._impl.locator
        root = prebuilt_root()
        if isinstance(locator, KernelCacheLocator) and root is not None:
            path = root.joinpath(*locator.relative_parts, locator.get_source_stamp()[:16])
            if path.is_dir():
                self._prebuilt = caching.IndexDataCacheFile(
                    cache_path=str(path),
                    filename_base=self._impl.filename_base,
                    source_stamp=locator.get_source_stamp(),
                )

    def _load_overload(self, sig: Any, target_context: Any) -> Any:
        data = super()._load_overload(sig, target_context)
        if data is not None or not self._enabled or self._prebuilt is None:
            return data
        signature, (triple, _, _), code = self._index_key(sig, target_context.codegen())
        data = self._prebuilt.load((signature, (triple, PREBUILT_CPU, ""), code))
        return None if data is None else self._impl.rebuild(target_context, data)


def _cached(dispatcher: Any) -> Any:
    """``dispatcher`` with :class:`KernelCache` as its disk cache."""
    dispatcher._cache = KernelCache(dispatcher.py_func)
    return dispatcher


_CACHE_IMPL: Any = getattr(caching, "CacheImpl", None) or caching._CacheImpl  # type: ignore[attr-defined]
if KernelCacheLocator not in _CACHE_IMPL._locator_classes:
    _CACHE_IMPL._locator_classes.insert(0, KernelCacheLocator)


class _CompileClock(numba.core.event.Listener):
    """Wall time numba spends compiling (top-level compiles: nested ones are inside them)."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self._depth = 0
        self._start = 0.0

    def on_start(self, event: Any) -> None:
        if self._depth == 0:
            self._start = time.perf_counter()
        self._depth += 1

    def on_end(self, event: Any) -> None:
        self._depth -= 1
        if self._depth == 0:
            self.seconds += time.perf_counter() - self._start


_COMPILE_CLOCK = _CompileClock()
numba.core.event.register("numba:compile", _COMPILE_CLOCK)


def compile_seconds() -> float:
    """Wall time this process has spent compiling kernels so far [s].

    Loads from the disk cache are not compiles: a warm run adds nothing.
    """
    return _COMPILE_CLOCK.seconds


def cache_is_empty() -> bool:
    """Whether no kernel is in this machine's cache yet, nor shipped compiled (a first run)."""
    return not any(
        root is not None and root.is_dir() and any(root.rglob("*.nbi"))
        for root in (cache_root(), prebuilt_root())
    )


def kernel(function: F | None = None, *, inline: bool = False, signature: Any = None) -> Any:
    """Compile ``function`` with numba in nopython mode, cached on disk.

    ``@kernel(inline=True)`` inlines a small kernel into the kernels that call it (LLVM's
    ``alwaysinline``: the array views it is called with then cost nothing; measured 0.79 →
    0.26 µs for eq. 6 on the 2-link arm); it still runs on its own from Python. ``inline``
    is given to numba explicitly either way, so that a kernel never inherits it from a
    caller.

    ``@kernel(signature="int64(float64[::1], ...)")`` compiles that one signature when the
    module is imported and never another: arguments of other types (a list, an int32, a
    strided or read-only array) raise ``TypeError`` at once instead of compiling a new
    version inside the call (20-40 s). A boundary catches it and converts
    (:mod:`~afsmc_pin.controllers.measurement.measurement_inputs`).
    """
    options: dict[str, Any] = {"nogil": True, "error_model": "numpy", "forceinline": bool(inline)}

    def compile_(function: F) -> Any:
        dispatcher = numba.njit(**options)(function)
        if numba.config.DISABLE_JIT:  # type: ignore[attr-defined]
            return dispatcher
        _cached(dispatcher)  # numba's cache=True, with the shipped kernels behind it
        if signature is not None:
            fixed_signature(dispatcher, signature)
        return dispatcher

    return compile_ if function is None else compile_(function)


def jit_disabled() -> bool:
    """Whether kernels run as plain Python (``NUMBA_DISABLE_JIT=1``: no dispatch, no types)."""
    return bool(numba.config.DISABLE_JIT)  # type: ignore[attr-defined]


def fixed_signature(dispatcher: Any, signature: Any) -> Any:
    """Compile (or load) one ``signature`` of a kernel now, and never another version.

    As ``@kernel(signature=...)`` does at import, for a kernel whose signature is known only
    when its first user is built (a law's checked step, typed by its buffers: compiled when
    a controller of that law is, not when its module is imported). A signature it holds
    already costs nothing; another one (a robot whose arrays numba types otherwise) is
    added; with JIT off nothing is compiled.
    """
    if jit_disabled() or tuple(signature.args) in dispatcher.overloads:
        return dispatcher
    dispatcher.disable_compile(False)
    with typeinfer.register_dispatcher(dispatcher):  # as numba.njit(signature) does
        dispatcher.compile(signature)
    dispatcher.disable_compile()
    return dispatcher


class LayoutDispatcher(CPUDispatcher):
    """A layout function: compiled and inlined inside kernels, plain Python when called from it.

    From Python the views are NumPy slices of the caller's buffer, with nothing to compile
    (a first run compiled ~15 layouts only to be called from constructors).
    """

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        """The plain function on NumPy arrays."""
        return self.py_func(*args, **kwargs)


def layout(function: F) -> F:
    """A kernel that returns named views of a buffer, inlined into the kernels that call it.

    Inlined, the views cost nothing; called from Python it is the plain function
    (:class:`LayoutDispatcher`), so one function lays a buffer out for both. Views are
    slices, never reshapes (numba's reshape is a runtime call, 30 ns): a matrix in a flat
    workspace is :func:`matrix_part`'s view, which costs nothing.
    """
    if numba.config.DISABLE_JIT:  # type: ignore[attr-defined]
        return function
    options = {"nopython": True, "nogil": True, "error_model": "numpy", "forceinline": True}
    dispatcher = LayoutDispatcher(py_func=function, locals={}, targetoptions=options)
    return _cached(dispatcher)
