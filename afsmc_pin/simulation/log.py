"""The run log: one row per control step, saved as ``log.npz``."""

from __future__ import annotations

import json
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from afsmc_pin.exceptions import RunDirectoryError
from afsmc_pin.output_files import atomic_open

#: Fields every log has, with their meaning (shapes: N rows, n joints, m task axes, l = 1).
LOG_FIELDS = {
    "t": "time [s], (N,)",
    "q": "joint positions [rad], (N, n)",
    "v": "joint velocities [rad/s], (N, n)",
    "tau": "applied joint torques [N·m], (N, n)",
    "saturated": "joints whose commanded torque was clipped at the effort limit, (N, n) bool",
    "x": "true task coordinates of the task frame [m, rad], (N, m)",
    "x_d": "desired task coordinates [m, rad], (N, m)",
    "q_d": "desired posture q_d of the J⁻ s_q term [rad], (N, n)",
    "F": "true contact force along the true inward surface normal [N], (N, l): what the "
    "task metrics judge",
    "F_measured": "the force the controller measured along the same normal [N], (N, l): F "
    "plus the sensor's noise (sensing.force_noise_std)",
    "F_d": "desired contact force [N], (N, l)",
    "s": "joint-space sliding variable of eq. (16) [rad/s], (N, n) (NaN if the controller "
    "has none)",
    "in_contact": "whether the environment pushes, (N,) bool",
    "position_world": "true world position of the task frame [m], (N, 3)",
    "wrench": "true force the end effector exerts on the environment, world [N], (N, 3)",
    "penetration": "depth inside the surface [m], (N,) (< 0: free space)",
}
CONTROLLER_PREFIX = "ctrl_"
#: Fields of a run whose controller learns the environment online (``estimates.online``).
ESTIMATE_FIELDS = {
    "est_stiffness": "online stiffness estimate k̂ [N/m], (N,)",
    "est_surface_point": "estimated surface point, world [m], (N, 3)",
    "est_normal": "estimated outward surface normal, world, (N, 3)",
}


class Log:
    """Preallocated log columns, one row per control step, written in place.

    A writer allocates each field once (:meth:`add`), fills row :attr:`rows` of the columns
    it writes, then counts the row (:meth:`count_row`); no dictionary is built per row.
    Float fields written together may share one block (:meth:`add_block`), a row of which is
    one copy.
    Columns may be *scratch* (``saved=False``): kept while the run goes, not returned by
    :meth:`arrays` (values the saved fields are derived from).

    Parameters
    ----------
    capacity : most rows.
    """

    def __init__(self, capacity: int) -> None:
        self.capacity = max(int(capacity), 1)
        #: rows written so far
        self.rows = 0
        self.columns: dict[str, np.ndarray] = {}
        self._saved: list[str] = []

    def add(
        self,
        name: str,
        like: Any,
        saved: bool = True,
        fill: float | bool = 0,
    ) -> np.ndarray:
        """Allocate the column ``name`` for values of the shape and dtype of ``like``.

        Returns the column, shape (capacity,) + like's shape, filled with ``fill``; its
        rows are written in place.
        """
        value = np.asarray(like)
        column = np.zeros((self.capacity, *value.shape), dtype=value.dtype)  # lazily mapped
        if fill:
            column[...] = fill
        self.columns[name] = column
        if saved:
            self._saved.append(name)
        return column

    def add_block(self, fields: list[tuple[str, int]]) -> np.ndarray:
        """Allocate float columns side by side in one block, so that one copy writes a row.

        ``fields`` lists (name, width) in the block's column order; a width of 0 is a
        scalar field (column shape (capacity,)), else (capacity, width). Each field's column
        is a view of the block (returned, shape (capacity, Σ max(width, 1))), scratch until
        :meth:`save` marks it saved.
        """
        total = sum(max(width, 1) for _, width in fields)
        block = np.zeros((self.capacity, total))  # lazily mapped
        start = 0
        for name, width in fields:
            self.columns[name] = block[:, start] if width == 0 else block[:, start : start + width]
            start += max(width, 1)
        return block

    def add_view(self, name: str, view: np.ndarray) -> None:
        """Save ``view`` (of a block's columns, shape (capacity, ...)) as the column ``name``."""
        self.columns[name] = view
        self._saved.append(name)

    def save(self, name: str) -> None:
        """Save the column ``name`` of a block (the saved fields keep the order of the calls)."""
        self._saved.append(name)

    def count_row(self) -> None:
        """Count the row just written (row :attr:`rows` of every column)."""
        self.rows += 1

    def row(self, index: int) -> dict[str, Any]:
        """One row of the saved fields (field name -> value, views of the columns)."""
        return {name: self.columns[name][index] for name in self._saved}

    def arrays(self) -> dict[str, np.ndarray]:
        """The saved fields of the rows written so far ({} before the first row)."""
        if self.rows == 0:
            return {}
        if self.rows == self.capacity:  # a column in a block is copied out of it
            return {name: np.ascontiguousarray(self.columns[name]) for name in self._saved}
        return {name: self.columns[name][: self.rows].copy() for name in self._saved}


def save_log(path: Path, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
    """Write ``log.npz``: the arrays and a JSON string ``meta`` (axes, names, status).

    The file is replaced atomically: a reader or a kill never sees half an archive.
    """
    fields: dict[str, Any] = {"meta": np.array(json.dumps(meta)), **arrays}
    with atomic_open(Path(path), "wb") as handle:
        np.savez_compressed(handle, **fields)


def load_log(path: Path) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Read a ``log.npz`` written by :func:`save_log`.

    Raises
    ------
    RunDirectoryError
        If the file is missing, not an .npz archive, corrupt (bad CRC, truncated, a member
        that is not an array), holds a non-numeric field or a ``meta`` that is not a JSON
        object.
    """
    path = Path(path)
    if not path.is_file():
        raise RunDirectoryError(f"no log at '{path}'")
    if not zipfile.is_zipfile(path):  # else np.load tries it as a pickle and says so
        raise RunDirectoryError(f"'{path}' is not a readable log: not an .npz archive")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {key: data[key] for key in data.files if key != "meta"}
            meta = json.loads(str(data["meta"])) if "meta" in data.files else {}
    except (OSError, ValueError, EOFError, KeyError, zlib.error, zipfile.BadZipFile) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise RunDirectoryError(f"'{path}' is not a readable log: {reason}") from None
    if not isinstance(meta, dict):
        raise RunDirectoryError(f"'{path}' is not a log of afsmc-pin: its meta is not a mapping")
    for key, array in arrays.items():
        if not isinstance(array, np.ndarray):  # a member whose .npy header is damaged
            raise RunDirectoryError(
                f"'{path}' is not a readable log: member '{key}' is not an array (corrupt)"
            )
        if array.dtype.kind not in "biuf":
            raise RunDirectoryError(
                f"'{path}' is not a log of afsmc-pin: field '{key}' holds {array.dtype} "
                "values, not numbers"
            )
    return arrays, meta
