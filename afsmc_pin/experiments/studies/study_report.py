"""What a Monte Carlo study writes: rows, summary, plots, report.md and report.html.

- ``rows.csv`` (and ``rows.parquet`` when pyarrow is installed): one row per sample and
  controller (draws, status, verdict, every metric), both readable by ``pandas``.
- ``summary.json`` and ``summary.md``: per controller, the success rate with its Wilson
  95 % interval, the statuses, and the 5/50/95 percentiles of the summary metrics.
- ``plots/``: a histogram of each summary metric (controllers overlaid), each drawn
  parameter against each metric (failures marked ×), and the success rate against each
  parameter (samples binned by the parameter's quantiles).
- ``report.md`` and the self-contained ``report.html``: the above, ending with the worst
  cases and the ``afsmc-pin run`` command that reruns each one.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple, TextIO

import numpy as np

from afsmc_pin.experiments.reports.document import (
    Block,
    Code,
    Heading,
    Image,
    Paragraph,
    Table,
    to_html,
    to_markdown,
)
from afsmc_pin.experiments.studies.montecarlo import MonteCarloStudy
from afsmc_pin.experiments.studies.study_summary import PERCENTILES, ControllerSummary
from afsmc_pin.experiments.studies.sweep_table import csv_cell
from afsmc_pin.output_files import (
    atomic_open,
    atomic_savefig,
    atomic_write,
    atomic_write_text,
    output_subdirectory,
)

#: Bins of the success-rate-against-parameter plots (quantiles of the parameter).
SUCCESS_BINS = 8


class StudyFiles(NamedTuple):
    """The files :func:`write_study_outputs` wrote."""

    rows: list[Path]
    summary: Path
    plots: list[Path]
    markdown: Path
    html: Path


def write_rows(rows: Sequence[Mapping[str, Any]], out_dir: Path) -> list[Path]:
    """``rows.csv`` (always) and ``rows.parquet`` (with pyarrow), atomically."""
    columns = list(dict.fromkeys(key for row in rows for key in row))

    def write(stream: TextIO) -> None:
        writer = csv.DictWriter(stream, columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({key: csv_cell(row.get(key)) for key in columns})

    paths = [atomic_write(out_dir / "rows.csv", write)]
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return paths
    arrays = [_arrow_column(pa, [row.get(key) for row in rows]) for key in columns]
    table = pa.Table.from_arrays(arrays, names=columns)
    with atomic_open(out_dir / "rows.parquet", "wb") as handle:
        pq.write_table(table, handle)
    paths.append(out_dir / "rows.parquet")
    return paths


def summary_markdown(study: MonteCarloStudy, summaries: Mapping[str, ControllerSummary]) -> str:
    """The success table and one percentile table per summary metric, in markdown."""
    return to_markdown(_summary_blocks(study, summaries), Path("."))


def _summary_blocks(
    study: MonteCarloStudy, summaries: Mapping[str, ControllerSummary]
) -> list[Block]:
    blocks: list[Block] = [
        Table(
            ["controller", "samples", "success", "rate", "Wilson 95 %", "statuses"],
            [
                [
                    label,
                    str(s.samples),
                    str(s.successes),
                    f"{s.rate * 100:.1f} %",
                    f"[{s.interval[0] * 100:.1f}, {s.interval[1] * 100:.1f}] %",
                    ", ".join(f"{k}: {v}" for k, v in s.statuses.items()),
                ]
                for label, s in summaries.items()
            ],
        )
    ]
    for name in study.summary_metrics:
        rows = []
        for label, s in summaries.items():
            metric = s.metrics[name]
            values = metric.percentiles or (None,) * len(PERCENTILES)
            rows.append([label, str(metric.count), *(_number(v) for v in values)])
        header = ["controller", "defined in", *(f"p{p:g}" for p in PERCENTILES)]
        blocks += [Paragraph(f"`{name}`"), Table(header, rows)]
    return blocks


def write_summary(
    study: MonteCarloStudy, summaries: Mapping[str, ControllerSummary], out_dir: Path
) -> Path:
    """``summary.json`` (returned) and ``summary.md``."""
    data = {
        "study": study.name,
        "samples": study.samples,
        "seed": study.spec.seed,
        "criteria": [c.text for c in study.criteria],
        "controllers": {label: s.as_dict() for label, s in summaries.items()},
    }
    atomic_write_text(out_dir / "summary.md", summary_markdown(study, summaries) + "\n")
    return atomic_write_text(out_dir / "summary.json", json.dumps(data, indent=2) + "\n")


def plot_study(
    study: MonteCarloStudy, rows: Sequence[Mapping[str, Any]], out_dir: Path
) -> list[Path]:
    """Histograms, parameter scatters and binned success rates, into ``out_dir/plots``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plots = output_subdirectory(out_dir, "plots")
    parameters = _parameter_columns(study, rows)
    by_label = {label: [r for r in rows if r["controller"] == label] for label in study.controllers}
    paths: list[Path] = []
    for name in study.summary_metrics:
        figure, axis = plt.subplots(figsize=(6.5, 3.6))
        for label, group in by_label.items():
            values = _numbers([r.get(name) for r in group])
            if values.size:
                axis.hist(values, bins=30, alpha=0.5, label=f"{label} ({values.size})")
        axis.set_xlabel(name)
        axis.set_ylabel("samples")
        axis.set_title(f"{study.name}: {name}")
        axis.legend(fontsize="small")
        paths.append(_save(plt, figure, plots / f"hist_{_file_name(name)}.png"))
        if not parameters:
            continue
        figure, axes = plt.subplots(
            1, len(parameters), figsize=(3.3 * len(parameters) + 0.5, 3.4), squeeze=False
        )
        for axis, parameter in zip(axes[0], parameters, strict=True):
            for number, (label, group) in enumerate(by_label.items()):
                color = f"C{number}"
                for passed, marker in ((True, "o"), (False, "x")):
                    chosen = [r for r in group if bool(r["passed"]) == passed]
                    x = np.array([_float(r.get(parameter)) for r in chosen])
                    y = np.array([_float(r.get(name)) for r in chosen])
                    keep = np.isfinite(x) & np.isfinite(y)
                    axis.scatter(
                        x[keep], y[keep], s=10 if passed else 22, marker=marker, color=color,
                        alpha=0.6, label=f"{label} {'pass' if passed else 'fail'}",
                    )  # fmt: skip
            axis.set_xlabel(parameter, fontsize="small")
            axis.set_ylabel(name, fontsize="small")
        axes[0][0].legend(fontsize="x-small")
        figure.suptitle(f"{name} against the drawn parameters (× failed)")
        paths.append(_save(plt, figure, plots / f"scatter_{_file_name(name)}.png"))
    if parameters:
        figure, axes = plt.subplots(
            1, len(parameters), figsize=(3.3 * len(parameters) + 0.5, 3.2), squeeze=False
        )
        for axis, parameter in zip(axes[0], parameters, strict=True):
            for label, group in by_label.items():
                centres, rates = binned_success(group, parameter)
                axis.plot(centres, np.asarray(rates) * 100, "o-", label=label, markersize=3)
            axis.set_xlabel(parameter, fontsize="small")
            axis.set_ylabel("success [%]")
            axis.set_ylim(-5, 105)
        axes[0][0].legend(fontsize="x-small")
        figure.suptitle(f"Success rate against each parameter ({SUCCESS_BINS} quantile bins)")
        paths.append(_save(plt, figure, plots / "success_rate.png"))
    return paths


def binned_success(
    rows: Sequence[Mapping[str, Any]], parameter: str, bins: int = SUCCESS_BINS
) -> tuple[list[float], list[float]]:
    """Success rate per quantile bin of ``parameter``: (bin centres, rates in [0, 1])."""
    values = np.array([_float(r.get(parameter)) for r in rows])
    passed = np.array([bool(r["passed"]) for r in rows])
    keep = np.isfinite(values)
    values, passed = values[keep], passed[keep]
    if values.size == 0:
        return [], []
    edges = np.unique(np.quantile(values, np.linspace(0, 1, bins + 1)))
    if edges.size < 2:
        return [float(values[0])], [float(np.mean(passed))]
    index = np.clip(np.searchsorted(edges, values, side="right") - 1, 0, edges.size - 2)
    centres, rates = [], []
    for b in range(edges.size - 1):
        members = index == b
        if members.any():
            centres.append(float(np.mean(values[members])))
            rates.append(float(np.mean(passed[members])))
    return centres, rates


def write_report(
    study: MonteCarloStudy,
    rows: Sequence[Mapping[str, Any]],
    summaries: Mapping[str, ControllerSummary],
    plots: Sequence[Path],
    out_dir: Path,
    command: str,
    where: str,
) -> tuple[Path, Path]:
    """``report.md`` and ``report.html``; they end with the worst cases and their reruns."""
    blocks: list[Block] = [
        Heading(f"Monte Carlo study: {study.name}", 1),
        Paragraph(study.spec.description or ""),
        Paragraph(
            f"{study.samples} samples (seed {study.spec.seed}) × {len(study.controllers)} "
            f"controller(s) ({', '.join(study.controllers)}) on `{study.base_path.name}`, run "
            f"on {where}. A sample succeeds when it meets every criterion: "
            + ", ".join(f"`{c.text}`" for c in study.criteria)
            + "."
        ),
        Code(command),
        Heading("Uncertain parameters"),
        Table(
            ["key", "distribution", "apply"],
            [
                [
                    f"`{key}`",
                    ", ".join(
                        f"{k}: {v}"
                        for k, v in dist.model_dump(exclude={"apply", "elements"}).items()
                        if v is not None
                    )
                    + ("" if dist.elements is None else f", elements {dist.elements}"),
                    dist.apply,
                ]
                for key, dist in study.spec.parameters.items()
            ],
        ),
        Heading("Summary"),
        *_summary_blocks(study, summaries),
        Heading("Plots"),
        *(Image(path, path.stem.replace("_", " ")) for path in plots),
        Heading("Worst cases"),
    ]
    worst = study.worst(rows)
    if not worst:
        blocks.append(Paragraph("No sample failed."))
    for row in worst:
        drawn = ", ".join(f"{k} = {_number(row.get(k))}" for k in _parameter_columns(study, [row]))
        blocks += [
            Paragraph(
                f"**sample {row['sample']}, {row['controller']}**: {row['status']}"
                + (f" ({row['message']})" if row["message"] else "")
                + f"; failed `{row['failed_criteria']}`; {drawn}"
            ),
            Code(study.rerun_command(row)),
        ]
    markdown = atomic_write_text(out_dir / "report.md", to_markdown(blocks, out_dir))
    page = atomic_write_text(out_dir / "report.html", to_html(blocks, study.name))
    return markdown, page


def write_study_outputs(
    study: MonteCarloStudy,
    rows: Sequence[Mapping[str, Any]],
    out_dir: Path,
    command: str,
    where: str,
    plots: bool = True,
) -> StudyFiles:
    """Rows, summary, plots and report of a finished study."""
    out_dir = Path(out_dir)
    summaries = study.summaries(rows)
    row_files = write_rows(rows, out_dir)
    summary = write_summary(study, summaries, out_dir)
    figures = plot_study(study, rows, out_dir) if plots else []
    markdown, page = write_report(study, rows, summaries, figures, out_dir, command, where)
    return StudyFiles(row_files, summary, figures, markdown, page)


# ---------------------------------------------------------------------- helpers
def _parameter_columns(study: MonteCarloStudy, rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """The drawn columns that are numbers (``seed`` excluded)."""
    if not study.draws:
        return []
    columns = [c for c in study.draws[0].columns if c != "seed"]
    return [c for c in columns if any(np.isfinite(_float(r.get(c))) for r in rows)]


def _float(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        return math.nan
    return float(value)


def _numbers(values: Sequence[Any]) -> np.ndarray:
    array = np.array([_float(v) for v in values])
    return array[np.isfinite(array)]


def _number(value: Any) -> str:
    if value is None:
        return "—"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _file_name(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def _save(plt: Any, figure: Any, path: Path) -> Path:
    figure.tight_layout()
    atomic_savefig(figure, path, dpi=100)
    plt.close(figure)
    return path


def _arrow_column(pa: Any, values: list[Any]) -> Any:
    """One Parquet column: bool, int, float or text (a mixed column becomes text)."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.array(values, pa.bool_())
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pa.array(values, pa.int64())
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return pa.array([None if v is None else float(v) for v in values], pa.float64())
    return pa.array([None if v is None else _text(v) for v in values], pa.string())


def _text(value: Any) -> str:
    return json.dumps(value) if isinstance(value, (dict, list)) else str(value)
