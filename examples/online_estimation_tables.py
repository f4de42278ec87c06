"""The README tables of online environment estimation (issue 14), from the study sweeps.

Run: ``python examples/online_estimation_tables.py --study two_link|panda|step
[--workers 2] [--set KEY=VALUE ...]``; prints a markdown table. The sweeps are
``configs/studies/online_estimation.yaml``, ``online_estimation_panda.yaml`` and
``online_stiffness_step.yaml`` (``afsmc-pin sweep`` runs them too, with every metric).
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from afsmc_pin.experiments.config import PROJECT_ROOT
from afsmc_pin.experiments.markdown import markdown_table
from afsmc_pin.experiments.sweep import Sweep, run_sweep

STUDIES = {
    "two_link": "online_estimation.yaml",
    "panda": "online_estimation_panda.yaml",
    "step": "online_stiffness_step.yaml",
}
#: The ×5 step of online_stiffness_step.yaml [s], the stiffness after it [N/m] (the paper's
#: k = 1e4 N/m × 5) and the bands of issue 14.
STEP_TIME, K_AFTER, K_BAND, F_BAND = 5.0, 5.0e4, 0.05, 0.10


def first_time_within(t: np.ndarray, error: np.ndarray, tolerance: np.ndarray | float) -> Any:
    """First time after which |error| ≤ tolerance for good [s], or None."""
    outside = np.abs(error) > tolerance
    if outside[-1]:
        return None
    return float(t[np.flatnonzero(outside)[-1] + 1]) if outside.any() else float(t[0])


def step_metrics(arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> dict[str, Any]:
    """Times after the step at which k̂ is within 5 % of 5k and F within 10 % of F_d [s].

    Also the largest and smallest force after the step [N].
    """
    t, after = arrays["t"], arrays["t"] >= STEP_TIME
    metrics: dict[str, Any] = {"k_hat_within_5pct_s": None}
    if "est_stiffness" in arrays:
        k_error = arrays["est_stiffness"][after] - K_AFTER
        reached = first_time_within(t[after], k_error, K_BAND * K_AFTER)
        metrics["k_hat_within_5pct_s"] = None if reached is None else reached - STEP_TIME
    F, F_d = arrays["F"][after, 0], arrays["F_d"][after, 0]
    reached = first_time_within(t[after], F - F_d, F_BAND * np.abs(F_d))
    metrics["force_within_10pct_s"] = None if reached is None else reached - STEP_TIME
    metrics["force_peak_after_step_N"] = float(np.max(F))
    metrics["force_min_after_step_N"] = float(np.min(F))
    return metrics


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
    extra = step_metrics if study == "step" else None
    results = run_sweep(sweep, workers, None, progress=False, extra_metrics=extra)
    rows = []
    for row in results.rows():
        online = online_label(row.get("estimates.online"))
        if study == "step":
            rows.append([gains_label(row), online, row["status"],
                         cell(row["k_hat_within_5pct_s"]), cell(row["force_within_10pct_s"]),
                         cell(row["force_peak_after_step_N"]),
                         cell(row["force_min_after_step_N"]),
                         cell(row["force_steady_mean_abs_error_N"])])  # fmt: skip
            continue
        case = case_label(row)
        position = [value for key, value in row.items() if key.startswith("position_max_abs_error")]
        rows.append([case, online, row["status"],
                     cell(row["force_overshoot_percent"]), cell(row["force_settling_time_s"]),
                     cell(row["force_steady_mean_abs_error_N"]),
                     cell(max((v for v in position if v is not None), default=None))])  # fmt: skip
    if study == "step":
        header = ["gains", "online", "status", "k̂ within 5 % of 5k after [s]",
                  "F within 10 % after [s]", "F max after the step [N]",
                  "F min after the step [N]", "steady |F − F_d| [N]"]  # fmt: skip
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
