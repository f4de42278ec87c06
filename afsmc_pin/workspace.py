"""Views of flat workspaces: named layouts declared once, carved in Python and in kernels.

A controller keeps its state and scratch in one float64 buffer. A layout is declared once, as
a NamedTuple whose defaults are the shapes of its fields (:class:`Dims` names the sizes);
:func:`carve` gives its named views (NumPy slices from Python; inside kernels the same views,
generated from the declaration), :func:`layout_size` its size and :func:`layout_spans` where
each field lies (the tiling test). :func:`vector_part` and :func:`matrix_part` are the
primitive views; :func:`new_workspace` and :func:`own_workspace` allocate or check a buffer.
Kernels compile through :mod:`afsmc_pin.compiled`.
"""

from __future__ import annotations

import ast
import collections
import sys
from typing import Any, NamedTuple

import numpy as np
from numba.core import types
from numba.core.imputils import impl_ret_borrowed
from numba.extending import intrinsic, overload
from numba.np.arrayobj import make_array, populate_array

from afsmc_pin.compiled import layout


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
    """:func:`carve` in a kernel: straight-line slicing generated from the declaration.

    Nested declarations are carved in the same function (one compiled function per layout,
    not one per level: each level was a library of its own that numba optimised and
    emitted, and its caller again). A size expression names its own declaration's module
    (:func:`_namespace`): those names are bound under aliases of their own.
    """
    if not isinstance(declaration, types.NamedTupleClass):
        return None
    lines = [
        "def carve_impl(declaration, buffer, start, dims):",
        "    n, m, l, own = dims.n, dims.m, dims.l, dims.own",
        "    at = start",
    ]
    cls = declaration.instance_class
    namespace = {
        "__name__": getattr(cls, "names_module", cls.__module__),  # the function's module
        "_borrowed_vector": _borrowed_vector,
        "_borrowed_matrix": _borrowed_matrix,
    }
    result = _carve_lines(cls, lines, namespace, "p")
    lines.append("    if at > buffer.shape[0]:")
    lines.append('        raise ValueError("the buffer is too small for its layout")')
    lines.append(f"    return {result}, at")
    exec("\n".join(lines), namespace)  # noqa: S102 - code generated from a declaration
    return namespace["carve_impl"]


#: The names a size expression may use besides its module's globals (:class:`Dims`).
_SIZE_NAMES = frozenset({"n", "m", "l", "own"})


def _carve_lines(cls: Any, lines: list[str], namespace: dict[str, Any], prefix: str) -> str:
    """Append the lines that carve ``cls`` (nested ones inline); the name of its views."""
    module = vars(sys.modules[getattr(cls, "names_module", cls.__module__)])

    def size(expression: str) -> str:
        tree = ast.parse(expression, mode="eval")
        for node in ast.walk(tree):
            if isinstance(node, ast.Name) and node.id not in _SIZE_NAMES:
                alias = f"_{prefix}_{node.id}"
                namespace[alias] = module[node.id]
                node.id = alias
        return f"({ast.unparse(tree)})"

    parts = []
    for index, (_, spec) in enumerate(_field_specs(cls)):
        part = f"{prefix}{index}"
        if _is_declaration(spec):
            parts.append(_carve_lines(spec, lines, namespace, f"{part}_"))
        elif isinstance(spec, tuple):
            rows, columns = (size(expression) for expression in spec)
            lines.append(f"    rows, columns = {rows}, {columns}")
            lines.append(f"    {part} = _borrowed_matrix(buffer, at, rows, columns)")
            lines.append("    at = at + rows * columns")
            parts.append(part)
        else:
            lines.append(f"    size = {size(spec)}")
            lines.append(f"    {part} = _borrowed_vector(buffer, at, size)")
            lines.append("    at = at + size")
            parts.append(part)
    namespace[f"_{prefix}_{cls.__name__}"] = cls
    lines.append(f"    {prefix} = _{prefix}_{cls.__name__}({', '.join(parts)})")
    return prefix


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
