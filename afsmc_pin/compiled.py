"""The one way the hot path compiles a kernel: numba, cached on disk, NumPy's float rules.

A kernel lives beside the equation it computes (``sliding_surface.py`` holds eq. 13's
kernel, ``tsk_fuzzy.py`` eq. 31's...), and the Python API of that module calls the same
kernel: there is no second, "fast" copy of an equation. ``cache=True`` writes the machine
code next to the module (``__pycache__``), so only the very first run on a machine
compiles; ``error_model='numpy'`` gives inf/NaN on a division by zero, as NumPy does, and
no ``fastmath``, so that results match the NumPy expressions to the last bit or so.

numba is imported when the first kernel module is, never by ``afsmc-pin --help``.

numba's disk cache notices an edit of a kernel's own file, not of the kernels it calls in
other files (an edited ``sliding_surface`` would leave ``afsmc_step`` running its old
machine code). So the cache lives in a directory named by a hash of every kernel module's
source (:func:`cache_directory`): any edit of any of them compiles everything afresh.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import numba
import numpy as np
from numba.core import types
from numba.core.imputils import impl_ret_borrowed
from numba.extending import intrinsic
from numba.np.arrayobj import make_array, populate_array

F = TypeVar("F", bound=Callable[..., Any])

PACKAGE = Path(__file__).resolve().parent
#: Marks a module whose source is part of the cache key.
KERNEL_MARKERS = (b"@kernel", b"@layout")


def cache_directory(package: Path = PACKAGE) -> Path:
    """Where compiled kernels are cached: one directory per version of the kernels' source.

    Under ``$NUMBA_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/afsmc_pin`` (``~/.cache``),
    named by the SHA-256 of every package module that defines a kernel.
    """
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        source = path.read_bytes()
        if any(marker in source for marker in KERNEL_MARKERS):
            digest.update(str(path.relative_to(package)).encode() + b"\0" + source)
    root = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "afsmc_pin"
    )
    return Path(root) / f"kernels-{digest.hexdigest()[:16]}"


numba.config.CACHE_DIR = str(cache_directory())  # type: ignore[attr-defined]


def cache_is_empty() -> bool:
    """Whether no kernel of this source has been compiled on this machine yet."""
    directory = Path(numba.config.CACHE_DIR)  # type: ignore[attr-defined]
    return not directory.is_dir() or not any(directory.rglob("*.nbi"))


def kernel(function: F | None = None, *, inline: bool = False, signature: Any = None) -> Any:
    """Compile ``function`` with numba in nopython mode, cached on disk.

    ``@kernel(inline=True)`` inlines a small kernel into the kernels that call it (numba IR
    inlining: the array views it is called with then cost nothing; measured 0.79 → 0.26 µs
    for eq. 6 on the 2-link arm); it still runs on its own from Python.

    ``@kernel(signature="int64(float64[::1], ...)")`` compiles that one signature when the
    module is imported and never another: arguments of other types (a list, an int32, a
    strided or read-only array) raise ``TypeError`` at once instead of compiling a new
    version inside the call (20-40 s). A boundary catches it and converts
    (:mod:`~afsmc_pin.controllers.measurement_inputs`).
    """
    options: dict[str, Any] = {"cache": True, "nogil": True, "error_model": "numpy"}
    if inline:
        options["inline"] = "always"
    compile_: Any = numba.njit(**options) if signature is None else numba.njit(signature, **options)
    return compile_ if function is None else compile_(function)


def layout(function: F) -> F:
    """A kernel that returns named views of a buffer, inlined into the kernels that call it.

    Inlined, the views cost nothing; called from Python it gives the same views as NumPy
    arrays (so one function lays a buffer out for both). Views are slices, never reshapes
    (numba's reshape is a runtime call, 30 ns): a matrix in a flat workspace is
    :func:`matrix_part`'s view, which costs nothing.
    """
    compile_: Any = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
    return compile_(function)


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


@intrinsic
def _matrix_view(typingctx, vector, rows, columns):
    """The first rows × columns entries of a C-contiguous vector as a C-contiguous matrix.

    What ``vector[: rows * columns].reshape((rows, columns))`` gives, without numba's
    runtime reshape (measured 30 ns a call; this is a few instructions). The caller
    checks the size.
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


@layout
def matrix_part(workspace, start, rows, columns):
    """A C-contiguous (rows, columns) view of a workspace from ``start``, and the offset after."""
    end = start + rows * columns
    part = workspace[start:end]
    if part.size != rows * columns:
        raise ValueError("the workspace is too small for this matrix")
    return _matrix_view(part, rows, columns), end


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
