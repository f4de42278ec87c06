"""Summary statistics of a Monte Carlo study: success rate with its interval, percentiles."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np

#: The percentiles the summary reports [%].
PERCENTILES = (5.0, 50.0, 95.0)
#: Two-sided 95 % standard normal quantile.
Z_95 = 1.959963984540054


def wilson_interval(successes: int, trials: int, z: float = Z_95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95 % by default).

    For p̂ = k/n: (p̂ + z²/2n ± z √(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n). Unlike the normal
    approximation it stays inside [0, 1] and is not empty at k = 0 or k = n.

    Returns
    -------
    (low, high); (0, 1) when there are no trials.
    """
    if trials == 0:
        return 0.0, 1.0
    p = successes / trials
    denominator = 1.0 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


class MetricSummary(NamedTuple):
    """Percentiles of one metric over the samples where it is defined.

    Attributes
    ----------
    count : samples with a finite value.
    percentiles : value at each of :data:`PERCENTILES` (linear interpolation), or None.
    """

    count: int  # type: ignore[assignment]  # a field, shadowing tuple.count
    percentiles: tuple[float, ...] | None


class ControllerSummary(NamedTuple):
    """One controller's outcome over the study's samples.

    Attributes
    ----------
    samples : number of samples.
    successes : samples that met every criterion.
    interval : Wilson 95 % interval of the success rate.
    statuses : samples per run status.
    metrics : metric name -> :class:`MetricSummary`.
    """

    samples: int
    successes: int
    interval: tuple[float, float]
    statuses: dict[str, int]
    metrics: dict[str, MetricSummary]

    @property
    def rate(self) -> float:
        """Fraction of samples that succeeded."""
        return self.successes / self.samples if self.samples else math.nan

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form (``summary.json``)."""
        return {
            "samples": self.samples,
            "successes": self.successes,
            "success_rate": self.rate,
            "success_rate_wilson_95": list(self.interval),
            "statuses": self.statuses,
            "metrics": {
                name: {
                    "count": summary.count,
                    **{
                        f"p{p:g}": (None if summary.percentiles is None else value)
                        for p, value in zip(
                            PERCENTILES,
                            summary.percentiles or (None,) * len(PERCENTILES),
                            strict=True,
                        )
                    },
                }
                for name, summary in self.metrics.items()
            },
        }


def metric_summary(values: Sequence[Any]) -> MetricSummary:
    """Percentiles of the finite numbers in ``values`` (None, NaN and text skipped)."""
    numbers = np.array(
        [float(v) for v in values if _is_number(v) and math.isfinite(float(v))], dtype=float
    )
    if numbers.size == 0:
        return MetricSummary(0, None)
    return MetricSummary(
        int(numbers.size), tuple(float(v) for v in np.percentile(numbers, PERCENTILES))
    )


def summarise(
    rows: Sequence[Mapping[str, Any]], metrics: Sequence[str], passed_key: str = "passed"
) -> ControllerSummary:
    """Summarise one controller's rows (each with ``status``, the metrics and ``passed``)."""
    successes = sum(bool(row[passed_key]) for row in rows)
    statuses: dict[str, int] = {}
    for row in rows:
        statuses[str(row["status"])] = statuses.get(str(row["status"]), 0) + 1
    return ControllerSummary(
        len(rows),
        successes,
        wilson_interval(successes, len(rows)),
        statuses,
        {name: metric_summary([row.get(name) for row in rows]) for name in metrics},
    )


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool)
