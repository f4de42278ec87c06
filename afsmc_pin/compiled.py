"""The one way the hot path compiles a kernel: numba, cached on disk, NumPy's float rules.

A kernel lives beside the equation it computes (``sliding_surface.py`` holds eq. 13's
kernel, ``tsk_fuzzy.py`` eq. 31's...), and the Python API of that module calls the same
kernel: there is no second, "fast" copy of an equation. ``cache=True`` writes the machine
code next to the module (``__pycache__``), so only the very first run on a machine
compiles; ``error_model='numpy'`` gives inf/NaN on a division by zero, as NumPy does, and
no ``fastmath``, so that results match the NumPy expressions to the last bit or so.

numba is imported when the first kernel module is, never by ``afsmc-pin --help``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import numba

F = TypeVar("F", bound=Callable[..., Any])


def kernel(function: F | None = None, *, inline: bool = False) -> Any:
    """Compile ``function`` with numba in nopython mode, cached on disk.

    ``@kernel(inline=True)`` inlines a small kernel into the kernels that call it (numba IR
    inlining: the array views it is called with then cost nothing; measured 0.79 → 0.26 µs
    for eq. 6 on the 2-link arm); it still runs on its own from Python.
    """
    options = {"cache": True, "nogil": True, "error_model": "numpy"}
    if inline:
        options["inline"] = "always"
    if function is None:
        return lambda function: numba.njit(**options)(function)
    return numba.njit(**options)(function)


def layout(function: F) -> F:
    """A kernel that returns named views of a buffer, inlined into the kernels that call it.

    Inlined, the views cost nothing; called from Python it gives the same views as NumPy
    arrays (so one function lays a buffer out for both). Views are slices, never reshapes
    (a reshape is a runtime call in numba): matrices live in 2-D buffers.
    """
    return numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")(function)  # type: ignore[no-any-return]


@layout
def copy_vector(destination, source):  # type: ignore[no-untyped-def]
    """destination[i] = source[i].

    In a kernel ``a[:] = b`` checks for overlap (measured ~35 ns for three floats); this
    loop costs ~1 ns.
    """
    for i in range(source.shape[0]):
        destination[i] = source[i]


@layout
def copy_matrix(destination, source):  # type: ignore[no-untyped-def]
    """destination[i, j] = source[i, j] (see :func:`copy_vector`)."""
    for i in range(source.shape[0]):
        for j in range(source.shape[1]):
            destination[i, j] = source[i, j]


@layout
def fill_vector(destination, value):  # type: ignore[no-untyped-def]
    """Every entry of a vector set to ``value``."""
    for i in range(destination.shape[0]):
        destination[i] = value
