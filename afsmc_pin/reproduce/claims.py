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
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NamedTuple, TextIO

from afsmc_pin.output_files import atomic_write
from afsmc_pin.reproduce.claim_evidence import (
    CHATTER_FREE_TV,
    CONVERGED_SPEED,
    FEW_SECONDS,
    FIXED_K_I0,
    FIXED_K_P0,
    MUCH_LOWER,
    PAPER_UNSTABLE_LAMBDA,
    SAME_RISE_RATIO,
    SETTLING_SPREAD,
    SLIGHT_OVERSHOOT_PP,
    TABLE3_TOLERANCE,
    X2_SMALL_ERROR,
    Evidence,
    per_reading,
)
from afsmc_pin.reproduce.claim_tests import (
    _fig04_force,
    _fig04_tracking,
    _fig05_joints,
    _fig07_overshoot,
    _fig07_settling,
    _fig07_x2,
    _fig08_more,
    _fig09_trend,
    _fig09_unstable,
    _fig10_chattering,
    _fig10_steady,
    _fig10_transient,
    _force_more_than_position,
    _k_worse_than_L,
    _table3_fixed,
    _table3_force_steps,
    _table3_values,
    _torques_rise_less,
    _trend,
    _x2_little_affected,
)
from afsmc_pin.reproduce.paper_experiments import (
    LINK_LENGTH,
    STIFFNESS,
)
from afsmc_pin.reproduce.results import Reproduction

REPRODUCED = "reproduced"


NOT_REPRODUCED = "not reproduced"


DEPENDS = "depends on interpretation"


NOT_EVALUATED = "not evaluated"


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
