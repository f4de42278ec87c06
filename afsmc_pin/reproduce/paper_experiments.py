"""The experiments of the paper's section 4: one sweep file each in ``configs/paper/``.

Each :class:`PaperExperiment` names its sweep file, what the paper shows, the key whose
values are the curves of its figure and the ERRATA interpretation choices it runs both ways.
:class:`RunMode` says how a reproduction runs them: ``FULL`` as the files say, ``QUICK``
with a coarser plant step and control period and a shorter horizon (the CI check).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from afsmc_pin.exceptions import ConfigError
from afsmc_pin.experiments.safe_yaml import read_yaml
from afsmc_pin.experiments.studies.sweep import Sweep
from afsmc_pin.shipped import SHIPPED_CONFIGS

#: Where the paper's experiment and sweep files are.
PAPER_CONFIG_DIR = SHIPPED_CONFIGS / "paper"

#: ERRATA: how Ḟ is obtained (``sensing.force_rate``) and how x is obtained
#: (``sensing.position``); both readings are run where they change a result.
FORCE_RATE = "sensing.force_rate"
POSITION = "sensing.position"
STIFFNESS = "estimates.stiffness_scale"
LINK_LENGTH = "estimates.robot.link_length_scale"
LAMBDA = "controller.lambda"
K_P0 = "controller.K_P0"
K_I0 = "controller.K_I0"
CONTROLLER = "controller.type"


@dataclass(frozen=True)
class PaperExperiment:
    """One figure (or table) of section 4.

    Attributes
    ----------
    key : short name (``fig06``), also the results sub-directory.
    title : the figure's caption, shortened.
    sweep_file : the sweep file in ``configs/paper/``.
    paper_says : what the paper states about it (section 4's text).
    curves : dotted keys whose values tell the figure's curves apart.
    interpretations : ERRATA choices run both ways (dotted keys).
    quick_duration : horizon of a quick run [s] if shorter than the mode's cap (Table 3's
        peaks are over by 1 s).
    """

    key: str
    title: str
    sweep_file: str
    paper_says: str
    curves: tuple[str, ...]
    interpretations: tuple[str, ...] = ()
    quick_duration: float | None = None


PAPER_EXPERIMENTS: tuple[PaperExperiment, ...] = (
    PaperExperiment(
        "fig04_05",
        "Figs. 4-5: AFSMC with the exact model (x1, x2, force; joints, torques)",
        "fig04_05_nominal.yaml",
        "x2 tracks its reference in a few seconds; the x1 and force responses are desirable "
        "in transient and steady state; the joints converge with bounded, chattering-free "
        "torques.",
        (),
        (FORCE_RATE,),
    ),
    PaperExperiment(
        "fig06",
        "Fig. 6: imprecise stiffness estimate k̂",
        "fig06_stiffness.yaml",
        "Increasing k̂ increases the force overshoot and settling time; k̂ has an "
        "insignificant effect on x2 tracking.",
        (STIFFNESS,),
        (FORCE_RATE,),
    ),
    PaperExperiment(
        "fig07",
        "Fig. 7: imprecise link lengths L̂",
        "fig07_link_length.yaml",
        "As L̂ increases the overshoot increases slightly; settling times differ little; x2 "
        "converges to its reference in a few seconds.",
        (LINK_LENGTH,),
        (POSITION,),
    ),
    PaperExperiment(
        "fig08",
        "Fig. 8: imprecise k̂ and L̂ at once",
        "fig08_stiffness_and_length.yaml",
        "Overshoot and settling time increase more than with k̂ or L̂ alone; x2 is still "
        "little affected. Overall k̂ matters more than L̂, and the force more than the position.",
        (STIFFNESS, LINK_LENGTH),
        (FORCE_RATE, POSITION),
    ),
    PaperExperiment(
        "fig09",
        "Fig. 9: the sliding-surface slope λ",
        "fig09_lambda.yaml",
        "Increasing λ from 0.1 to 2 increases the overshoot and decreases the settling time; "
        "the trend goes on above 2 until the loop becomes unstable at λ about 4.",
        (LAMBDA,),
    ),
    PaperExperiment(
        "table3",
        "Table 3: initial PI gains K_P0, K_I0",
        "table3_gains.yaml",
        "Increasing K_I0 lowers the peak force more than increasing K_P0 does, and raises "
        "the required torques much less.",
        (K_P0, K_I0),
        (FORCE_RATE,),
        quick_duration=1.5,
    ),
    PaperExperiment(
        "fig10",
        "Fig. 10: AFSMC vs SMC1 vs SMC2 under uncertainty",
        "fig10_comparison.yaml",
        "The transients are almost identical for all controllers; AFSMC is superior in the "
        "steady state (smallest steady-state force error).",
        (CONTROLLER,),
    ),
)


def paper_experiment(key: str) -> PaperExperiment:
    """The experiment named ``key``; an unknown key lists the known ones."""
    for experiment in PAPER_EXPERIMENTS:
        if experiment.key == key:
            return experiment
    known = ", ".join(experiment.key for experiment in PAPER_EXPERIMENTS)
    raise ConfigError("experiment", f"'{key}' is not a paper experiment (known: {known})")


class RunMode(NamedTuple):
    """How the reproduction runs the sweeps.

    Attributes
    ----------
    name : ``full`` or ``quick``.
    step : plant integration step [s], or None to keep each file's.
    period : control period of every controller [s], or None to keep each file's.
    max_duration : horizon cap [s], or None to keep each file's.
    """

    name: str
    step: float | None
    period: float | None
    max_duration: float | None

    def apply(self, sweep: Sweep, max_duration: float | None = None) -> Sweep:
        """The sweep with this mode's step, period and horizon cap.

        ``max_duration`` [s] lowers the cap for this sweep (used only when the mode has one).
        """
        overrides: dict[str, float] = {}
        if self.step is not None:
            overrides["simulation.step"] = self.step
        if self.period is not None:
            overrides["controller.period"] = self.period
        cap = self.max_duration
        if cap is not None and max_duration is not None:
            cap = min(cap, max_duration)
        if cap is not None:
            durations = [sweep.case_config(case).simulation.duration for case in sweep.expand()]
            if max(durations) > cap:
                capped = sweep.with_overrides(overrides)
                cases = [
                    {**case.overrides, "simulation.duration": min(d, cap)}
                    for case, d in zip(sweep.expand(), durations, strict=True)
                ]
                return Sweep(
                    capped.base_config_path, {}, cases, capped.overrides, sweep.name,
                    sweep.description,
                )  # fmt: skip
        return sweep.with_overrides(overrides) if overrides else sweep


#: The controllers of Fig. 10, in the paper's order (the comparison file may hold more).
FIG10_CONTROLLERS = ("afsmc", "smc1", "smc2")

#: The files as written: plant step and control period 0.2 ms, horizons of 3-10 s.
FULL = RunMode("full", None, None, None)
#: The CI check: 1 ms step and period (force metrics are converged at 1 ms, ERRATA; the
#: 0.2 ms torque kick is not resolved), horizons cut to 3 s (peaks, not settling times).
QUICK = RunMode("quick", 1e-3, 1e-3, 3.0)


def load_sweep(experiment: PaperExperiment, mode: RunMode, config_dir: Path) -> Sweep:
    """The experiment's sweep in ``config_dir``, run as ``mode`` says.

    A file with a ``base`` key is a sweep file. A plain experiment file with a
    ``controllers`` mapping (Fig. 10's comparison) becomes one case per controller of the
    paper's figure (:data:`FIG10_CONTROLLERS`) that the file defines.
    """
    path = Path(config_dir) / experiment.sweep_file
    data = read_yaml(path)
    if "base" in data:
        sweep = Sweep.from_yaml(path)
    else:
        defined = list(data.get("controllers") or {})
        labels = [label for label in FIG10_CONTROLLERS if label in defined]
        if not labels:
            raise ConfigError(
                f"{path.name}",
                f"needs 'base' (a sweep file) or 'controllers' with some of "
                f"{', '.join(FIG10_CONTROLLERS)} (found: {', '.join(defined) or 'none'})",
            )
        sweep = Sweep(
            path,
            grid={CONTROLLER: labels},
            name=experiment.key,
            description=str(data.get("description", "")),
        )
    return mode.apply(sweep, experiment.quick_duration)
