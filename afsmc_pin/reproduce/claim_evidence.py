"""What the test of a claim is made of: the paper's words as numbers, evidence, measurements.

The thresholds that say what we took each qualitative word of section 4 to mean ("a few
seconds", "slightly", "much lower"), the :class:`Evidence` of a claim under one ERRATA
reading, and the measurements of the runs the tests compare (overshoots that may be lower
bounds, settling times, x2 errors), with the undecided cases kept undecided.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Sequence
from typing import Any, NamedTuple

from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.reproduce.paper_experiments import (
    FORCE_RATE,
    POSITION,
    paper_experiment,
)
from afsmc_pin.reproduce.results import Reproduction, metric

#: How the report names each reading of an ERRATA choice.
READING_LABELS = {
    (FORCE_RATE, "model"): "Ḟ = k̂ẋ",
    (FORCE_RATE, "filtered_derivative"): "Ḟ = filtered dF/dt",
    (POSITION, "estimated_fk"): "x = FK(q) with L̂",
    (POSITION, "measured"): "x measured",
}


#: The paper's task axes: x1 toward the wall (world x), x2 vertical (world z).
X2 = "z"


#: The paper's x2 stroke [m] (x2_d goes from 0 to 0.5 m).
X2_STROKE = 0.5


#: The paper's force reference F_d [N].
F_D = 20.0


#: "a few seconds" [s].
FEW_SECONDS = 5.0


#: "insignificant" / "little affected" x2 error after 3 s [m] (1 % of the stroke).
X2_SMALL_ERROR = 0.005


#: "slightly" larger overshoot: at most this many percentage points of F_d.
SLIGHT_OVERSHOOT_PP = 5.0


#: Settling times "differ little": spread within this fraction of the exact-model one.
SETTLING_SPREAD = 0.1


#: "chattering-free": torque total variation after 0.1 s below this [N·m/s].
CHATTER_FREE_TV = 10.0


#: "converge": final joint speeds below this [rad/s].
CONVERGED_SPEED = 1e-2


#: "much lower" torque increase: at most this fraction of the other's.
MUCH_LOWER = 0.5


#: λ at which the paper's loop becomes unstable ("about 4"): accepted interval.
PAPER_UNSTABLE_LAMBDA = (3.0, 5.0)


#: Table 3 "matches": mean relative error of every column at most this.
TABLE3_TOLERANCE = 0.10


#: "almost identical" transients: rise times within this ratio.
SAME_RISE_RATIO = 1.25


#: Table 3's gain steps: (base pair, pair with K_I0 raised, pair with K_P0 raised by as much).
GAIN_STEPS = (
    ((100, 100), (100, 150), (150, 100)),
    ((150, 150), (150, 300), (300, 150)),
    ((300, 300), (300, 450), (450, 300)),
)


#: Table 3's pairs at a fixed K_P0 (K_I0 rising), and at a fixed K_I0 (K_P0 rising).
FIXED_K_P0 = ((100, (100, 150, 450)), (150, (100, 150, 300)), (300, (150, 300, 450)))


FIXED_K_I0 = ((100, (100, 150)), (150, (150, 300)), (300, (150, 300, 450)))


class Evidence(NamedTuple):
    """A claim tested under one reading.

    Attributes
    ----------
    reading : the ERRATA readings used (empty when there is no choice).
    holds : whether the claim holds; None if the runs cannot decide.
    numbers : our numbers behind it, one line.
    """

    reading: str
    holds: bool | None
    numbers: str


# ---------------------------------------------------------------------- helpers
def readings(reproduction: Reproduction, key: str) -> list[dict[str, Any]]:
    """Every combination of the experiment's ERRATA readings that was run (``[{}]`` if none)."""
    choices = [
        (name, reproduction.values(key, name))
        for name in paper_experiment(key).interpretations
        if reproduction.values(key, name)
    ]
    combos = itertools.product(*(values for _, values in choices))
    names = [name for name, _ in choices]
    return [dict(zip(names, combo, strict=True)) for combo in combos]


def reading_label(reading: dict[str, Any]) -> str:
    """``Ḟ = k̂ẋ, x measured``... (empty for no reading)."""
    return ", ".join(READING_LABELS.get((k, v), f"{k}={v}") for k, v in reading.items())


def _where(reading: dict[str, Any], **more: Any) -> dict[str, Any]:
    where = {key.replace(".", "__"): value for key, value in reading.items()}
    where.update({key.replace(".", "__"): value for key, value in more.items()})
    return where


def _settling(result: CaseResult, name: str = "force_settling_time_s") -> float | None:
    """A settling time, ∞ for a completed run that never settled, None for a failed run."""
    value = metric(result, name)
    if value is None:
        return math.inf if result.status == "completed" else None
    return float(value)


def _strictly_increasing(values: Sequence[float | None]) -> bool | None:
    if any(value is None for value in values) or all(v == math.inf for v in values):
        return None
    numbers = [float(v) for v in values if v is not None]
    return all(b > a for a, b in itertools.pairwise(numbers))


def _finite(values: Sequence[Any]) -> list[float] | None:
    """The values as floats, or None if any is missing or infinite (never settled)."""
    if any(v is None or v == math.inf for v in values):
        return None
    return [float(v) for v in values]


#: The chattering metric: torque total variation after 0.1 s, per joint [N·m/s].
TORQUE_VARIATION = "torque_total_variation_after_0.1s_Nm_per_s"


#: The metric the overshoot claims compare [% of F_d].
OVERSHOOT = "force_overshoot_percent"


def _overshoot(result: CaseResult) -> tuple[float | None, bool]:
    """A case's force overshoot [%] and whether it is only a lower bound.

    It is a lower bound when the force peak is the run's last sample: the force was still
    rising when the run ended (a short horizon, or a slow loop such as λ = 0.1).
    """
    value = metric(result, OVERSHOOT)
    return (None if value is None else float(value)), bool(metric(result, "force_peak_at_end"))


def _exact_overshoot(result: CaseResult) -> float | None:
    """The overshoot [%], None if it is missing or only a lower bound."""
    value, lower_bound = _overshoot(result)
    return None if lower_bound else value


def exceeds(a: float | None, a_lower: bool, b: float | None, b_lower: bool) -> bool | None:
    """Whether the true a exceeds the true b, each observed exactly or as a lower bound.

    None when a value is missing or a lower bound leaves the comparison open.
    """
    if a is None or b is None:
        return None
    if a > b:
        return None if b_lower else True
    return None if a_lower else False


def _conjunction(items: Iterable[bool | None]) -> bool | None:
    """False if any item is False, else None if any is undecided, else True."""
    items = list(items)
    if False in items:
        return False
    return None if None in items else True


def overshoots_increase(values: Sequence[tuple[float | None, bool]]) -> bool | None:
    """Whether (overshoot, lower bound) pairs strictly increase along the sequence."""
    return _conjunction(exceeds(*b, *a) for a, b in itertools.pairwise(values))


def _fmt_bound(value: float | None, lower_bound: bool) -> str:
    return ("≥" if lower_bound and value is not None else "") + _fmt(value)


def _bounded_listing(xs: Iterable[Any], values: Iterable[tuple[float | None, bool]]) -> str:
    """``x→≥y %`` pairs; ``≥`` marks an overshoot still rising when its run ended."""
    return ", ".join(
        f"{_fmt(x)}→{_fmt_bound(*value)}{'' if value[0] is None else ' %'}"
        for x, value in zip(xs, values, strict=True)
    )


def _fmt(value: Any, digits: int = 3) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, float):
        return "never" if value == math.inf else f"{value:.{digits}g}"
    return str(value)


def _listing(pairs: Iterable[tuple[Any, Any]], unit: str = "") -> str:
    return ", ".join(
        f"{_fmt(x)}→{_fmt(y)}{'' if y is None or y == math.inf else unit}" for x, y in pairs
    )


def settling_times_shorten(times: Sequence[float | None]) -> bool | None:
    """Whether settling times decrease along the sequence.

    Runs that never settle (∞) must come first (tied), then strictly decreasing finite
    times; None if a run failed or fewer than two settle.
    """
    if any(t is None for t in times):
        return None
    finite = [float(t) for t in times if t is not None and t != math.inf]
    if len(finite) < 2:
        return None
    never = len(times) - len(finite)
    ordered = all(t == math.inf for t in times[:never])
    return ordered and all(b < a for a, b in itertools.pairwise(finite))


def _x2_error(result: CaseResult) -> float | None:
    value = metric(result, f"position_max_abs_error_after_3s_m.{X2}")
    return None if value is None else float(value)


def _x2_settling(result: CaseResult) -> float | None:
    return _settling(result, f"position_settling_time_s.{X2}")


#: A claim's test under one reading: (reproduction, reading, its cases) -> (holds, numbers).
ReadingTest = Callable[[Reproduction, dict[str, Any], list[CaseResult]], tuple[bool | None, str]]


def per_reading(key: str, test: ReadingTest) -> Callable[[Reproduction], list[Evidence]]:
    """A claim's evaluation: ``test`` on the cases of each ERRATA reading of experiment ``key``."""

    def evaluate(rep: Reproduction) -> list[Evidence]:
        return [
            Evidence(reading_label(reading), *test(rep, reading, rep.cases(key, **_where(reading))))
            for reading in readings(rep, key)
        ]

    return evaluate
