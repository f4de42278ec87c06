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
"""

from __future__ import annotations

import ast
import collections
import hashlib
import json
import os
import re
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple, TypeVar

import numba
import numba.core.event
import numpy as np
from numba.core import caching, types
from numba.core.imputils import impl_ret_borrowed
from numba.core.registry import CPUDispatcher
from numba.extending import intrinsic, overload
from numba.np.arrayobj import make_array, populate_array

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
        relative = path.relative_to(PACKAGE).with_suffix("")
        self._cache_path = str(cache_root().joinpath(*relative.parts, self._stamp[:16]))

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
    """Whether no kernel has been compiled into this machine's cache yet."""
    root = cache_root()
    return not root.is_dir() or not any(root.rglob("*.nbi"))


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
    options: dict[str, Any] = {
        "cache": True, "nogil": True, "error_model": "numpy", "forceinline": bool(inline),
    }  # fmt: skip
    compile_: Any = numba.njit(**options) if signature is None else numba.njit(signature, **options)
    return compile_ if function is None else compile_(function)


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
    dispatcher.enable_caching()
    return dispatcher  # type: ignore[return-value]


@layout
def copy_vector(destination, source):
    """destination[i] = source[i].

    In a kernel ``a[:] = b`` checks for overlap (measured ~35 ns for three floats); this
    loop costs ~1 ns.
    """
    for i in range(source.shape[0]):
        destination[i] = source[i]


@layout
def copy_matrix(destination, source):
    """destination[i, j] = source[i, j] (see :func:`copy_vector`)."""
    for i in range(source.shape[0]):
        for j in range(source.shape[1]):
            destination[i, j] = source[i, j]


@layout
def fill_vector(destination, value):
    """Every entry of a vector set to ``value``."""
    for i in range(destination.shape[0]):
        destination[i] = value


@layout
def vector_part(workspace, start, size):
    """The ``size`` floats of a 1-D workspace from ``start`` (a view), and the offset after them.

    A controller keeps its buffers in one flat float64 workspace, so that its step kernel
    takes one array where it took one per buffer (numba's dispatch costs ≈ 0.05 µs per
    array argument); each part's layout function then lays that part out.
    """
    return workspace[start : start + size], start + size


def _matrix_view(vector, rows, columns):
    """The first rows × columns entries of a C-contiguous vector as a C-contiguous matrix.

    In Python, NumPy's reshape (a view); in a kernel, :func:`_matrix_view_intrinsic`.
    """
    return vector[: rows * columns].reshape((rows, columns))


@intrinsic
def _matrix_view_intrinsic(typingctx, vector, rows, columns):
    """What ``vector[: rows * columns].reshape((rows, columns))`` gives, in a kernel.

    Without numba's runtime reshape (measured 30 ns a call; this is a few instructions).
    The caller checks the size.
    """
    if not (isinstance(vector, types.Array) and vector.ndim == 1 and vector.layout == "C"):
        return None
    matrix = vector.copy(ndim=2, layout="C")

    def codegen(context, builder, signature, arguments):
        source = make_array(vector)(context, builder, arguments[0])
        row_count = context.cast(builder, arguments[1], signature.args[1], types.intp)
        column_count = context.cast(builder, arguments[2], signature.args[2], types.intp)
        out = make_array(matrix)(context, builder)
        populate_array(
            out, data=source.data, shape=[row_count, column_count],
            strides=[builder.mul(column_count, source.itemsize), source.itemsize],
            itemsize=source.itemsize, meminfo=source.meminfo, parent=source.parent,
        )  # fmt: skip
        return impl_ret_borrowed(context, builder, matrix, out._getvalue())

    return matrix(vector, rows, columns), codegen


@intrinsic
def _borrowed_vector(typingctx, buffer, start, size):
    """The ``size`` floats of a 1-D C buffer from ``start``, a view without reference counting.

    Its meminfo is null: creating and dropping it costs no atomic operation (a numba slice
    increfs and decrefs the buffer's meminfo, ≈ 4 ns a view, and a workspace has ~60). For
    :func:`carve` in kernels only: the views live inside the kernel, while the caller's
    buffer does. The caller checks the size.
    """
    if not (isinstance(buffer, types.Array) and buffer.ndim == 1 and buffer.layout == "C"):
        return None

    def codegen(context, builder, signature, arguments):
        source = make_array(buffer)(context, builder, arguments[0])
        offset = context.cast(builder, arguments[1], signature.args[1], types.intp)
        count = context.cast(builder, arguments[2], signature.args[2], types.intp)
        out = make_array(buffer)(context, builder)
        populate_array(
            out, data=builder.gep(source.data, [offset]), shape=[count],
            strides=[source.itemsize], itemsize=source.itemsize, meminfo=None, parent=None,
        )  # fmt: skip
        return out._getvalue()

    return buffer(buffer, start, size), codegen


@intrinsic
def _borrowed_matrix(typingctx, buffer, start, rows, columns):
    """A C-contiguous (rows, columns) view of a 1-D C buffer from ``start``, not refcounted.

    As :func:`_borrowed_vector`; the caller checks the size.
    """
    if not (isinstance(buffer, types.Array) and buffer.ndim == 1 and buffer.layout == "C"):
        return None
    matrix = buffer.copy(ndim=2, layout="C")

    def codegen(context, builder, signature, arguments):
        source = make_array(buffer)(context, builder, arguments[0])
        offset = context.cast(builder, arguments[1], signature.args[1], types.intp)
        row_count = context.cast(builder, arguments[2], signature.args[2], types.intp)
        column_count = context.cast(builder, arguments[3], signature.args[3], types.intp)
        out = make_array(matrix)(context, builder)
        populate_array(
            out, data=builder.gep(source.data, [offset]), shape=[row_count, column_count],
            strides=[builder.mul(column_count, source.itemsize), source.itemsize],
            itemsize=source.itemsize, meminfo=None, parent=None,
        )  # fmt: skip
        return out._getvalue()

    return matrix(buffer, start, rows, columns), codegen


@overload(_matrix_view, jit_options={"forceinline": True})
def _matrix_view_in_kernels(vector, rows, columns):
    return lambda vector, rows, columns: _matrix_view_intrinsic(vector, rows, columns)


@layout
def matrix_part(workspace, start, rows, columns):
    """A C-contiguous (rows, columns) view of a workspace from ``start``, and the offset after."""
    end = start + rows * columns
    part = workspace[start:end]
    if part.size != rows * columns:
        raise ValueError("the workspace is too small for this matrix")
    return _matrix_view(part, rows, columns), end


class Dims(NamedTuple):
    """The sizes a layout declaration is written in (:func:`carve`).

    Attributes
    ----------
    n : joints.
    m : task coordinates.
    l : force directions.
    own : a controller's own size (its number of fuzzy rules, its law's scalars...).
    """

    n: int
    m: int
    l: int
    own: int = 0


def _field_specs(declaration: type) -> list[tuple[str, Any]]:
    """The (name, spec) pairs of a layout declaration, in order; TypeError if one has none."""
    defaults = declaration._field_defaults  # type: ignore[attr-defined]
    fields = declaration._fields  # type: ignore[attr-defined]
    missing = [name for name in fields if name not in defaults]
    if missing:
        raise TypeError(f"layout {declaration.__name__}: no shape for {', '.join(missing)}")
    return [(name, defaults[name]) for name in fields]


def _is_declaration(spec: Any) -> bool:
    return isinstance(spec, type) and hasattr(spec, "_field_defaults")


def _namespace(declaration: type, dims: Dims) -> dict[str, Any]:
    """What a declaration's size expressions may name: the dims and its module's globals."""
    module = sys.modules[getattr(declaration, "names_module", declaration.__module__)]
    return {**vars(module), "n": dims.n, "m": dims.m, "l": dims.l, "own": dims.own}


def _carve_python(declaration: Any, buffer: np.ndarray, start: int, dims: Dims) -> Any:
    if int(start) + layout_size(declaration, dims) > buffer.shape[0]:
        raise ValueError(f"the buffer is too small for layout {declaration.__name__}")
    namespace = _namespace(declaration, dims)
    parts = []
    at = int(start)
    for _, spec in _field_specs(declaration):
        if _is_declaration(spec):
            part, at = _carve_python(spec, buffer, at, dims)
        elif isinstance(spec, tuple):
            rows, columns = (int(eval(expression, namespace)) for expression in spec)
            part = buffer[at : at + rows * columns].reshape((rows, columns))
            at += rows * columns
        else:
            size = int(eval(spec, namespace))
            part = buffer[at : at + size]
            at += size
        parts.append(part)
    return declaration(*parts), at


def carve(declaration: Any, buffer: np.ndarray, start: int, dims: Dims) -> Any:
    """The named views of a layout declaration in ``buffer`` from ``start``, and the end.

    A declaration is a ``NamedTuple`` class whose fields' defaults give their shapes, in
    the names of :class:`Dims` (n, m, l, own) and of the declaring module's globals:

    * ``"2 * n"``: a vector of that many floats;
    * ``("m", "n")``: a C-contiguous (rows, columns) matrix;
    * another declaration: its views, nested (``ws.sliding.s``).

    The parts follow each other in field order with no gap, and an instance of the
    declaration holding the views is returned: the same function lays a buffer out for
    Python (NumPy views) and for the kernels (numba views, the code generated per
    declaration when the kernel is compiled, :func:`_carve_in_kernels`). Its size is
    :func:`layout_size`. Adding a buffer to a layout is one line in its declaration.
    """
    return _carve_python(declaration, buffer, start, dims)


def layout_size(declaration: Any, dims: Dims) -> int:
    """Floats a layout declaration takes (:func:`carve`)."""
    namespace = _namespace(declaration, dims)
    total = 0
    for _, spec in _field_specs(declaration):
        if _is_declaration(spec):
            total += layout_size(spec, dims)
        elif isinstance(spec, tuple):
            rows, columns = (int(eval(expression, namespace)) for expression in spec)
            total += rows * columns
        else:
            total += int(eval(spec, namespace))
    return total


def layout_spans(declaration: Any, dims: Dims, start: int = 0) -> list[tuple[str, int, int]]:
    """(dotted name, start, end) of every buffer of a layout, in order (for tests)."""
    namespace = _namespace(declaration, dims)
    spans = []
    at = start
    for name, spec in _field_specs(declaration):
        if _is_declaration(spec):
            inner = layout_spans(spec, dims, at)
            spans += [(f"{name}.{inner_name}", a, b) for inner_name, a, b in inner]
            at += layout_size(spec, dims)
            continue
        if isinstance(spec, tuple):
            rows, columns = (int(eval(expression, namespace)) for expression in spec)
            size = rows * columns
        else:
            size = int(eval(spec, namespace))
        spans.append((name, at, at + size))
        at += size
    return spans


def declare(name: str, module: str, names: str, **specs: Any) -> Any:
    """A layout declaration built from parts (a family's workspace with a law's own parts).

    ``module`` is where the class lives (numba's cache finds it there by name: assign it to
    a module global of that name), ``names`` the module whose globals the size expressions
    name (:func:`carve`).
    """
    make: Any = collections.namedtuple  # built from the parts: no static field list
    declaration = make(name, list(specs), defaults=list(specs.values()), module=module)
    declaration.names_module = names
    return declaration


@overload(carve, jit_options={"forceinline": True})
def _carve_in_kernels(declaration, buffer, start, dims):
    """:func:`carve` in a kernel: straight-line slicing generated from the declaration."""
    if not isinstance(declaration, types.NamedTupleClass):
        return None
    cls = declaration.instance_class
    lines = [
        "def carve_impl(declaration, buffer, start, dims):",
        "    n, m, l, own = dims.n, dims.m, dims.l, dims.own",
        "    at = start",
    ]
    namespace = dict(vars(sys.modules[getattr(cls, "names_module", cls.__module__)]))
    namespace.update(
        _borrowed_vector=_borrowed_vector, _borrowed_matrix=_borrowed_matrix, carve=carve
    )
    parts = []
    for index, (_, spec) in enumerate(_field_specs(cls)):
        part = f"part{index}"
        if _is_declaration(spec):
            namespace[f"_nested{index}"] = spec
            lines.append(f"    {part}, at = carve(_nested{index}, buffer, at, dims)")
        elif isinstance(spec, tuple):
            rows, columns = spec
            lines.append(f"    rows, columns = ({rows}), ({columns})")
            lines.append(f"    {part} = _borrowed_matrix(buffer, at, rows, columns)")
            lines.append("    at = at + rows * columns")
        else:
            lines.append(f"    size = ({spec})")
            lines.append(f"    {part} = _borrowed_vector(buffer, at, size)")
            lines.append("    at = at + size")
        parts.append(part)
    lines.append("    if at > buffer.shape[0]:")
    lines.append('        raise ValueError("the buffer is too small for its layout")')
    namespace[f"_{cls.__name__}"] = cls
    lines.append(f"    return _{cls.__name__}({', '.join(parts)}), at")
    exec("\n".join(lines), namespace)  # noqa: S102 - code generated from a declaration
    return namespace["carve_impl"]


def new_workspace(size: int) -> np.ndarray:
    """A zeroed float64 array of ``size`` floats: every controller buffer is allocated here.

    One place, so that a test can put guard bands around every workspace and prove that no
    call writes outside it (``tests/test_measurement_inputs.py``).
    """
    return np.zeros(size)


def own_workspace(workspace: np.ndarray | None, size: int, what: str) -> np.ndarray:
    """``workspace`` if it holds ``size`` floats, a new zero array if None; else ValueError."""
    if workspace is None:
        return np.zeros(size)
    if workspace.shape != (size,) or workspace.dtype != np.float64:
        raise ValueError(f"{what} workspace has {size} floats, got {workspace.shape}")
    return workspace


def numpy_view(workspace: np.ndarray, view: np.ndarray) -> np.ndarray:
    """``view`` (memory of ``workspace``, e.g. returned by a layout function) as a NumPy view.

    Arrays a numba function returns have numba's bookkeeping as their ``base``; this one
    has ``workspace``, so that a reader can tell which buffer a view belongs to.
    """
    offset = view.__array_interface__["data"][0] - workspace.__array_interface__["data"][0]
    inside = 0 <= offset <= workspace.nbytes
    if not inside or (view.size and not np.shares_memory(workspace, view)):
        raise ValueError("the view is not of this workspace")
    return np.ndarray(view.shape, view.dtype, workspace, offset, view.strides)
