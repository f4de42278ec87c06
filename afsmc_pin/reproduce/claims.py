"""The claims of the paper's section 4, each tested against our runs with a verdict.

A :class:`Claim` is one statement of the paper and a test of it, written out in
``test`` (the paper's words are qualitative: "slightly", "a few seconds"; the test says what
we took them to mean). Where an ERRATA interpretation choice was run both ways the claim is
tested under each reading; the verdict is *reproduced* if it holds under every reading,
*not reproduced* if under none, *depends on interpretation* if it holds under some and fails
under others, and *not evaluated* when the runs cannot decide (a quick run's horizon is too
short for settling times; a reading left undecided leaves "every" and "none" open). A force
still rising when its run ends has an overshoot that is only a lower bound (shown ``≥``);
a comparison it leaves open is undecided, not counted either way.
"""

from __future__ import annotations

import csv
import itertools
import math
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, NamedTuple, TextIO

from afsmc_pin.experiments.sweep import CaseResult
from afsmc_pin.output_files import atomic_write
from afsmc_pin.reproduce.paper_experiments import (
    CONTROLLER,
    FORCE_RATE,
    K_I0,
    K_P0,
    LAMBDA,
    LINK_LENGTH,
    POSITION,
    STIFFNESS,
    paper_experiment,
)
from afsmc_pin.reproduce.results import Reproduction, metric

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
DEPENDS = "depends on interpretation"
NOT_EVALUATED = "not evaluated"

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


class Claim(NamedTuple):
    """One statement of section 4.

    Attributes
    ----------
    key : short id (``fig06_overshoot``).
    experiment : the paper experiment it is about.
    statement : the paper's statement.
    test : how we test it.
    evaluate : the test, on a reproduction.
    needs_full_horizon : settling-time style claims that a quick run cannot decide.
    """

    key: str
    experiment: str
    statement: str
    test: str
    evaluate: Callable[[Reproduction], list[Evidence]]
    needs_full_horizon: bool = False


class ClaimResult(NamedTuple):
    """A claim, its evidence under each reading, and the verdict."""

    claim: Claim
    evidence: tuple[Evidence, ...]

    @property
    def verdict(self) -> str:
        """One of ``REPRODUCED``, ``NOT_REPRODUCED``, ``DEPENDS``, ``NOT_EVALUATED``."""
        decided = [item.holds for item in self.evidence if item.holds is not None]
        if any(decided) and not all(decided):
            return DEPENDS
        if not decided or len(decided) < len(self.evidence):
            return NOT_EVALUATED
        return REPRODUCED if all(decided) else NOT_REPRODUCED

    @property
    def numbers(self) -> str:
        """The evidence as one line: ``reading: numbers (holds)``; readings joined by ``"; "``."""
        parts = []
        for item in self.evidence:
            mark = {True: "holds", False: "fails", None: "undecided"}[item.holds]
            prefix = f"{item.reading}: " if item.reading else ""
            parts.append(f"{prefix}{item.numbers} ({mark})")
        return "; ".join(parts)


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


# ---------------------------------------------------------------------- Figs. 4-5
def _fig04_tracking(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    (result,) = cases
    settle, error = _x2_settling(result), _x2_error(result)
    numbers = f"x2 within ±5 mm of x2_d from t = {_fmt(settle)} s"
    if error is not None:
        numbers += f", max |x2 − x2_d| after 3 s {error * 1e3:.3g} mm"
    return (None if settle is None else settle <= FEW_SECONDS), numbers


def _fig04_force(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    (result,) = cases
    settle = _settling(result)
    steady = metric(result, "force_steady_mean_abs_error_N")
    holds = None
    if settle is not None and steady is not None:
        holds = bool(settle < math.inf and steady <= 0.01 * F_D)
    numbers = (
        f"overshoot {_fmt(metric(result, 'force_overshoot_percent'))} %, settles (±2 %) at "
        f"{_fmt(settle)} s, steady |F − F_d| {_fmt(steady)} N"
    )
    return holds, numbers


def _fig05_joints(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    (result,) = cases
    speed = metric(result, "joint_speed_final_max_rad_s")
    tv = [v for v in metric(result, TORQUE_VARIATION) or [] if v is not None]
    peak = metric(result, "torque_max_abs_after_kick_Nm") or []
    holds = None
    if speed is not None and tv:
        holds = bool(speed < CONVERGED_SPEED and max(tv) < CHATTER_FREE_TV)
    numbers = (
        f"final max |q̇| {_fmt(speed)} rad/s, torque variation after 0.1 s "
        f"{', '.join(_fmt(v) for v in tv)} N·m/s, max |τ| after 0.1 s "
        f"{', '.join(_fmt(v) for v in peak)} N·m"
    )
    return holds, numbers


# ---------------------------------------------------------------------- Figs. 6-8
def _trend(curve: str, settling: bool = False) -> ReadingTest:
    """The force overshoot (or the settling time) strictly increases along ``curve``."""

    def test(rep: Reproduction, reading: dict, cases: list[CaseResult]):
        cases = [r for r in cases if curve in r.case.overrides]
        xs = [r.case.overrides[curve] for r in cases]
        if settling:
            ys = [_settling(r) for r in cases]
            return _strictly_increasing(ys), _listing(zip(xs, ys, strict=True), " s")
        overshoots = [_overshoot(r) for r in cases]
        return overshoots_increase(overshoots), _bounded_listing(xs, overshoots)

    return test


def _x2_little_affected(curve_name: str) -> ReadingTest:
    """Max |x2 − x2_d| after 3 s within ``X2_SMALL_ERROR`` in every case."""

    def test(rep: Reproduction, reading: dict, cases: list[CaseResult]):
        errors = [_x2_error(r) for r in cases]
        values = _finite(errors)
        numbers = "max |x2 − x2_d| after 3 s: " + ", ".join(
            f"{curve_label_of(r, curve_name)} → {_fmt(None if e is None else e * 1e3)} mm"
            for r, e in zip(cases, errors, strict=True)
        )
        return (None if values is None else max(values) <= X2_SMALL_ERROR), numbers

    return test


def curve_label_of(result: CaseResult, name: str) -> str:
    """``k̂ = 1.5k``-style label of a case for the curve keys in ``name`` (comma-separated)."""
    parts = []
    for key, pattern in ((STIFFNESS, "{:g}k"), (LINK_LENGTH, "{:g}L")):
        if key in name and key in result.case.overrides:
            parts.append(pattern.format(result.case.overrides[key]))
    return "(" + ", ".join(parts) + ")" if parts else "exact"


def _fig07_overshoot(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    holds, numbers = _trend(LINK_LENGTH)(rep, reading, cases)
    if holds:
        (first, _), (last, last_lower) = _overshoot(cases[0]), _overshoot(cases[-1])
        slight = last is not None and first is not None and last - first <= SLIGHT_OVERSHOOT_PP
        holds = None if slight and last_lower else slight
    return holds, numbers


def _fig07_settling(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    times = [_settling(r) for r in cases]
    scales = [r.case.overrides[LINK_LENGTH] for r in cases]
    values = _finite(times)
    holds = None
    if values is not None:
        holds = max(values) - min(values) <= SETTLING_SPREAD * values[0]
    return holds, _listing(zip(scales, times, strict=True), " s")


def _fig07_x2(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    times = [_x2_settling(r) for r in cases]
    holds = None
    if all(t is not None for t in times):
        holds = all(t is not None and t <= FEW_SECONDS for t in times)
    parts = []
    for result, time in zip(cases, times, strict=True):
        error = _x2_error(result)
        part = f"L̂ = {_fmt(result.case.overrides[LINK_LENGTH])}L → x2 settles {_fmt(time)} s"
        parts.append(part + ("" if error is None else f" (error after 3 s {error * 1e3:.3g} mm)"))
    numbers = ", ".join(parts)
    return holds, numbers


def _separate(rep: Reproduction, reading: dict[str, Any], k: float, L: float):
    """Fig. 6's case with k̂ = k and Fig. 7's with L̂ = L under the same readings."""
    fig06 = rep.case(
        "fig06", **_where({FORCE_RATE: reading.get(FORCE_RATE, "model")}, **{STIFFNESS: k})
    )
    fig07 = rep.case(
        "fig07", **_where({POSITION: reading.get(POSITION, "estimated_fk")}, **{LINK_LENGTH: L})
    )
    return fig06, fig07


def _fig08_more(settling: bool) -> ReadingTest:
    """Each (k̂, L̂) case exceeds both matching separate cases (overshoot or settling)."""

    def test(rep: Reproduction, reading: dict, cases: list[CaseResult]):
        holds_all: list[bool | None] = []
        parts = []
        for both in cases:
            k, L = both.case.overrides[STIFFNESS], both.case.overrides[LINK_LENGTH]
            trio = (both, *_separate(rep, reading, k, L))
            if settling:
                values = [_settling(r) for r in trio]
                known = _finite(values)
                holds_all.append(None if known is None else known[0] > max(known[1:]))
                shown = [_fmt(value) for value in values]
            else:
                bounds = [_overshoot(r) for r in trio]
                holds_all.append(_conjunction(exceeds(*bounds[0], *other) for other in bounds[1:]))
                shown = [_fmt_bound(*bound) for bound in bounds]
            unit = "s" if settling else "%"
            parts.append(
                f"({_fmt(k)}k, {_fmt(L)}L) {shown[0]} {unit} vs k̂ alone {shown[1]}, "
                f"L̂ alone {shown[2]}"
            )
        holds = _conjunction(holds_all)
        return holds, "; ".join(parts)

    return test


def _k_worse_than_L(rep: Reproduction) -> list[Evidence]:
    evidence = []
    k_max = max(rep.values("fig06", STIFFNESS))
    L_max = max(rep.values("fig07", LINK_LENGTH))
    for fr, pos in itertools.product(
        rep.values("fig06", FORCE_RATE) or ["model"], rep.values("fig07", POSITION) or [None]
    ):
        reading = {FORCE_RATE: fr, POSITION: pos}
        nominal_k, nominal_L = _separate(rep, reading, 1.0, 1.0)
        wrong_k, wrong_L = _separate(rep, reading, k_max, L_max)
        changes: list[tuple[str, float | None, float | None]] = []
        for name, get in (
            ("overshoot", _exact_overshoot),
            ("settling", _settling),
        ):
            values = _finite([get(r) for r in (nominal_k, wrong_k, nominal_L, wrong_L)])
            if values is None:
                changes.append((name, None, None))
            else:
                a, b, c, d = values
                changes.append((name, abs(b - a), abs(d - c)))
        decided = [dk > dl for _, dk, dl in changes if dk is not None and dl is not None]
        holds = None if len(decided) < len(changes) else all(decided)
        numbers = "; ".join(
            f"|Δ{name}| k̂ = {_fmt(k_max)}k: {_fmt(dk)}, L̂ = {_fmt(L_max)}L: {_fmt(dl)}"
            for name, dk, dl in changes
        )
        evidence.append(Evidence(reading_label(reading), holds, numbers))
    return evidence


def _force_more_than_position(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    nominal = _separate(rep, reading, 1.0, 1.0)[0]
    overshoots = _finite([_exact_overshoot(r) for r in (nominal, *cases)])
    x2_errors = _finite([_x2_error(r) for r in (nominal, *cases)])
    if overshoots is None or x2_errors is None:
        return None, "overshoot (force still rising at the end) or x2 error not available"
    force_change = max(abs(v - overshoots[0]) for v in overshoots[1:])  # % of F_d
    position_change = max(abs(v - x2_errors[0]) for v in x2_errors[1:]) / X2_STROKE * 100.0
    numbers = (
        f"worst Δovershoot {force_change:.3g} % of F_d vs worst Δ(x2 error after 3 s) "
        f"{position_change:.3g} % of the stroke"
    )
    return force_change > position_change, numbers


# ---------------------------------------------------------------------- Fig. 9
#: Fig. 9's plotted λ values.
FIG9_LAMBDAS = (0.1, 0.5, 1.0, 2.0)


def _fig09_trend(settling: bool):
    def evaluate(rep: Reproduction) -> list[Evidence]:
        cases = [rep.case("fig09", **{"controller__lambda": lam}) for lam in FIG9_LAMBDAS]
        if settling:
            times = [_settling(r) for r in cases]
            numbers = _listing(zip(FIG9_LAMBDAS, times, strict=True), " s")
            return [Evidence("", settling_times_shorten(times), numbers)]
        overshoots = [_overshoot(r) for r in cases]
        numbers = _bounded_listing(FIG9_LAMBDAS, overshoots)
        return [Evidence("", overshoots_increase(overshoots), numbers)]

    return evaluate


def unstable(result: CaseResult) -> bool:
    """A Fig. 9 run is unstable when it diverged (a guard fired) or lost contact."""
    return result.status in ("diverged", "contact_lost")


def instability_lambda(rep: Reproduction) -> tuple[float | None, float]:
    """The smallest λ whose run is unstable (None if none is) and the largest λ tried."""
    lambdas = sorted(rep.values("fig09", LAMBDA))
    first = next(
        (lam for lam in lambdas if unstable(rep.case("fig09", controller__lambda=lam))), None
    )
    return first, lambdas[-1]


def _fig09_unstable(rep: Reproduction) -> list[Evidence]:
    first, largest = instability_lambda(rep)
    low, high = PAPER_UNSTABLE_LAMBDA
    if first is None:
        numbers = f"stable for every λ tried, up to λ = {_fmt(largest)}"
        holds = False
    else:
        numbers = f"first unstable λ = {_fmt(first)} (largest tried {_fmt(largest)})"
        holds = low <= first <= high
    runs = [r for r in rep.tables["fig09"].results if LAMBDA in r.case.overrides]
    numbers += "; overshoot " + _bounded_listing(
        [r.case.overrides[LAMBDA] for r in runs], [_overshoot(r) for r in runs]
    )
    return [Evidence("", holds, numbers)]


# ---------------------------------------------------------------------- Table 3
def _gain_case(rep: Reproduction, reading: dict[str, Any], K_P: float, K_I: float) -> CaseResult:
    return rep.case("table3", **_where(reading, **{K_P0: K_P, K_I0: K_I}))


def _table3_fixed(fixed: Sequence[tuple[float, Sequence[float]]], vary_integral: bool):
    """Max F strictly decreases along K_I0 (``vary_integral``) or K_P0, the other held."""

    def test(rep: Reproduction, reading: dict, cases: list[CaseResult]):
        holds, parts = True, []
        for held, varied in fixed:
            pairs = [(held, v) if vary_integral else (v, held) for v in varied]
            peaks = [metric(_gain_case(rep, reading, *pair), "force_max_N") for pair in pairs]
            holds = holds and _strictly_increasing([-float(p) for p in peaks]) is True
            name = "K_P0" if vary_integral else "K_I0"
            listing = _listing(zip(varied, peaks, strict=True), " N")
            parts.append(f"{name} = {held:g}: {listing}")
        return holds, "; ".join(parts)

    return test


def _step_changes(rep: Reproduction, reading: dict, name: str) -> list[tuple[float, float]]:
    """(Δ of the K_I0 step, Δ of the K_P0 step) of metric ``name`` from each GAIN_STEPS base."""
    changes = []
    for base, integral_up, proportional_up in GAIN_STEPS:
        values = [
            float(metric(_gain_case(rep, reading, *pair), name))
            for pair in (base, integral_up, proportional_up)
        ]
        changes.append((values[1] - values[0], values[2] - values[0]))
    return changes


def _table3_force_steps(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    changes = _step_changes(rep, reading, "force_max_N")
    numbers = "; ".join(
        f"from {base}: ΔK_I0 → {di:+.3g} N, ΔK_P0 → {dp:+.3g} N"
        for (base, _, _), (di, dp) in zip(GAIN_STEPS, changes, strict=True)
    )
    return all(di < dp for di, dp in changes), numbers


def _torques_rise_less(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    holds, parts = True, []
    for joint in (1, 2):
        changes = _step_changes(rep, reading, f"torque_max_abs_Nm[{joint}]")
        d_integral = sum(di for di, _ in changes)
        d_proportional = sum(dp for _, dp in changes)
        holds = holds and d_integral < MUCH_LOWER * d_proportional
        parts.append(
            f"τ{joint}: K_I0 steps {d_integral:+.3g} N·m, K_P0 steps {d_proportional:+.3g} N·m"
        )
    return holds, "; ".join(parts)


def _table3_values(rep: Reproduction, reading: dict, cases: list[CaseResult]):
    from afsmc_pin.reproduce.table3 import TABLE3_COLUMNS, table3

    errors = table3(rep, reading.get(FORCE_RATE, "model")).mean_relative_error()
    numbers = "mean relative error " + ", ".join(
        f"{column} {error * 100:.1f} %"
        for (column, _, _), error in zip(TABLE3_COLUMNS, errors, strict=True)
    )
    return all(error <= TABLE3_TOLERANCE for error in errors), numbers


# ---------------------------------------------------------------------- Fig. 10
def _fig10_cases(rep: Reproduction) -> list[CaseResult]:
    return [r for r in rep.tables["fig10"].results if CONTROLLER in r.case.overrides]


def _fig10_transient(rep: Reproduction) -> list[Evidence]:
    cases = _fig10_cases(rep)
    rises = [metric(r, "force_rise_time_s") for r in cases]
    labels = [r.case.overrides[CONTROLLER] for r in cases]
    numbers = "time to 90 % of F_d: " + _listing(zip(labels, rises, strict=True), " s")
    if any(r is None for r in rises):
        return [Evidence("", False, numbers)]
    values = [float(r) for r in rises if r is not None]
    return [Evidence("", max(values) <= SAME_RISE_RATIO * min(values), numbers)]


def _fig10_steady(rep: Reproduction) -> list[Evidence]:
    cases = _fig10_cases(rep)
    errors = {
        r.case.overrides[CONTROLLER]: metric(r, "force_steady_mean_abs_error_N") for r in cases
    }
    numbers = "steady mean |F − F_d|: " + _listing(errors.items(), " N")
    ours = errors.get("afsmc")
    others = [v for k, v in errors.items() if k != "afsmc"]
    if ours is None or not others or any(v is None for v in others):
        return [Evidence("", None, numbers)]
    return [Evidence("", all(float(ours) < float(v) for v in others), numbers)]


def _fig10_chattering(rep: Reproduction) -> list[Evidence]:
    cases = {r.case.overrides[CONTROLLER]: r for r in _fig10_cases(rep)}
    if "smc1" not in cases or "smc2" not in cases:
        return [Evidence("", None, "SMC1 or SMC2 not run")]
    tv = {
        label: max(
            [v for v in metric(cases[label], TORQUE_VARIATION) or [] if v is not None] or [math.nan]
        )
        for label in ("smc1", "smc2")
    }
    numbers = "max torque variation after 0.1 s: " + _listing(tv.items(), " N·m/s")
    return [Evidence("", tv["smc2"] < tv["smc1"], numbers)]


# ---------------------------------------------------------------------- the list
CLAIMS: tuple[Claim, ...] = (
    Claim("fig04_x2_tracking", "fig04_05",
          "x2 tracks its reference in a few seconds (Fig. 4b)",
          f"|x2 − x2_d| stays within 1 % of the 0.5 m stroke from t ≤ {FEW_SECONDS:g} s",
          per_reading("fig04_05", _fig04_tracking)),
    Claim("fig04_force", "fig04_05",
          "The force response is desirable in transient and steady state (Figs. 4a, 4c)",
          "the force settles into ±2 % of F_d and the steady mean |F − F_d| ≤ 1 % of F_d",
          per_reading("fig04_05", _fig04_force), needs_full_horizon=True),
    Claim("fig05_joints", "fig04_05",
          "The joints converge with bounded, chattering-free torques (Fig. 5)",
          f"final max |q̇| < {CONVERGED_SPEED:g} rad/s and torque variation after 0.1 s < "
          f"{CHATTER_FREE_TV:g} N·m/s per joint",
          per_reading("fig04_05", _fig05_joints), needs_full_horizon=True),
    Claim("fig06_overshoot", "fig06",
          "Increasing k̂ increases the force overshoot (Figs. 6a, 6c)",
          "overshoot strictly increasing over k̂ = 0.5k, k, 1.5k, 2k",
          per_reading("fig06", _trend(STIFFNESS))),
    Claim("fig06_settling", "fig06",
          "Increasing k̂ increases the force settling time (Figs. 6a, 6c)",
          "settling time (±2 %) strictly increasing over k̂",
          per_reading("fig06", _trend(STIFFNESS, settling=True)),
          needs_full_horizon=True),
    Claim("fig06_x2", "fig06",
          "k̂ has an insignificant effect on x2 tracking (Fig. 6b)",
          f"max |x2 − x2_d| after 3 s ≤ {X2_SMALL_ERROR * 1e3:g} mm for every k̂",
          per_reading("fig06", _x2_little_affected(STIFFNESS)), needs_full_horizon=True),
    Claim("fig07_overshoot", "fig07",
          "As L̂ increases the overshoot increases slightly (Figs. 7a, 7c)",
          f"overshoot strictly increasing over L̂ = L, 1.1L, 1.2L, by ≤ {SLIGHT_OVERSHOOT_PP:g} "
          "points of F_d",
          per_reading("fig07", _fig07_overshoot)),
    Claim("fig07_settling", "fig07",
          "Settling times differ little with L̂ (Figs. 7a, 7c)",
          f"settling-time spread ≤ {SETTLING_SPREAD * 100:g} % of the exact-L one",
          per_reading("fig07", _fig07_settling), needs_full_horizon=True),
    Claim("fig07_x2", "fig07",
          "x2 converges to its reference in a few seconds whatever L̂ (Fig. 7b)",
          f"true x2 within 1 % of the stroke of x2_d from t ≤ {FEW_SECONDS:g} s for every L̂",
          per_reading("fig07", _fig07_x2), needs_full_horizon=True),
    Claim("fig08_overshoot", "fig08",
          "With k̂ and L̂ both wrong the overshoot increases more than with either alone",
          "overshoot of (1.5k, 1.1L) and (2k, 1.2L) above both matching separate cases",
          per_reading("fig08", _fig08_more(settling=False))),
    Claim("fig08_settling", "fig08",
          "With k̂ and L̂ both wrong the settling time increases more than with either alone",
          "settling time of each pair above both matching separate cases",
          per_reading("fig08", _fig08_more(settling=True)), needs_full_horizon=True),
    Claim("fig08_x2", "fig08",
          "x2 is still little affected with k̂ and L̂ both wrong (Fig. 8b)",
          f"max |x2 − x2_d| after 3 s ≤ {X2_SMALL_ERROR * 1e3:g} mm in every case",
          per_reading("fig08", _x2_little_affected(STIFFNESS + LINK_LENGTH)),
          needs_full_horizon=True),
    Claim("k_worse_than_L", "fig08",
          "An inaccurate k̂ is more adverse than inaccurate link lengths",
          "|Δovershoot| and |Δsettling| from the exact model larger at k̂ = 2k than at L̂ = 1.2L",
          _k_worse_than_L, needs_full_horizon=True),
    Claim("force_more_than_position", "fig08",
          "The force response is more influenced by uncertainties than the position response",
          "worst overshoot change (% of F_d) above the worst x2-error change (% of stroke)",
          per_reading("fig08", _force_more_than_position), needs_full_horizon=True),
    Claim("table3_values", "table3",
          "Table 3's peaks of x1, F, τ1, τ2",
          f"mean relative error of every column ≤ {TABLE3_TOLERANCE * 100:g} %",
          per_reading("table3", _table3_values)),
    Claim("table3_force_vs_KI", "table3",
          "Increasing K_I0 decreases the peak force (Table 3)",
          "max F strictly decreasing in K_I0 at K_P0 = 100, 150, 300",
          per_reading("table3", _table3_fixed(FIXED_K_P0, vary_integral=True))),
    Claim("table3_KI_beats_KP", "table3",
          "Increasing K_I0 decreases the peak force more than increasing K_P0 (Table 3)",
          "from (100,100), (150,150), (300,300): ΔmaxF of the K_I0 step below that of the "
          "K_P0 step",
          per_reading("table3", _table3_force_steps)),
    Claim("table3_force_vs_KP", "table3",
          "Increasing K_P0 also decreases the peak force, a little (Table 3's numbers)",
          "max F strictly decreasing in K_P0 at K_I0 = 100, 150, 300",
          per_reading("table3", _table3_fixed(FIXED_K_I0, vary_integral=False))),
    Claim("table3_torques", "table3",
          "Increasing K_I0 raises the required torques much less than K_P0 (Table 3)",
          f"Δmax|τj| summed over the three K_I0 steps < {MUCH_LOWER:g} × that over the three "
          "K_P0 steps, j = 1, 2",
          per_reading("table3", _torques_rise_less)),
    Claim("fig09_overshoot", "fig09",
          "Increasing λ from 0.1 to 2 increases the overshoot (Fig. 9)",
          "overshoot strictly increasing over λ = 0.1, 0.5, 1, 2",
          _fig09_trend(settling=False)),
    Claim("fig09_settling", "fig09",
          "Increasing λ from 0.1 to 2 decreases the settling time (Fig. 9)",
          "settling time decreasing over λ = 0.1, 0.5, 1, 2 (runs that never settle in the "
          "horizon rank first, tied)",
          _fig09_trend(settling=True), needs_full_horizon=True),
    Claim("fig09_unstable", "fig09",
          "The loop becomes unstable for λ about 4",
          f"the smallest unstable λ (diverged or lost contact) is in "
          f"[{PAPER_UNSTABLE_LAMBDA[0]:g}, {PAPER_UNSTABLE_LAMBDA[1]:g}]",
          _fig09_unstable),
    Claim("fig10_transient", "fig10",
          "The transients are almost identical for AFSMC, SMC1 and SMC2 (Fig. 10a)",
          f"times to reach 90 % of F_d within a ratio of {SAME_RISE_RATIO:g}",
          _fig10_transient),
    Claim("fig10_steady_state", "fig10",
          "AFSMC has the smallest steady-state force error under uncertainty (Fig. 10)",
          "AFSMC's mean |F − F_d| over the last 2 s below SMC1's and SMC2's",
          _fig10_steady, needs_full_horizon=True),
    Claim("fig10_smc2_chattering", "fig10",
          "SMC2's sigmoid reduces SMC1's chattering (section 4.3)",
          "SMC2's torque variation after 0.1 s below SMC1's",
          _fig10_chattering),
)  # fmt: skip


def evaluate_claims(reproduction: Reproduction) -> list[ClaimResult]:
    """Test every claim whose experiment was run (quick runs skip full-horizon claims)."""
    results = []
    quick = reproduction.mode.max_duration is not None
    for claim in CLAIMS:
        needed = ("fig06", "fig07", "fig08") if claim.experiment == "fig08" else (claim.experiment,)
        if not all(reproduction.has(key) for key in needed):
            continue
        if quick and claim.needs_full_horizon:
            evidence: tuple[Evidence, ...] = (
                Evidence("", None, "quick run: horizon too short to decide"),
            )
        else:
            evidence = tuple(claim.evaluate(reproduction))
        results.append(ClaimResult(claim, evidence))
    return results


def write_claims_csv(results: Sequence[ClaimResult], path: Path) -> Path:
    """Write ``claims.csv``: claim, experiment, statement, our test, our numbers, verdict."""

    def write(stream: TextIO) -> None:
        writer = csv.writer(stream)
        writer.writerow(["claim", "experiment", "statement", "test", "our numbers", "verdict"])
        for result in results:
            claim = result.claim
            writer.writerow(
                [claim.key, claim.experiment, claim.statement, claim.test, result.numbers,
                 result.verdict]
            )  # fmt: skip

    return atomic_write(Path(path), write)
