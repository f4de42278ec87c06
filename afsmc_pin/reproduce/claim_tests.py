"""The test of each claim of section 4, figure by figure (Figs. 4-10, Table 3).

Each test takes a reproduction (and, through
:func:`~afsmc_pin.reproduce.claim_evidence.per_reading`, one ERRATA reading and its runs)
and returns whether the claim holds, with our numbers; :data:`~afsmc_pin.reproduce.claims.CLAIMS`
pairs each with the paper's statement.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.reproduce.claim_evidence import (
    CHATTER_FREE_TV,
    CONVERGED_SPEED,
    F_D,
    FEW_SECONDS,
    GAIN_STEPS,
    MUCH_LOWER,
    PAPER_UNSTABLE_LAMBDA,
    SAME_RISE_RATIO,
    SETTLING_SPREAD,
    SLIGHT_OVERSHOOT_PP,
    TABLE3_TOLERANCE,
    TORQUE_VARIATION,
    X2_SMALL_ERROR,
    X2_STROKE,
    Evidence,
    ReadingTest,
    _bounded_listing,
    _conjunction,
    _exact_overshoot,
    _finite,
    _fmt,
    _fmt_bound,
    _listing,
    _overshoot,
    _settling,
    _strictly_increasing,
    _where,
    _x2_error,
    _x2_settling,
    exceeds,
    overshoots_increase,
    reading_label,
    settling_times_shorten,
)
from afsmc_pin.reproduce.paper_experiments import (
    CONTROLLER,
    FORCE_RATE,
    K_I0,
    K_P0,
    LAMBDA,
    LINK_LENGTH,
    POSITION,
    STIFFNESS,
)
from afsmc_pin.reproduce.results import Reproduction, metric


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
