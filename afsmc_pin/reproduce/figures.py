"""The paper's figures from our runs, laid out like its panels (a, b, c).

Where an ERRATA choice was run both ways each reading is one row of panels. The curves come
from the thinned logs the sweeps wrote (one sample every 2 ms), so a 1-ms torque kick is
drawn lower than its true peak; the tables use the peaks of every control step.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path
from typing import Any, NamedTuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.output_files import atomic_savefig  # noqa: E402
from afsmc_pin.reproduce.claim_evidence import reading_label, readings
from afsmc_pin.reproduce.claim_tests import FIG9_LAMBDAS, unstable
from afsmc_pin.reproduce.paper_experiments import (  # noqa: E402
    CONTROLLER,
    LAMBDA,
    LINK_LENGTH,
    STIFFNESS,
    paper_experiment,
)
from afsmc_pin.reproduce.results import Reproduction, case_log, metric  # noqa: E402
from afsmc_pin.reproduce.table3 import TABLE3_COLUMNS, table3  # noqa: E402

#: Label of a curve key's value in a legend.
CURVE_LABELS = {
    STIFFNESS: "k̂ = {:g}k",
    LINK_LENGTH: "L̂ = {:g}L",
    LAMBDA: "λ = {:g}",
    CONTROLLER: "{}",
}
PANEL_WIDTH, PANEL_HEIGHT, DPI = 4.2, 3.0, 100


class Figure(NamedTuple):
    """A written figure: its PNG file and caption."""

    path: Path
    caption: str


def plot_text(text: str) -> str:
    """Text for matplotlib's fonts, which lack Ḟ and ẋ (drawn as F and x)."""
    return text.replace("Ḟ = k̂ẋ", "dF/dt = k̂ dx/dt").replace("Ḟ", "dF/dt")


def curve_label(result: CaseResult, curves: Sequence[str]) -> str:
    """The legend label of a case: its curve keys' values (``k̂ = 1.5k, L̂ = 1.1L``)."""
    parts = []
    for key in curves:
        if key in result.case.overrides:
            value = result.case.overrides[key]
            parts.append(CURVE_LABELS.get(key, key + "={}").format(value))
    return ", ".join(parts) or "exact model"


def _panels(rows: int, columns: int, title: str):
    figure, axes = plt.subplots(
        rows, columns, figsize=(PANEL_WIDTH * columns, PANEL_HEIGHT * rows + 0.5), squeeze=False
    )
    figure.suptitle(title)
    return figure, axes


def _save(figure: Any, path: Path) -> Path:
    figure.tight_layout()
    atomic_savefig(figure, path, dpi=DPI)
    plt.close(figure)
    return path


def _task_panels(
    rep: Reproduction, key: str, out_dir: Path, file_name: str | None = None
) -> Figure:
    """Figs. 4, 6, 7, 8: (a) x1, (b) x2, (c) force, one row per reading; ``file_name``.png."""
    experiment = paper_experiment(key)
    title = experiment.title if file_name is None else "Fig. 4: task trajectories, exact model"
    all_readings = readings(rep, key)
    figure, axes = _panels(len(all_readings), 3, title)
    for row, reading in zip(axes, all_readings, strict=True):
        row_title = plot_text(reading_label(reading))
        reference_drawn = False
        for result in rep.cases(key, **{k.replace(".", "__"): v for k, v in reading.items()}):
            log = case_log(result)
            if not log:
                continue
            label = curve_label(result, experiment.curves)
            t = log["t"]
            row[0].plot(t, log["x"][:, 0], label=label)
            row[1].plot(t, log["x"][:, 1], label=label)
            row[2].plot(t, log["F"][:, 0], label=label)
            if not reference_drawn:
                row[1].plot(t, log["x_d"][:, 1], "k--", lw=1, label="x2_d")
                row[2].plot(t, log["F_d"][:, 0], "k--", lw=1, label="F_d")
                reference_drawn = True
        for axis, letter, unit in zip(row, "abc", ("x1 [m]", "x2 [m]", "F [N]"), strict=True):
            axis.set_title(f"({letter}) {row_title}" if row_title else f"({letter})", fontsize=9)
            axis.set_xlabel("t [s]")
            axis.set_ylabel(unit)
            axis.grid(alpha=0.3)
        row[2].legend(fontsize=7)
    path = _save(figure, out_dir / f"{file_name or key}.png")
    return Figure(path, title)


def _fig05(rep: Reproduction, out_dir: Path) -> Figure:
    """Fig. 5: (a) joint angles, (b) torques, one row per reading."""
    all_readings = readings(rep, "fig04_05")
    title = "Fig. 5: joint trajectories and control inputs, exact model"
    figure, axes = _panels(len(all_readings), 2, title)
    for row, reading in zip(axes, all_readings, strict=True):
        result = rep.case("fig04_05", **{k.replace(".", "__"): v for k, v in reading.items()})
        log = case_log(result)
        name = plot_text(reading_label(reading))
        if log:
            for j in range(log["q"].shape[1]):
                row[0].plot(log["t"], log["q"][:, j], label=f"q{j + 1}")
                row[1].plot(log["t"], log["tau"][:, j], label=f"τ{j + 1}")
        for axis, letter, unit in zip(row, "ab", ("q [rad]", "τ [N·m]"), strict=True):
            axis.set_title(f"({letter}) {name}", fontsize=9)
            axis.set_xlabel("t [s]")
            axis.set_ylabel(unit)
            axis.grid(alpha=0.3)
            axis.legend(fontsize=7)
        peaks = metric(result, "torque_max_abs_after_kick_Nm") or []
        if peaks:  # the kick at t = 0 would flatten the rest
            bound = 1.2 * max(peaks)
            row[1].set_ylim(-bound, bound)
    path = _save(figure, out_dir / "fig05.png")
    return Figure(path, title + " (torque axis clipped to 1.2 × the peak after 0.1 s)")


def _fig09(rep: Reproduction, out_dir: Path) -> Figure:
    """Fig. 9: (a) the force for λ = 0.1..2; (b) overshoot and settling time over every λ."""
    experiment = paper_experiment("fig09")
    figure, axes = _panels(1, 2, experiment.title)
    force_axis, trend_axis = axes[0]
    for lam in FIG9_LAMBDAS:
        result = rep.case("fig09", controller__lambda=lam)
        log = case_log(result)
        if log:
            force_axis.plot(log["t"], log["F"][:, 0], label=f"λ = {lam:g}")
    force_axis.axhline(20.0, color="k", ls="--", lw=1, label="F_d")
    force_axis.set(xlabel="t [s]", ylabel="F [N]", title="(a) force")
    force_axis.legend(fontsize=7)
    force_axis.grid(alpha=0.3)
    cases = sorted(rep.tables["fig09"].results, key=lambda r: r.case.overrides[LAMBDA])
    lambdas = np.array([r.case.overrides[LAMBDA] for r in cases], dtype=float)
    overshoot = np.array(
        [np.nan if unstable(r) else _number(metric(r, "force_overshoot_percent")) for r in cases]
    )
    settling = np.array([_number(metric(r, "force_settling_time_s")) for r in cases])
    trend_axis.semilogx(lambdas, overshoot, "o-", label="overshoot [%]")
    trend_axis.semilogx(lambdas, settling, "s-", label="settling time [s]")
    for lam, result in zip(lambdas, cases, strict=True):
        if unstable(result):
            trend_axis.axvline(lam, color="r", ls=":", lw=1)
    trend_axis.set(xlabel="λ [1/s]", title="(b) every λ run (red: unstable)")
    trend_axis.legend(fontsize=7)
    trend_axis.grid(alpha=0.3)
    path = _save(figure, out_dir / "fig09.png")
    return Figure(path, experiment.title)


def _fig10(rep: Reproduction, out_dir: Path) -> Figure:
    """Fig. 10: (a) force tracking with a steady-state inset, (b) force error."""
    experiment = paper_experiment("fig10")
    figure, axes = _panels(1, 2, experiment.title)
    force_axis, error_axis = axes[0]
    inset = force_axis.inset_axes((0.45, 0.15, 0.5, 0.4))
    for result in rep.tables["fig10"].results:
        log = case_log(result)
        if not log:
            continue
        label = curve_label(result, experiment.curves)
        t, F, F_d = log["t"], log["F"][:, 0], log["F_d"][:, 0]
        force_axis.plot(t, F, label=label)
        error_axis.plot(t, F - F_d, label=label)
        late = t >= 0.6 * t[-1]
        inset.plot(t[late], F[late])
    force_axis.axhline(20.0, color="k", ls="--", lw=1, label="F_d")
    inset.set_title("steady state", fontsize=7)
    inset.tick_params(labelsize=6)
    force_axis.set(xlabel="t [s]", ylabel="F [N]", title="(a) force tracking")
    error_axis.set(xlabel="t [s]", ylabel="F − F_d [N]", title="(b) force error")
    for axis in (force_axis, error_axis):
        axis.grid(alpha=0.3)
        axis.legend(fontsize=7, loc="upper left")
    path = _save(figure, out_dir / "fig10.png")
    return Figure(path, experiment.title)


def _table3(rep: Reproduction, out_dir: Path) -> Figure:
    """Table 3 as bars: paper vs ours for each column and gain pair."""
    title = "Table 3: paper (grey) vs ours, per initial gain pair"
    reading_values = [r.get("sensing.force_rate", "model") for r in readings(rep, "table3")]
    tables = [table3(rep, value) for value in reading_values]
    figure, axes = _panels(1, len(TABLE3_COLUMNS), title)
    labels = [f"{row.K_P0:g}/{row.K_I0:g}" for row in tables[0].rows]
    positions = np.arange(len(labels))
    width = 0.8 / (len(tables) + 1)
    for column, (axis, (name, _, unit)) in enumerate(zip(axes[0], TABLE3_COLUMNS, strict=True)):
        axis.bar(positions, [row.paper[column] for row in tables[0].rows], width, color="0.6",
                 label="paper")  # fmt: skip
        for number, table in enumerate(tables, start=1):
            axis.bar(positions + number * width, [row.ours[column] for row in table.rows], width,
                     label=f"ours, dF/dt: {table.force_rate}")  # fmt: skip
        axis.set_xticks(positions + width * len(tables) / 2, labels, rotation=60, fontsize=7)
        axis.set(title=name, ylabel=f"[{unit}]", xlabel="K_P0/K_I0")
        if column == 0:  # x1 lives just past the wall at 0.61 m
            top = max(max(row.paper[0], row.ours[0]) for table in tables for row in table.rows)
            axis.set_ylim(0.61, top + 0.001)
        axis.legend(fontsize=6)
    path = _save(figure, out_dir / "table3.png")
    return Figure(path, title)


def _number(value: Any) -> float:
    return float(value) if isinstance(value, (int, float)) else float("nan")


def _figure_jobs(rep: Reproduction) -> list[tuple[str, Callable[..., Figure]]]:
    """(experiment key, ``draw(rep, out_dir=...)``) of every figure to draw, in order."""
    jobs: list[tuple[str, Callable[..., Figure]]] = []
    if rep.has("fig04_05"):
        jobs.append(("fig04_05", partial(_task_panels, key="fig04_05", file_name="fig04")))
        jobs.append(("fig04_05", _fig05))
    jobs += [(key, partial(_task_panels, key=key)) for key in ("fig06", "fig07", "fig08")]
    jobs += [("fig09", _fig09), ("table3", _table3), ("fig10", _fig10)]
    return [(key, draw) for key, draw in jobs if rep.has(key)]


#: The reproduction that forked drawing processes read (set in the parent before the fork).
_SHARED: Reproduction | None = None


def _draw_shared(draw: Callable[..., Figure], out_dir: Path) -> Figure:
    """Draw one figure of :data:`_SHARED`, in a forked process."""
    assert _SHARED is not None
    return draw(_SHARED, out_dir=out_dir)


def write_figures(rep: Reproduction, out_dir: Path, workers: int = 1) -> dict[str, list[Figure]]:
    """Write every figure whose experiment was run; return them by experiment key.

    With ``workers`` > 1 (and ``fork``, as on Linux) the figures are drawn in that many
    forked processes, which read the reproduction from the parent's memory: each figure is
    independent, and drawing them is most of a report's time.
    """
    global _SHARED
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = _figure_jobs(rep)
    processes = min(workers, len(jobs))
    if processes > 1 and "fork" in multiprocessing.get_all_start_methods():
        _SHARED = rep
        try:
            context = multiprocessing.get_context("fork")
            with ProcessPoolExecutor(processes, mp_context=context) as pool:
                drawn = list(pool.map(_draw_shared, [d for _, d in jobs], [out_dir] * len(jobs)))
        finally:
            _SHARED = None
    else:
        drawn = [draw(rep, out_dir=out_dir) for _, draw in jobs]
    figures: dict[str, list[Figure]] = {}
    for (key, _), figure in zip(jobs, drawn, strict=True):
        figures.setdefault(key, []).append(figure)
    return figures
