"""The docs tables of online environment estimation (issue 14), from the study sweeps.

Run: ``python examples/online_estimation_tables.py --study two_link|panda|step|events
[--workers 2] [--set KEY=VALUE ...]``; prints a markdown table. The sweeps are
``configs/studies/online_estimation.yaml``, ``online_estimation_panda.yaml``,
``online_stiffness_step.yaml`` and ``paper_events.yaml`` (``afsmc-pin sweep`` runs them
too, with every metric).
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.reports.markdown import markdown_table
from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.experiments.studies.sweep_runner import run_sweep

STUDIES = {
    "two_link": "online_estimation.yaml",
    "panda": "online_estimation_panda.yaml",
    "step": "online_stiffness_step.yaml",
    "events": "paper_events.yaml",
}
#: The change of online_stiffness_step.yaml [s], the paper's stiffness before it [N/m] and
#: the targets of issue 23: k̂ within 10 % of the stiffness after the change and the force
#: within 10 % of F_d, each within 0.5 s of the change and for good.
STEP_TIME, K_BEFORE, K_BAND, F_BAND, TARGET_TIME = 5.0, 1.0e4, 0.10, 0.10, 0.5


def first_time_within(t: np.ndarray, error: np.ndarray, tolerance: np.ndarray | float) -> Any:
    """First time after which |error| ≤ tolerance for good [s], or None."""
    outside = np.abs(error) > tolerance
    if outside[-1]:
        return None
    return float(t[np.flatnonzero(outside)[-1] + 1]) if outside.any() else float(t[0])


def stiffness_after(events: list[dict[str, Any]]) -> float:
    """The true stiffness after the change [N/m] (a moved wall keeps the paper's k)."""
    scale = events[0].get("scale", {}) if events else {}
    return K_BEFORE * float(scale.get("stiffness", 1.0))


def step_metrics(arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> dict[str, Any]:
    """Times after the change at which k̂ and F are within 10 % for good [s], and the extremes.

    ``k_hat_within_10pct_s`` (None without estimation or if k̂ does not stay there),
    ``force_within_10pct_s``, ``k_hat_end_ratio`` (k̂ at the end over the true k), the
    largest and smallest force after the change [N].
    """
    t, after = arrays["t"], arrays["t"] >= STEP_TIME
    k_after = stiffness_after(meta.get("events") or [])
    metrics: dict[str, Any] = {"k_hat_within_10pct_s": None, "k_hat_end_ratio": None}
    if "est_stiffness" in arrays:
        k_error = arrays["est_stiffness"][after] - k_after
        reached = first_time_within(t[after], k_error, K_BAND * k_after)
        metrics["k_hat_within_10pct_s"] = None if reached is None else reached - STEP_TIME
        metrics["k_hat_end_ratio"] = float(arrays["est_stiffness"][-1] / k_after)
    F, F_d = arrays["F"][after, 0], arrays["F_d"][after, 0]
    reached = first_time_within(t[after], F - F_d, F_BAND * np.abs(F_d))
    metrics["force_within_10pct_s"] = None if reached is None else reached - STEP_TIME
    metrics["force_peak_after_step_N"] = float(np.max(F))
    metrics["force_min_after_step_N"] = float(np.min(F))
    return metrics


def events_metrics(arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> dict[str, Any]:
    """One table row per scheduled event: kind, start, error peak, recovery (``events_table``)."""
    from afsmc_pin.experiments.runs.metrics import event_metrics

    rows = []
    for event in event_metrics(arrays, meta.get("events") or []):
        recovery = event["recovery_time_s"]
        rows.append([event["type"], f"{event['start_s']:g}", cell(event["force_error_peak_N"]),
                     "— (not by the next event or the end)" if recovery is None
                     else cell(recovery)])  # fmt: skip
    return {"events_table": rows}


def event_label(events: Any) -> str:
    """'k ×5', 'k ×0.2' or 'wall moved 5 mm' for the case's change."""
    event = events[0]
    if "stiffness" in event.get("scale", {}):
        return f"k ×{event['scale']['stiffness']:g}"
    moved = 1e3 * (0.61 - event["set"]["point"][0])
    return f"wall moved {moved:.3g} mm toward the arm"


def verdict(row: dict[str, Any]) -> str:
    """'yes', or in numbers which target of issue 23 the row misses."""
    misses = []
    k_time, f_time = row["k_hat_within_10pct_s"], row["force_within_10pct_s"]
    if row.get("estimates.online"):
        if k_time is None or k_time > TARGET_TIME:
            misses.append("k̂ " + ("not within 10 % at the end" if k_time is None
                                  else f"within 10 % only after {k_time:.3g} s"))  # fmt: skip
    else:
        misses.append("no k̂ (fixed at the prior)")
    if f_time is None or f_time > TARGET_TIME:
        misses.append("F " + ("not within 10 % at the end" if f_time is None
                              else f"within 10 % only after {f_time:.3g} s"))  # fmt: skip
    return "yes" if not misses else "no: " + "; ".join(misses)


def online_label(section: Any) -> str:
    """'no', 'k̂' or 'k̂, n̂' for an ``estimates.online`` value."""
    if not section:
        return "no"
    return "k̂, n̂" if section.get("normal") else "k̂"


def gains_label(row: dict[str, Any]) -> str:
    """'derived' for ``controllers.afsmc: {}`` (gains from the model), else 'Table 2'."""
    return "derived" if row.get("controllers.afsmc") == {} else "Table 2"


def case_label(row: dict[str, Any]) -> str:
    """What a case changes: k̂ = scale·k, the true wall position, the believed normal."""
    if row.get("estimates.stiffness_scale") is not None:
        return f"k̂ = {row['estimates.stiffness_scale']:g}k"
    if row.get("environment.surface.point") is not None:
        return f"wall at x = {row['environment.surface.point'][0]:g} m (believed 0.61)"
    if row.get("estimates.surface") is not None:
        return f"believed normal {row['estimates.surface']['normal']}"
    return "exact"


def cell(value: Any, digits: int = 3) -> str:
    """A number rounded for the table; '—' for none."""
    return "—" if value is None else f"{value:.{digits}g}"


def table(study: str, workers: int, overrides: list[str]) -> list[str]:
    """Run one study and return its markdown lines."""
    sweep = Sweep.from_yaml(PROJECT_ROOT / "configs" / "studies" / STUDIES[study], overrides)
    extra = {"step": step_metrics, "events": events_metrics}.get(study)
    results = run_sweep(sweep, workers, None, progress=False, extra_metrics=extra)
    rows = []
    if study == "events":  # one row per event of each case (a list metric: not flattened)
        for result in results.results:
            overrides = result.case.overrides
            online = online_label(overrides.get("estimates.online"))
            for event in result.metrics.get("events_table", []):
                rows.append([gains_label(overrides), online, result.status, *event])
    for row in results.rows() if study != "events" else []:
        online = online_label(row.get("estimates.online"))
        if study == "step":
            rows.append([event_label(row["events"]), gains_label(row), online, row["status"],
                         cell(row["k_hat_within_10pct_s"]), cell(row["k_hat_end_ratio"], 4),
                         cell(row["force_within_10pct_s"]),
                         cell(row["force_peak_after_step_N"]),
                         cell(row["force_min_after_step_N"]), verdict(row)])  # fmt: skip
            continue
        case = case_label(row)
        position = [value for key, value in row.items() if key.startswith("position_max_abs_error")]
        rows.append([case, online, row["status"],
                     cell(row["force_overshoot_percent"]), cell(row["force_settling_time_s"]),
                     cell(row["force_steady_mean_abs_error_N"]),
                     cell(max((v for v in position if v is not None), default=None))])  # fmt: skip
    if study == "events":
        header = ["gains", "online", "status", "event", "at [s]", "force error peak [N]",
                  "recovery to ±5 % [s]"]  # fmt: skip
    elif study == "step":
        header = ["change at 5 s", "gains", "online", "status",
                  "k̂ within 10 % after [s]", "k̂/k at the end", "F within 10 % after [s]",
                  "F max after [N]", "F min after [N]", "targets met (0.5 s)"]  # fmt: skip
    else:
        header = ["case", "online", "status", "overshoot [%]", "settling [s]",
                  "steady |F − F_d| [N]", "max tangential error after 3 s [m]"]  # fmt: skip
    return markdown_table(header, rows)


def main() -> None:
    """Parse the arguments, run the study, print its table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--study", choices=sorted(STUDIES), default="two_link")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args()
    print("\n".join(table(args.study, args.workers, args.set)))


if __name__ == "__main__":
    main()
