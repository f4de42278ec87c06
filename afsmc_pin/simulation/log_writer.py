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

import numpy as np

from afsmc_pin.compiled import kernel
from afsmc_pin.contacts.surface import Surface
from afsmc_pin.controllers.controller import Controller
from afsmc_pin.references.reference import Reference
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.simulation.log import CONTROLLER_PREFIX, Log
from afsmc_pin.simulation.plant import FORCE, POSITION, STATUS, ContactState


class LogWriter:
    """Writes the log rows of a run, one per control instant.

    The columns are allocated at the first row, from its values: the controller's
    diagnostics and the online estimates are learned there (names, shapes) and read by
    name at every row after it.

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
        write_row(self._block, k, q, v, tau, contact.frame, wrench)
        if saturated is not None:
            self._saturated[k] = saturated
        if self.x_per_row:
            self._x[k] = self.task.coordinates(contact.position_world, contact.rotation_world)
        if surface is not self._surface:
            self._surfaces.append((k, surface))
            self._surface = surface
        if not surface.constant_normal:
            self._normal[k] = surface.normal_at(contact.position_world)
        diagnostics = self.controller.diagnostics()
        for name, column in self._diagnostic_columns:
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
        self._t = add("t", 0.0)
        self._block = log.add_block(
            [
                ("q", n), ("v", n), ("tau", n), ("position_world", 3), ("wrench", 3),
                ("penetration", 0), ("contact_status", 0), ("wrench_measured", 3),
            ]
        )  # fmt: skip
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
        self._diagnostic_columns = [
            (name, add(CONTROLLER_PREFIX + name, value)) for name, value in diagnostics.items()
        ]
        self._estimate_columns = [(name, add(name, value)) for name, value in estimates.items()]
        self._s_column = log.columns.get(CONTROLLER_PREFIX + "s")
        # Scratch, not saved: the surface normal F and F_measured are derived with, written
        # per row for a surface whose normal varies; the surface of each stretch of rows.
        self._normal = add("normal", np.zeros(3), saved=False)
        self._surfaces: list[tuple[int, Surface]] = []
        self._surface: Surface | None = None


@kernel
def write_row(
    block: np.ndarray,
    k: int,
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    frame: np.ndarray,
    wrench: np.ndarray,
) -> None:
    """Row k of a log's block: q, q̇, τ, x, F̄, δ, in contact (1/0), the measured wrench.

    Parameters
    ----------
    block : the log's block (see ``LogWriter._allocate``), shape (capacity, 3n + 11).
    k : the row.
    q, v, tau : [rad], [rad/s], [N·m], shape (n,).
    frame : the contact state's frame (:data:`~afsmc_pin.simulation.plant.FRAME_ROWS`).
    wrench : the measured wrench [N], shape (3,).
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


def sample_values(reference: Reference, times: np.ndarray, out: np.ndarray) -> None:
    """Write η_d of ``reference`` at N times [s] into ``out``, shape (N, d).

    One vectorised call for the built-in references (:meth:`Reference.sample_times`).
    """
    out[...] = reference.sample_times(times).value
