"""What the simulator logs at each control instant, written in place into a :class:`Log`.

At each control instant :meth:`LogWriter.write` copies what was measured and computed (q,
q̇, τ, the contact state, the measured wrench, the controller's signals) into the log's
preallocated columns; the values are copied at once, so a controller may hand out views of
buffers its next step overwrites. The fields that are functions of those or of the time
alone (t, the references F_d, x_d, q_d, x of a position task, F and F_measured along the
surface normal, s) are derived for a block of rows at once by :meth:`LogWriter.derive`:
after the run, or row by row when a live viewer takes each row as it is logged. The fields
are those of :data:`~afsmc_pin.simulation.log.LOG_FIELDS`.
"""

from __future__ import annotations

from operator import is_

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.controllers.controller import Controller
from afsmc_pin.geometry.surface import Surface
from afsmc_pin.references.reference import Reference
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.simulation.log import CONTROLLER_PREFIX, Log
from afsmc_pin.simulation.plant import FORCE, POSITION, STATUS, ContactState


class LogWriter:
    """Writes the log rows of a run, one per control instant.

    The columns are allocated at the first row, from its values: the controller's
    diagnostics and the online estimates are learned there (names, shapes) and read at
    every row after it.

    Parameters
    ----------
    log : the run's log, empty.
    task : task axes of the true robot (for x).
    references : desired trajectories (logged beside the measurements).
    controller : the controller (its diagnostics and online estimates are logged).
    period : control period [s] (row k is at t = k·period).
    """

    def __init__(
        self,
        log: Log,
        task: TaskSpace,
        references: ReferenceSet,
        controller: Controller,
        period: float,
    ) -> None:
        self.log = log
        self.task = task
        self.references = references
        self.controller = controller
        self.period = float(period)
        #: x from the SO(3) log at each row (an orientation task), else derived (a selection)
        self.x_per_row = task.has_orientation
        self._diagnostic_columns: list[tuple[str, np.ndarray]] | None = None
        self._estimate_columns: list[tuple[str, np.ndarray]] = []
        #: the surface of the last row written (None before the first)
        self._surface: Surface | None = None

    def write(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        saturated: np.ndarray | None,
        wrench: np.ndarray,
        contact: ContactState,
        surface: Surface,
    ) -> None:
        """Write the next row (control instant k = ``log.rows``) and count it.

        The controller's diagnostics: when they are the very arrays of the first row, in
        the same order (a controller that hands out views of its buffers), :func:`write_row`
        copies the spans they view (:func:`diagnostic_spans`); otherwise each is copied by
        name.

        Parameters
        ----------
        q, v : joint state [rad], [rad/s].
        tau : applied torque [N·m].
        saturated : joints whose torque was clipped, or None when there are no limits.
        wrench : the force the controller measured [N], world, (3,).
        contact : the true contact state at (q, v).
        surface : the true surface (its normal at the contact point gives F).
        """
        if self._diagnostic_columns is None:
            self._allocate(q, v, tau, wrench, contact)
        log = self.log
        k = log.rows
        if self._diagnostic_columns:  # asked first: diagnostics() may fill what it views
            diagnostics = self.controller.diagnostics()
            # The same arrays as at the first row: write_row copies their spans; else by name.
            values = self._diagnostic_values
            same = len(diagnostics) == len(values) and all(map(is_, diagnostics.values(), values))
        write_row(self._block, k, q, v, tau, contact.frame, wrench, self._spans)
        if saturated is not None:
            self._saturated[k] = saturated
        if self.x_per_row:
            self._x[k] = self.task.coordinates(contact.position_world, contact.rotation_world)
        if surface is not self._surface:
            self._surfaces.append((k, surface))
            self._surface = surface
        if not surface.constant_normal:
            self._normal[k] = surface.normal_at(contact.position_world)
        if self._diagnostic_columns:
            for name, column in self._by_name_columns if same else self._diagnostic_columns:
                column[k] = diagnostics[name]
        if self._estimate_columns:
            estimates = self.controller.context.environment.log_fields()
            for name, column in self._estimate_columns:
                column[k] = estimates[name]
        log.count_row()

    def derive(self, start: int, stop: int) -> None:
        """Fill the derived fields of rows [start, stop).

        t, the references F_d, x_d, q_d at t, x of a position task, in_contact, the surface
        normal where it is the same everywhere, F and F_measured, s.
        """
        if self._diagnostic_columns is None:  # no row written
            return
        rows = slice(start, stop)
        t = self._t[rows] = np.arange(start, stop) * self.period
        sample_values(self.references.force, t, self._F_d[rows])
        sample_values(self.references.position, t, self._x_d[rows])
        sample_values(self.references.posture, t, self._q_d[rows])
        position_world = np.ascontiguousarray(self._position_world[rows])
        if not self.x_per_row:  # x selects world position coordinates
            self._x[rows] = self.task.from_world(position_world)
        self._in_contact[rows] = self._contact_status[rows] != 0.0
        # The surface of each row: the normal of one that has the same everywhere.
        for index, (first, surface) in enumerate(self._surfaces):
            last = self._surfaces[index + 1][0] if index + 1 < len(self._surfaces) else stop
            lo, hi = max(first, start), min(last, stop)
            if lo < hi and surface.constant_normal:
                self._normal[lo:hi] = surface.normal_at(position_world[lo - start])
        # Along the true inward normal: row by row n_in · F̄, as a (1, 3) @ (3, 1) product.
        normal_in = -self._normal[rows, None, :]
        wrench = np.ascontiguousarray(self._wrench[rows])
        wrench_measured = np.ascontiguousarray(self._wrench_measured[rows])
        self._F[rows] = (normal_in @ wrench[:, :, None])[:, 0]
        self._F_measured[rows] = (normal_in @ wrench_measured[:, :, None])[:, 0]
        if self._s_column is not None:
            self._s[rows] = self._s_column[rows]

    def _allocate(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        wrench: np.ndarray,
        contact: ContactState,
    ) -> None:
        """Allocate every column, in the order of ``log.npz``, from the first row's values.

        q, q̇, τ, the contact point's x and F̄, δ, its in-contact flag and the measured
        wrench are one block (:func:`write_row` writes a row of it in one call).
        """
        log, n, references = self.log, len(q), self.references
        add = log.add
        diagnostics = self.controller.diagnostics()
        estimates = self.controller.context.environment.log_fields()
        spans = diagnostic_spans(diagnostics)
        self._t = add("t", 0.0)
        self._block = log.add_block(
            [
                ("q", n), ("v", n), ("tau", n), ("position_world", 3), ("wrench", 3),
                ("penetration", 0), ("contact_status", 0), ("wrench_measured", 3),
                *((f"span {index}", span.size) for index, (span, _) in enumerate(spans)),
            ]
        )  # fmt: skip
        #: the spans write_row copies (one empty array when none: numba needs a type)
        self._spans = tuple(span for span, _ in spans) or (np.zeros(0),)
        columns = log.columns
        self._q, self._v, self._tau = columns["q"], columns["v"], columns["tau"]
        for name in ("q", "v", "tau"):
            log.save(name)
        self._saturated = add("saturated", np.zeros(n, dtype=bool))
        self._x = add("x", np.zeros(self.task.m))
        self._x_d = add("x_d", np.zeros(references.position.size))
        self._q_d = add("q_d", np.zeros(references.posture.size))
        self._F = add("F", np.zeros(1))
        self._F_measured = add("F_measured", np.zeros(1))
        self._F_d = add("F_d", np.zeros(references.force.size))
        # s is the controller's (derived from ctrl_s), NaN if it has none.
        self._s = add("s", np.zeros(n), fill=0.0 if "s" in diagnostics else np.nan)
        self._in_contact = add("in_contact", False)
        for name in ("position_world", "wrench", "penetration"):
            log.save(name)
        self._position_world, self._wrench = columns["position_world"], columns["wrench"]
        self._contact_status = columns["contact_status"]
        self._wrench_measured = columns["wrench_measured"]
        # ctrl_*: a view of its span's columns in the block, or a column written by name.
        in_spans = {
            name: (f"span {index}", offset)
            for index, (_, members) in enumerate(spans)
            for name, offset in members.items()
        }
        self._diagnostic_columns = []
        self._by_name_columns = []
        for name, value in diagnostics.items():
            if name in in_spans:
                span, offset = in_spans[name]
                column = _span_view(columns[span], offset, value)
                log.add_view(CONTROLLER_PREFIX + name, column)
            else:
                column = add(CONTROLLER_PREFIX + name, value)
                self._by_name_columns.append((name, column))
            self._diagnostic_columns.append((name, column))
        #: the first row's diagnostic arrays, in order (kept: write_row reads their spans)
        self._diagnostic_values = tuple(diagnostics.values())
        self._estimate_columns = [(name, add(name, value)) for name, value in estimates.items()]
        self._s_column = log.columns.get(CONTROLLER_PREFIX + "s")
        # Scratch, not saved: the surface normal F and F_measured are derived with, written
        # per row for a surface whose normal varies; the surface of each stretch of rows.
        self._normal = add("normal", np.zeros(3), saved=False)
        self._surfaces: list[tuple[int, Surface]] = []


@kernel
def write_row(
    block: np.ndarray,
    k: int,
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    frame: np.ndarray,
    wrench: np.ndarray,
    spans: tuple[np.ndarray, ...],
) -> None:
    """Row k of a log's block: q, q̇, τ, x, F̄, δ, in contact (1/0), the measured wrench, spans.

    Parameters
    ----------
    block : the log's block (see ``LogWriter._allocate``), shape (capacity, 3n + 11).
    k : the row.
    q, v, tau : [rad], [rad/s], [N·m], shape (n,).
    frame : the contact state's frame (:data:`~afsmc_pin.simulation.plant.FRAME_ROWS`).
    wrench : the measured wrench [N], shape (3,).
    spans : the controller's diagnostic spans (:func:`diagnostic_spans`), 1-D each.
    """
    n = q.shape[0]
    for i in range(n):
        block[k, i] = q[i]
        block[k, n + i] = v[i]
        block[k, 2 * n + i] = tau[i]
    contact = 3 * n
    for i in range(3):
        block[k, contact + i] = frame[POSITION, i]
        block[k, contact + 3 + i] = frame[FORCE, i]
        block[k, contact + 8 + i] = wrench[i]
    block[k, contact + 6] = frame[STATUS, 0]
    block[k, contact + 7] = frame[STATUS, 1]
    column = contact + 11
    for span in spans:
        for i in range(span.shape[0]):
            block[k, column + i] = span[i]
        column += span.shape[0]


def load_kernels(n: int) -> None:
    """Load :func:`write_row` for n joints and no diagnostic spans, before the first row.

    numba loads a kernel from its disk cache at its first call (milliseconds).
    """
    zeros = np.zeros(n)
    write_row(
        np.zeros((1, 3 * n + 11)), 0, zeros, zeros, zeros, np.zeros((7, 3)), np.zeros(3),
        (np.zeros(0),),
    )  # fmt: skip


def diagnostic_spans(
    diagnostics: dict[str, np.ndarray],
) -> list[tuple[np.ndarray, dict[str, int]]]:
    """The diagnostics grouped by the buffer they view, as spans that cover each group.

    Float arrays that view one allocation (the same NumPy owner or numba allocation) are one
    group; its span is a 1-D view from the group's first byte to its last (inside that one
    allocation), and each member's offset in it [entries] is kept. Arrays of another dtype,
    with negative strides or of no known buffer are left out (logged by name). A controller
    that hands out the same views at every step (views of its buffers) then has its
    diagnostics logged by one copy of each span per row.

    Returns
    -------
    (span, {name: offset}) per group, in the order of their first member.
    """
    groups: dict[tuple[str, int], list[tuple[str, np.ndarray]]] = {}
    for name, value in diagnostics.items():
        key = _allocation(value)
        if key is not None:
            groups.setdefault(key, []).append((name, value))
    spans = []
    for members in groups.values():
        starts = {name: value.ctypes.data for name, value in members}
        first = min(starts.values())
        last = max(_end(value) for _, value in members)
        lowest = next(value for name, value in members if starts[name] == first)
        span = np.lib.stride_tricks.as_strided(
            lowest, shape=((last - first) // lowest.itemsize,), strides=(lowest.itemsize,)
        )
        offsets = {name: (start - first) // lowest.itemsize for name, start in starts.items()}
        spans.append((span, offsets))
    return spans


def _allocation(value: object) -> tuple[str, int] | None:
    """What memory a diagnostic views (a key), or None if it cannot be logged as a span."""
    if not isinstance(value, np.ndarray) or value.dtype != np.float64 or value.size == 0:
        return None
    if not value.flags.writeable or any(
        stride <= 0 or stride % value.itemsize for stride in value.strides
    ):
        return None
    base = value.base
    if isinstance(base, np.ndarray):
        return ("array", id(base))
    address = getattr(base, "data", None)  # numba's MemInfo: the allocation's address
    if type(base).__name__ == "_MemInfo" and isinstance(address, int):
        return ("numba", address)
    return None


def _end(value: np.ndarray) -> int:
    """One past the last byte of ``value`` (positive strides)."""
    last = sum((size - 1) * stride for size, stride in zip(value.shape, value.strides, strict=True))
    return int(value.ctypes.data + last + value.itemsize)


def _span_view(span_columns: np.ndarray, offset: int, value: np.ndarray) -> np.ndarray:
    """The column of one diagnostic inside its span's columns, shape (capacity, *value.shape).

    Row k holds the value as it was when row k of the span was copied (same strides).
    """
    return np.lib.stride_tricks.as_strided(
        span_columns[:, offset:],
        shape=(span_columns.shape[0], *value.shape),
        strides=(span_columns.strides[0], *value.strides),
    )


def sample_values(reference: Reference, times: np.ndarray, out: np.ndarray) -> None:
    """Write η_d of ``reference`` at N times [s] into ``out``, shape (N, d).

    One vectorised call for the built-in references (:meth:`Reference.sample_times`).
    """
    out[...] = reference.sample_times(times).value
