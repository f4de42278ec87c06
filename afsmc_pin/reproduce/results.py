"""The results of a reproduction: one sweep table per paper experiment, and their logs."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.experiments.studies.sweep_table import SweepTable
from afsmc_pin.reproduce.paper_experiments import RunMode
from afsmc_pin.simulation.log import load_log


@dataclass(frozen=True)
class Reproduction:
    """Every paper experiment's results.

    Attributes
    ----------
    mode : how the sweeps were run (full or quick).
    tables : experiment key -> its sweep table (a key is missing if it was not run).
    wall_time_s : wall-clock time of the runs [s].
    skipped : experiment key -> why it was not run.
    """

    mode: RunMode
    tables: Mapping[str, SweepTable]
    wall_time_s: float
    skipped: Mapping[str, str] = field(default_factory=dict)

    def has(self, key: str) -> bool:
        """Whether experiment ``key`` was run."""
        return key in self.tables

    def cases(self, key: str, **where: Any) -> list[CaseResult]:
        """The cases of experiment ``key`` whose overrides match ``where``.

        ``where`` maps a dotted key, with ``__`` for the dots (``sensing__force_rate``),
        to a value; a case that does not set the key matches when the value is None.
        """
        wanted = {name.replace("__", "."): value for name, value in where.items()}
        return [
            result
            for result in self.tables[key].results
            if all(_same(result.case.overrides.get(k), v) for k, v in wanted.items())
        ]

    def case(self, key: str, **where: Any) -> CaseResult:
        """The one case of experiment ``key`` matching ``where`` (see :meth:`cases`)."""
        matches = self.cases(key, **where)
        if len(matches) != 1:
            raise KeyError(f"{key}: {len(matches)} cases match {where}, expected one")
        return matches[0]

    def values(self, key: str, name: str) -> list[Any]:
        """The values experiment ``key``'s cases take for the dotted key ``name``, in order."""
        seen: dict[Any, None] = {}
        for result in self.tables[key].results:
            if name in result.case.overrides:
                seen.setdefault(_hashable(result.case.overrides[name]), None)
        return list(seen)


def metric(result: CaseResult, name: str) -> Any:
    """A metric of a case: ``name`` may be dotted (``a.b``) or indexed (``a[1]``, 1-based).

    Returns None if the case has no such metric (e.g. it was not built).
    """
    value: Any = result.metrics
    if name in value:  # a name with a dot of its own (``..._after_0.1s_...``)
        return value[name]
    base, _, index = name.partition("[")
    for part in _parts(base, value):
        if not isinstance(value, Mapping) or part not in value:
            return None
        value = value[part]
    if index:
        position = int(index.rstrip("]")) - 1
        value = value[position] if isinstance(value, list) and position < len(value) else None
    return value


def case_log(result: CaseResult) -> dict[str, np.ndarray]:
    """The (thinned) log a case wrote; empty if it wrote none."""
    if result.out_dir is None or not (Path(result.out_dir) / "log.npz").is_file():
        return {}
    arrays, _ = load_log(Path(result.out_dir) / "log.npz")
    return arrays


def _parts(dotted: str, metrics: Mapping[str, Any]) -> list[str]:
    """Split ``a.b`` into keys, keeping a top-level name that itself holds dots whole."""
    for name in metrics:
        if "." in name and (dotted == name or dotted.startswith(name + ".")):
            rest = dotted[len(name) + 1 :]
            return [name, *(rest.split(".") if rest else [])]
    return dotted.split(".")


def _same(actual: Any, wanted: Any) -> bool:
    if isinstance(actual, (int, float)) and isinstance(wanted, (int, float)):
        return bool(np.isclose(float(actual), float(wanted), rtol=1e-12, atol=0.0))
    return bool(actual == wanted)


def _hashable(value: Any) -> Any:
    return tuple(value) if isinstance(value, list) else value
