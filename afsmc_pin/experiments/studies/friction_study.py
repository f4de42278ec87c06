"""The joint-friction study: every arm config × every controller with friction on the plant.

Each config runs with the same joint dynamics on the true plant for every joint (Coulomb,
static and viscous friction, armature: ``robot.friction`` and ``robot.armature``). A run
passes if it passes acceptance (:func:`~afsmc_pin.experiments.studies.acceptance.judge`: mean
force error over the last 2 s, path and orientation after 3 s...) and meets its task (the
run's ``task`` verdict: max |F − F_d| over its last second within tolerance, which a
stick-slip cycle that averages out does not). By default the controller does not know
them (its model is the URDF's); with ``known`` it is told (``estimates.robot.friction``
and ``estimates.robot.armature`` the plant's) and compensates
(``controller.friction_compensation``). The runs go through the acceptance sweeps (one
executor for every run). A cell that fails says why in numbers: the stick-slip of the
force (range, amplitude and frequency over the second half of the run) and the joints
that stick (:func:`~afsmc_pin.experiments.runs.metrics.stick_slip_metrics`).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.executors.executor import Executor
from afsmc_pin.experiments.reports.markdown import markdown_table
from afsmc_pin.experiments.studies.acceptance import (
    DEFAULT_CONTROLLERS,
    AcceptanceTable,
    Verdict,
    judge,
    short_detail,
)
from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.experiments.studies.sweep_runner import run_sweeps

#: A joint counts in a failing cell's note when it sticks this share of the window or more.
STUCK_NOTE_FRACTION = 0.2


class JointDynamics(NamedTuple):
    """The plant's joint dynamics of the study, the same on every joint.

    Attributes
    ----------
    coulomb : F_c [N·m].
    static : F_s [N·m], None for F_c.
    viscous : b [N·m·s/rad].
    armature : I_a [kg·m²].
    """

    coulomb: float = 1.0
    static: float | None = None
    viscous: float = 0.1
    armature: float = 0.1

    def friction_section(self) -> dict[str, float]:
        """The ``friction`` section of these dynamics."""
        section = {"coulomb": self.coulomb, "viscous": self.viscous}
        if self.static is not None:
            section["static"] = self.static
        return section

    def describe(self) -> str:
        """One line: F_c, F_s, b and I_a with units."""
        static = f", breakaway {self.static:g} N·m" if self.static is not None else ""
        return (
            f"Coulomb {self.coulomb:g} N·m{static}, viscous {self.viscous:g} N·m·s/rad, "
            f"armature {self.armature:g} kg·m² on every joint"
        )


def study_overrides(dynamics: JointDynamics, duration: float, known: bool) -> dict[str, Any]:
    """The dotted overrides of every run: the plant's joints, the duration, what is known.

    Unknown, the controller's model keeps its URDF's friction but does not compensate it.
    """
    overrides: dict[str, Any] = {
        "simulation.duration": duration,
        "robot.friction": dynamics.friction_section(),
        "robot.armature": dynamics.armature,
    }
    if known:
        overrides["estimates.robot.friction"] = dynamics.friction_section()
        overrides["estimates.robot.armature"] = dynamics.armature
    # Unknown: no compensation, whatever the config says (its URDF may declare friction).
    overrides["controller.friction_compensation"] = known
    return overrides


def _joint_ranges(joints: Sequence[int]) -> str:
    """1-based joint numbers as ranges: (1, 2, 3, 5) → 'j1–3, j5'."""
    parts: list[str] = []
    numbers = sorted(j + 1 for j in joints)
    start = previous = numbers[0]
    for number in [*numbers[1:], None]:
        if number is not None and number == previous + 1:
            previous = number
            continue
        parts.append(f"j{start}" if start == previous else f"j{start}–{previous}")
        if number is not None:
            start = previous = number
    return ", ".join(parts)


def stick_slip_note(metrics: dict[str, Any]) -> str:
    """The force's stick-slip and the sticking joints of a run, in one short phrase."""
    if "stick_slip_force_range_N" not in metrics:
        return ""
    low, high = metrics["stick_slip_force_range_N"]
    note = (
        f"F {low:.3g}–{high:.3g} N (±{metrics['stick_slip_amplitude_N']:.2g} N at "
        f"{metrics['stick_slip_frequency_Hz']:.2g} Hz)"
    )
    stuck = metrics["joint_stuck_fraction"]
    sticking = [j for j, value in enumerate(stuck) if value >= STUCK_NOTE_FRACTION]
    if sticking:
        shares = [100 * stuck[j] for j in sticking]
        note += (
            f", {_joint_ranges(sticking)} stuck {min(shares):.0f}–{max(shares):.0f} %"
            if len(sticking) > 1
            else f", {_joint_ranges(sticking)} stuck {shares[0]:.0f} %"
        )
    return note


class FrictionStudy(NamedTuple):
    """The verdicts of the study, and how it was run.

    Attributes
    ----------
    dynamics : the plant's joint dynamics.
    known : whether the controller was told them (and compensated).
    duration : simulated time of each run [s].
    table : the acceptance table of the runs.
    """

    dynamics: JointDynamics
    known: bool
    duration: float
    table: AcceptanceTable

    @property
    def counts(self) -> tuple[int, int]:
        """(runs that pass, runs)."""
        verdicts = [study_verdict(r) for t in self.table.tables for r in t.results]
        return sum(v.passed for v in verdicts), len(verdicts)

    def markdown(self) -> str:
        """One row per arm config, one column per controller; a failing cell says why."""
        controllers = self.table.controllers
        lines = markdown_table(
            ["experiment", *controllers],
            ([t.sweep.name, *map(_cell, t.results)] for t in self.table.tables),
        )
        passed, total = self.counts
        told = (
            "told to the controller, compensated (friction_compensation)"
            if self.known
            else "unknown to the controller"
        )
        lines += [
            "",
            f"{passed} of {total} runs pass; {self.dynamics.describe()}, {told}; "
            f"{self.duration:g} s each. ✓: force error % of F_d over the last 2 s / largest "
            "tangential error after 3 s in mm / largest orientation error after 3 s in degrees "
            "(rotation axes); ✗: what failed (the acceptance criteria, and "
            "max |F − F_d| over the last second against the task's tolerance), then the force "
            "over the second half of the run (range, ± half its peak-to-peak at the rate of "
            f"its cycles) and the joints stuck ≥ {100 * STUCK_NOTE_FRACTION:.0f} % of that "
            "time.",
        ]
        return "\n".join(lines)


def study_verdict(result: CaseResult) -> Verdict:
    """Acceptance's verdict, failed too when the run missed its task (max |F − F_d|)."""
    verdict = judge(result)
    metrics = result.metrics
    if metrics.get("task") != "missed" or result.status != "completed":
        return verdict  # met; or a run that did not complete, which acceptance fails already
    force = metrics.get("task_force_error_max_N")
    tolerance = metrics.get("task_force_tolerance_N")
    reason = (
        f"max |F − F_d| {force:.3g} N > {tolerance:.3g} N"
        if force is not None and tolerance is not None and force > tolerance
        else "task missed"
    )
    return verdict._replace(passed=False, failures=(*verdict.failures, reason))


def _cell(result: CaseResult) -> str:
    verdict = study_verdict(result)
    if verdict.passed:
        return f"✓ {short_detail(verdict)}".rstrip()
    note = stick_slip_note(result.metrics)
    return "✗ " + "; ".join(verdict.failures) + (f"; {note}" if note else "")


def run_friction_study(
    config_paths: Sequence[Path],
    dynamics: JointDynamics | None = None,
    duration: float = 10.0,
    known: bool = False,
    controllers: Sequence[str] = DEFAULT_CONTROLLERS,
    workers: int = 1,
    out_dir: Path | None = None,
    overrides: dict[str, Any] | None = None,
    progress: bool = True,
    executor: Executor | None = None,
    resume: bool = False,
) -> FrictionStudy:
    """Run every controller on every config with ``dynamics`` on the plant's joints.

    Parameters
    ----------
    config_paths : experiment files.
    dynamics : the plant's joint friction and armature (default: :class:`JointDynamics` ()).
    duration : simulated time of each run [s].
    known : tell the controller (estimates) and switch its friction compensation on.
    controllers, workers, out_dir, progress, executor : as for
        :func:`~afsmc_pin.experiments.studies.acceptance.run_acceptance`.
    overrides : more dotted overrides, applied after the study's.
    resume : keep the runs ``out_dir`` already holds (same config); run the others.
    """
    dynamics = dynamics if dynamics is not None else JointDynamics()
    if duration <= 0:
        raise ConfigError("--duration", f"must be > 0 (got {duration})")
    for name, value in dynamics._asdict().items():
        if value is not None and not value >= 0:
            raise ConfigError(f"--{name}", f"must be >= 0 (got {value})")
    every = {**study_overrides(dynamics, duration, known), **(overrides or {})}
    sweeps = [
        Sweep(path, grid={"controller.type": list(controllers)}, overrides=every, name=path.stem)
        for path in map(Path, config_paths)
    ]
    out_dirs = [None if out_dir is None else Path(out_dir) / sweep.name for sweep in sweeps]
    tables = run_sweeps(
        sweeps, workers, out_dirs, progress, log_selection=None, label="friction",
        executor=executor, resume=resume,
    )  # fmt: skip
    table = AcceptanceTable(tuple(controllers), tuple(tables))
    return FrictionStudy(dynamics, known, duration, table)


def _block_pattern(name: str) -> re.Pattern[str]:
    """``<!-- name -->`` (its line), anything, ``<!-- /name -->``: a generated block."""
    return re.compile(rf"(<!-- {re.escape(name)} -->\n)(.*?)(<!-- /{re.escape(name)} -->)", re.S)


def replace_block(text: str, name: str, content: str) -> str:
    """``text`` with what lies between ``<!-- name -->`` and ``<!-- /name -->`` replaced.

    Raises
    ------
    ConfigError
        If the document has no such block.
    """
    pattern = _block_pattern(name)
    if not pattern.search(text):
        raise ConfigError(
            "--readme", f"has no block '<!-- {name} -->' ... '<!-- /{name} -->' to replace"
        )
    body = content.rstrip("\n") + "\n"
    return pattern.sub(lambda match: match.group(1) + body + match.group(3), text)
