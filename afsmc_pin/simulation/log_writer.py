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

from afsmc_pin.contacts.surface import Surface
from afsmc_pin.controllers.controller import Controller
from afsmc_pin.references.reference import Reference
from afsmc_pin.references.reference_set import ReferenceSet
from afsmc_pin.robot.task_space import TaskSpace
from afsmc_pin.simulation.log import CONTROLLER_PREFIX, Log
from afsmc_pin.simulation.plant import ContactState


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
        k, force = self.log.rows, contact.contact
        self._q[k] = q
        self._v[k] = v
        self._tau[k] = tau
        if saturated is not None:
            self._saturated[k] = saturated
        if self.x_per_row:
            self._x[k] = self.task.coordinates(contact.position_world, contact.rotation_world)
        self._position_world[k] = contact.position_world
        self._wrench[k] = force.force_on_environment
        self._penetration[k] = force.penetration
        self._in_contact[k] = force.in_contact
        self._wrench_measured[k] = wrench
        self._normal[k] = surface.normal_at(contact.position_world)
        diagnostics = self.controller.diagnostics()
        for name, column in self._diagnostic_columns:
            column[k] = diagnostics[name]
        if self._estimate_columns:
            estimates = self.controller.context.environment.log_fields()
            for name, column in self._estimate_columns:
                column[k] = estimates[name]
        self.log.count_row()

    def derive(self, start: int, stop: int) -> None:
        """Fill the derived fields of rows [start, stop).

        t, the references F_d, x_d, q_d at t, x of a position task, F and F_measured, s.
        """
        if self._diagnostic_columns is None:  # no row written
            return
        rows = slice(start, stop)
        t = self._t[rows] = np.arange(start, stop) * self.period
        sample_values(self.references.force, t, self._F_d[rows])
        sample_values(self.references.position, t, self._x_d[rows])
        sample_values(self.references.posture, t, self._q_d[rows])
        if not self.x_per_row:  # x selects world position coordinates
            self._x[rows] = self.task.from_world(self._position_world[rows])
        # Along the true inward normal: row by row n_in · F̄, as a (1, 3) @ (3, 1) product.
        normal_in = -self._normal[rows, None, :]
        self._F[rows] = (normal_in @ self._wrench[rows, :, None])[:, 0]
        self._F_measured[rows] = (normal_in @ self._wrench_measured[rows, :, None])[:, 0]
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
        """Allocate every column, in the order of ``log.npz``, from the first row's values."""
        add, n, references = self.log.add, len(q), self.references
        diagnostics = self.controller.diagnostics()
        estimates = self.controller.context.environment.log_fields()
        self._t = add("t", 0.0)
        self._q = add("q", q)
        self._v = add("v", v)
        self._tau = add("tau", tau)
        self._saturated = add("saturated", np.zeros(n, dtype=bool))
        self._x = add("x", np.zeros(self.task.m))
        self._x_d = add("x_d", np.zeros(references.position.size))
        self._q_d = add("q_d", np.zeros(references.posture.size))
        self._F = add("F", np.zeros(1))
        self._F_measured = add("F_measured", np.zeros(1))
        self._F_d = add("F_d", np.zeros(references.force.size))
        # s is the controller's (derived from ctrl_s), NaN if it has none.
        self._s = add("s", np.zeros(n), fill=0.0 if "s" in diagnostics else np.nan)
        self._in_contact = add("in_contact", contact.contact.in_contact)
        self._position_world = add("position_world", contact.position_world)
        self._wrench = add("wrench", contact.contact.force_on_environment)
        self._penetration = add("penetration", contact.contact.penetration)
        self._diagnostic_columns = [
            (name, add(CONTROLLER_PREFIX + name, value)) for name, value in diagnostics.items()
        ]
        self._estimate_columns = [(name, add(name, value)) for name, value in estimates.items()]
        self._s_column = self.log.columns.get(CONTROLLER_PREFIX + "s")
        # Scratch, not saved: what F and F_measured are derived from.
        self._wrench_measured = add("wrench_measured", wrench, saved=False)
        self._normal = add("normal", np.zeros(3), saved=False)


def sample_values(reference: Reference, times: np.ndarray, out: np.ndarray) -> None:
    """Write η_d of ``reference`` at N times [s] into ``out``, shape (N, d).

    One vectorised call for the built-in references (:meth:`Reference.sample_times`).
    """
    out[...] = reference.sample_times(times).value
