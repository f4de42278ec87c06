"""Write a reproduction's report: report.md, report.html, figures, table3.csv, claims.csv."""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any, NamedTuple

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
from afsmc_pin.experiments.studies.sweep_table import SweepTable
from afsmc_pin.output_files import atomic_write_text, output_subdirectory
from afsmc_pin.reproduce.claim_evidence import readings
from afsmc_pin.reproduce.claim_tests import instability_lambda
from afsmc_pin.reproduce.claims import (
    DEPENDS,
    NOT_EVALUATED,
    NOT_REPRODUCED,
    REPRODUCED,
    ClaimResult,
    evaluate_claims,
    write_claims_csv,
)
from afsmc_pin.reproduce.figures import curve_label, write_figures
from afsmc_pin.reproduce.paper_experiments import FORCE_RATE, PAPER_EXPERIMENTS
from afsmc_pin.reproduce.results import Reproduction, metric
from afsmc_pin.reproduce.table3 import TABLE3_COLUMNS, Table3, table3, write_table3_csv

#: Columns of each experiment's case table: header, metric, format.
CASE_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("overshoot [%]", "force_overshoot_percent", "{:.3g}"),
    ("settling [s]", "force_settling_time_s", "{:.3g}"),
    ("steady |F−F_d| [N]", "force_steady_mean_abs_error_N", "{:.3g}"),
    ("max F [N]", "force_max_N", "{:.4g}"),
    ("x2 error after 3 s [mm]", "position_max_abs_error_after_3s_m.z", "{:.3g}e-3"),
    ("x2 settles [s]", "position_settling_time_s.z", "{:.3g}"),
    ("max |τ1|, |τ2| [N·m]", "torque_max_abs_Nm", "{}"),
)

#: The ERRATA interpretation choices and what the paper configs use.
ERRATA_CHOICES = (
    "Eq. (55): the standard point-mass model (m2 on 2L1L2cos q2, cos(q1+q2) in G1), from the "
    "URDF through Pinocchio.",
    "Eq. (56): NB and PB are MATLAB's sigmf with slope 50 (`membership: paper_steep`).",
    "Law: τ = −(θ̂ᵀW + K_P s + K_I∫s) with eq. (44)'s signs; s = q̇ − q̇_r; the plant feels −JᵀF̄.",
    "Initial state: at rest, touching the wall with zero force at (0.61, 0), elbow up "
    "(q0 ≈ (−0.787, 1.574) rad).",
    "Ḟ: `sensing.force_rate` = `model` (Ḟ = k̂ẋ) or `filtered_derivative` (50 Hz low-pass "
    "derivative of the measured force): both run in Figs. 4-6, 8 and Table 3.",
    "x: `sensing.position` = `estimated_fk` (x = FK(q) with L̂) or `measured` (motion "
    "capture): both run in Figs. 7-8 (with the exact L they coincide).",
    "Uncertainty levels: k̂ ∈ {0.5k, k, 1.5k, 2k}, L̂ ∈ {L, 1.1L, 1.2L}; Fig. 8 pairs "
    "(1.5k, 1.1L) and (2k, 1.2L).",
    "Contact: a run that loses contact stops (`simulation.on_contact_loss: stop`) and counts "
    "as unstable in Fig. 9.",
)


class ReportFiles(NamedTuple):
    """What :func:`write_report` wrote and found."""

    markdown: Path
    html: Path
    claims_csv: Path
    table3_csvs: list[Path]
    claims: list[ClaimResult]
    tables3: list[Table3]


def write_report(
    reproduction: Reproduction, out_dir: Path, command: str, workers: int = 1
) -> ReportFiles:
    """Write every output file of a reproduction into ``out_dir``.

    Parameters
    ----------
    reproduction : the runs.
    out_dir : the report directory (``runs/`` inside it holds the sweeps).
    command : the command line that made it (quoted in the report).
    workers : processes that draw the figures (:func:`write_figures`).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    claims = evaluate_claims(reproduction)
    claims_csv = write_claims_csv(claims, out_dir / "claims.csv")
    tables3: list[Table3] = []
    table3_csvs: list[Path] = []
    if reproduction.has("table3"):
        for reading in readings(reproduction, "table3"):
            force_rate = reading.get(FORCE_RATE, "model")
            table = table3(reproduction, force_rate)
            name = "table3.csv" if force_rate == "model" else f"table3_{force_rate}.csv"
            table3_csvs.append(write_table3_csv(table, out_dir / name))
            tables3.append(table)
    figures = write_figures(reproduction, output_subdirectory(out_dir, "figures"), workers)
    blocks = _document(reproduction, claims, tables3, figures, command)
    title = f"afsmc_pin: reproduction of the paper's section 4 ({reproduction.mode.name})"
    markdown = out_dir / "report.md"
    atomic_write_text(markdown, to_markdown(blocks, out_dir))
    page = out_dir / "report.html"
    atomic_write_text(page, to_html(blocks, title))
    return ReportFiles(markdown, page, claims_csv, table3_csvs, claims, tables3)


def _document(
    rep: Reproduction,
    claims: list[ClaimResult],
    tables3: list[Table3],
    figures: dict[str, Any],
    command: str,
) -> list[Block]:
    mode = rep.mode
    counts = Counter(result.verdict for result in claims)
    settings = (
        "as the files in `configs/paper/` say: plant step and control period 0.2 ms (RK4), "
        "the horizons given with each experiment"
        if mode.max_duration is None
        else f"quick: plant step {mode.step:g} s, control period {mode.period:g} s, horizons "
        f"cut to {mode.max_duration:g} s; claims about settling need the full run and are "
        "not evaluated, and so is a comparison of overshoots where the force is still rising "
        "when its run ends (marked ≥)"
    )
    blocks: list[Block] = [
        Heading("Reproduction of section 4 of the AFSMC paper", 1),
        Paragraph(
            f"Made by `{command}` in {rep.wall_time_s:.0f} s of wall time. Runs: {settings}. "
            "Every case's config, metrics and thinned log are under `runs/<experiment>/`."
        ),
        Paragraph(
            "Verdicts: "
            + ", ".join(
                f"{counts.get(v, 0)} {v}"
                for v in (REPRODUCED, DEPENDS, NOT_REPRODUCED, NOT_EVALUATED)
            )
            + ". A claim tested under both readings of an ERRATA choice is *reproduced* if it "
            "holds under each, *depends on interpretation* if under one only."
        ),
        Table(
            ["claim", "experiment", "verdict"],
            [[r.claim.statement, r.claim.experiment, r.verdict] for r in claims],
        ),
    ]
    if rep.skipped:
        blocks.append(
            Paragraph("Not run: " + "; ".join(f"{key} ({why})" for key, why in rep.skipped.items()))
        )
    if tables3:
        blocks += _table3_blocks(tables3)
    for experiment in PAPER_EXPERIMENTS:
        if not rep.has(experiment.key):
            continue
        blocks.append(Heading(experiment.title))
        blocks.append(Paragraph(f"Paper: {experiment.paper_says}"))
        table = rep.tables[experiment.key]
        blocks.append(
            Paragraph(
                f"Ran `configs/paper/{experiment.sweep_file}`: {len(table.results)} cases, "
                f"horizon {_horizons(table)} s"
                + (
                    f", each ERRATA reading of {', '.join(experiment.interpretations)}"
                    if experiment.interpretations
                    else ""
                )
                + "."
            )
        )
        for figure in figures.get(experiment.key, []):
            blocks.append(Image(figure.path, figure.caption))
        blocks.append(_case_table(rep, experiment.key, experiment.curves))
        if experiment.key == "fig09":
            first, largest = instability_lambda(rep)
            blocks.append(
                Paragraph(
                    f"Smallest unstable λ: {first:g}."
                    if first is not None
                    else f"No λ tried was unstable; the largest tried is λ = {largest:g}."
                )
            )
        for result in claims:
            if result.claim.experiment == experiment.key:
                blocks.append(
                    Paragraph(
                        f"**{result.claim.statement}** — {result.verdict}. Test: "
                        f"{result.claim.test}. Ours: {result.numbers}."
                    )
                )
    blocks.append(Heading("Interpretation choices (ERRATA.md)"))
    blocks += [Paragraph("- " + choice) for choice in ERRATA_CHOICES]
    blocks.append(Heading("Files"))
    blocks.append(
        Code(
            "report.md, report.html   this report (the HTML embeds the figures)\n"
            "claims.csv               claim, experiment, statement, test, our numbers, verdict\n"
            "table3.csv               Table 3, Ḟ = k̂ẋ: paper, ours, relative error\n"
            "table3_<reading>.csv     Table 3 under the other Ḟ reading\n"
            "figures/*.png            the figures\n"
            "runs/<experiment>/       results.csv, sweep.yaml, case_NNN/ per case"
        )
    )
    return blocks


def _table3_blocks(tables3: list[Table3]) -> list[Block]:
    blocks: list[Block] = [Heading("Table 3: paper vs ours")]
    blocks.append(
        Table(
            ["Ḟ reading", *(f"{name} mean rel. error" for name, _, _ in TABLE3_COLUMNS)],
            [
                [table.force_rate, *(f"{e * 100:.1f} %" for e in table.mean_relative_error())]
                for table in tables3
            ],
        )
    )
    for table in tables3:
        header = ["K_P0", "K_I0"]
        for name, _, _ in TABLE3_COLUMNS:
            header += [f"{name} paper", f"{name} ours"]
        rows = []
        for row in table.rows:
            cells = [f"{row.K_P0:g}", f"{row.K_I0:g}"]
            for paper, ours in zip(row.paper, row.ours, strict=True):
                cells += [f"{paper:.4f}", f"{ours:.4f}"]
            rows.append(cells)
        blocks.append(
            Paragraph(
                f"Ḟ reading `{table.force_rate}`, {table.horizon_s:g} s horizon; "
                f"relative to the penetration max(x1) − x1e the x1 column's mean error is "
                f"{table.penetration_relative_error() * 100:.1f} %:"
            )
        )
        blocks.append(Table(header, rows))
    return blocks


def _case_table(rep: Reproduction, key: str, curves: tuple[str, ...]) -> Table:
    header = ["case", "reading", "status", *(name for name, _, _ in CASE_COLUMNS)]
    rows = []
    for result in rep.tables[key].results:
        reading = ", ".join(
            f"{k.rsplit('.', 1)[-1]}={v}"
            for k, v in result.case.overrides.items()
            if k.startswith("sensing.")
        )
        cells = [curve_label(result, curves), reading or "-"]
        cells.append(result.status)
        for _, name, fmt in CASE_COLUMNS:
            cells.append(_cell(metric(result, name), fmt))
        rows.append(cells)
    return Table(header, rows)


def _horizons(table: SweepTable) -> str:
    """The cases' simulated durations, e.g. ``10`` or ``10, 3``."""
    durations = dict.fromkeys(
        table.sweep.case_config(result.case).simulation.duration for result in table.results
    )
    return ", ".join(f"{duration:g}" for duration in durations)


def _cell(value: Any, fmt: str) -> str:
    if value is None:
        return "-"
    if isinstance(value, list):
        return ", ".join(f"{v:.4g}" for v in value)
    if fmt.endswith("e-3"):
        return f"{value * 1e3:.3g}"
    return fmt.format(value) if isinstance(value, (int, float)) else str(value)
