"""``afsmc-pin reproduce``: the paper's experiments, claims, Table 3 and the report.

The quick reproduction (1 ms step, 3 s horizons) runs once for the module, as CI does;
the tests then check its files and assert the trend claims that reproduce.
"""

from __future__ import annotations

import csv
import math
import re
import shutil

import numpy as np
import pytest

from afsmc_pin.cli import main
from afsmc_pin.experiments.studies.sweep_case import CaseResult
from afsmc_pin.experiments.studies.sweep_table import SweepTable
from afsmc_pin.reproduce import (
    CLAIMS,
    FULL,
    PAPER_EXPERIMENTS,
    PAPER_TABLE3,
    QUICK,
    Reproduction,
    evaluate_claims,
    load_sweep,
    paper_experiment,
    table3,
)
from afsmc_pin.reproduce.claim_evidence import (
    Evidence,
    exceeds,
    overshoots_increase,
    settling_times_shorten,
)
from afsmc_pin.reproduce.claims import (
    DEPENDS,
    NOT_EVALUATED,
    NOT_REPRODUCED,
    REPRODUCED,
    ClaimResult,
)
from afsmc_pin.reproduce.paper_experiments import PAPER_CONFIG_DIR
from afsmc_pin.reproduce.paper_metrics import paper_metrics
from afsmc_pin.reproduce.results import metric

VERDICTS = {REPRODUCED, NOT_REPRODUCED, DEPENDS, NOT_EVALUATED}


# ---------------------------------------------------------------------- without running
@pytest.mark.parametrize("experiment", PAPER_EXPERIMENTS, ids=lambda e: e.key)
def test_every_paper_experiment_file_validates_in_both_modes(experiment):
    full = load_sweep(experiment, FULL, PAPER_CONFIG_DIR)
    quick = load_sweep(experiment, QUICK, PAPER_CONFIG_DIR)
    assert len(full.expand()) == len(quick.expand()) >= 2
    for case in quick.expand():
        config = quick.case_config(case)
        assert config.simulation.step == QUICK.step
        assert config.controller["period"] == QUICK.period
        assert config.simulation.duration <= QUICK.max_duration
    for key in experiment.interpretations:  # both ERRATA readings are run
        assert len({str(c.overrides[key]) for c in full.expand()}) == 2, key


def test_quick_mode_caps_each_case_horizon_and_keeps_shorter_ones():
    fig09 = paper_experiment("fig09")
    durations = [
        load_sweep(fig09, mode, PAPER_CONFIG_DIR).case_config(case).simulation.duration
        for mode in (FULL, QUICK)
        for case in load_sweep(fig09, mode, PAPER_CONFIG_DIR).expand()
    ]
    full, quick = durations[:11], durations[11:]
    assert full[:4] == [10.0] * 4 and full[4:] == [3.0] * 7
    assert quick == [3.0] * 11
    table = load_sweep(paper_experiment("table3"), QUICK, PAPER_CONFIG_DIR)
    assert {table.case_config(c).simulation.duration for c in table.expand()} == {1.5}


def paper_reproduction() -> Reproduction:
    """Table 3's cases, each with the paper's printed values as its metrics."""
    sweep = load_sweep(paper_experiment("table3"), FULL, PAPER_CONFIG_DIR)
    printed = {(kp, ki): values for kp, ki, values in PAPER_TABLE3}
    results = []
    for case in sweep.expand():
        x1, F, tau1, tau2 = printed[(case.overrides["controller.K_P0"],
                                     case.overrides["controller.K_I0"])]  # fmt: skip
        metrics = {
            "task_position_max_m": {"x": x1, "z": 0.5},
            "force_max_N": F,
            "torque_max_abs_Nm": [tau1, tau2],
            "simulated_time_s": 3.0,
        }
        results.append(CaseResult(case, "completed", "", metrics, None))
    return Reproduction(FULL, {"table3": SweepTable(sweep, tuple(results))}, 0.0)


def test_table3_claims_hold_on_the_papers_own_numbers():
    """Our tests of the Table 3 statements accept the paper's own table."""
    reproduction = paper_reproduction()
    verdicts = {r.claim.key: r.verdict for r in evaluate_claims(reproduction)}
    assert verdicts == {
        "table3_values": REPRODUCED,
        "table3_force_vs_KI": REPRODUCED,
        "table3_KI_beats_KP": REPRODUCED,
        "table3_force_vs_KP": REPRODUCED,
        "table3_torques": REPRODUCED,
    }
    ours = table3(reproduction, "model")
    assert ours.mean_relative_error() == pytest.approx((0.0,) * 4, abs=1e-12)
    assert len(ours.rows) == 10 and ours.horizon_s == 3.0


def test_verdict_combines_the_readings():
    claim = CLAIMS[0]

    def verdict(*holds):
        return ClaimResult(claim, tuple(Evidence("r", h, "n") for h in holds)).verdict

    assert verdict(True, True) == REPRODUCED
    assert verdict(False, False) == NOT_REPRODUCED
    assert verdict(True, False) == DEPENDS
    assert verdict(None, None) == NOT_EVALUATED
    # An undecided reading leaves "under every reading" and "under none" open ...
    assert verdict(True, None) == NOT_EVALUATED
    assert verdict(False, None) == NOT_EVALUATED
    # ... but not "under one and not the other".
    assert verdict(True, False, None) == DEPENDS


def test_metric_reads_dotted_indexed_and_dotted_names():
    result = CaseResult(None, "completed", "", {  # type: ignore[arg-type]
        "a": {"z": 2.0}, "tau": [3.0, 4.0], "tv_after_0.1s": [5.0, 6.0]}, None)  # fmt: skip
    assert metric(result, "a.z") == 2.0
    assert metric(result, "tau[2]") == 4.0
    assert metric(result, "tv_after_0.1s") == [5.0, 6.0]
    assert metric(result, "tv_after_0.1s[1]") == 5.0
    assert metric(result, "missing.key") is None


# ---------------------------------------------------------------------- the quick run
@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    assert main(["reproduce", "--quick", "--workers", "2", "--quiet", "--out", str(out)]) == 0
    # Its figures were drawn in two processes: kept, with the report that captions them,
    # before a resumed reproduction (below) draws them again in one.
    kept = drawn_in_two_processes(out)
    shutil.copytree(out / "figures", kept / "figures")
    shutil.copy(out / "report.md", kept / "report.md")
    return out


def drawn_in_two_processes(quick_report):
    """Where the quick run's own figures (``--workers 2``) and report are kept."""
    return quick_report.with_name(quick_report.name + "_two_processes")


def read_csv(path):
    with path.open() as stream:
        return list(csv.DictReader(stream))


def test_quick_run_writes_the_report_with_embedded_figures(quick_report):
    markdown = (quick_report / "report.md").read_text()
    page = (quick_report / "report.html").read_text()
    for key in ("fig04", "fig05", "fig06", "fig07", "fig08", "fig09", "table3", "fig10"):
        figure = quick_report / "figures" / f"{key}.png"
        assert figure.stat().st_size > 10_000, key
        assert f"figures/{key}.png" in markdown
    images = re.findall(r'<img [^>]*src="([^"]+)"', page)
    assert len(images) >= 8
    assert all(src.startswith("data:image/png;base64,") for src in images)
    assert "Table 3: paper vs ours" in markdown and "quick" in markdown


def test_quick_table3_has_ten_rows_of_numbers_with_relative_errors(quick_report):
    rows = read_csv(quick_report / "table3.csv")
    assert len(rows) == 10
    assert [(float(r["K_P0"]), float(r["K_I0"])) for r in rows] == [
        (kp, ki) for kp, ki, _ in PAPER_TABLE3
    ]
    for row, (_, _, printed) in zip(rows, PAPER_TABLE3, strict=True):
        for column, paper in zip(("max(x1)", "max(F)", "max(tau1)", "max(tau2)"), printed,
                                 strict=True):  # fmt: skip
            assert float(row[f"{column} paper"]) == paper
            ours = float(row[f"{column} ours"])
            assert float(row[f"{column} relative error"]) == pytest.approx(
                abs(ours - paper) / paper, abs=1e-4
            )
        # max(x1) and max(F) are one peak seen twice: x1 = x1e + F/k.
        assert float(row["max(x1) ours"]) == pytest.approx(
            0.61 + float(row["max(F) ours"]) / 1e4, abs=1e-5
        )
    assert (quick_report / "table3_filtered_derivative.csv").is_file()


def test_quick_trend_claims_that_reproduce(quick_report):
    rows = read_csv(quick_report / "table3.csv")
    peak = {(float(r["K_P0"]), float(r["K_I0"])): float(r["max(F) ours"]) for r in rows}
    # Max F falls as K_I0 rises at a fixed K_P0 ...
    assert peak[(100, 100)] > peak[(100, 150)] > peak[(100, 450)]
    assert peak[(150, 100)] > peak[(150, 150)] > peak[(150, 300)]
    assert peak[(300, 150)] > peak[(300, 300)] > peak[(300, 450)]
    # ... and the paper's K_P0 trend does not reproduce: max F rises with K_P0 here.
    assert peak[(150, 300)] < peak[(300, 300)] < peak[(450, 300)]
    claims = {r["claim"]: r for r in read_csv(quick_report / "claims.csv")}
    assert {r["verdict"] for r in claims.values()} <= VERDICTS
    decided = [r for r in claims.values() if r["verdict"] != NOT_EVALUATED]
    assert len(decided) >= 10
    assert all(re.search(r"\d", r["our numbers"]) for r in decided)
    for key in ("fig04_x2_tracking", "table3_force_vs_KI", "table3_KI_beats_KP",
                "table3_torques", "fig10_smc2_chattering"):  # fmt: skip
        assert claims[key]["verdict"] == REPRODUCED, claims[key]["our numbers"]
    for key in ("table3_force_vs_KP", "fig09_unstable"):
        assert claims[key]["verdict"] == NOT_REPRODUCED, claims[key]["our numbers"]
    # The ERRATA readings decide this one: it holds under one reading only.
    assert claims["fig07_overshoot"]["verdict"] == DEPENDS
    parts = claims["fig07_overshoot"]["our numbers"].split("; ")
    assert next(p for p in parts if p.startswith("x = FK(q) with L̂:")).endswith("(holds)")
    # In 3 s the force of k̂ = 1.5k, 2k with Ḟ = k̂ẋ is still rising: its overshoot is a
    # lower bound (≥) and that reading is undecided, so the claim is not evaluated.
    parts = claims["fig06_overshoot"]["our numbers"].split("; ")
    model = next(p for p in parts if p.startswith("Ḟ = k̂ẋ:"))
    assert "2→≥" in model and model.endswith("(undecided)")
    assert claims["fig06_overshoot"]["verdict"] == NOT_EVALUATED


def test_bad_workers_is_one_line_and_exit_code_2(tmp_path, capsys):
    assert main(["reproduce", "--quick", "--workers", "0", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--workers" in err and "at least 1" in err
    assert not (tmp_path / "report.md").exists()


def test_settling_times_shorten_with_never_settled_runs_ranked_first():
    inf = math.inf
    assert settling_times_shorten([inf, inf, 5.3, 2.5]) is True
    assert settling_times_shorten([inf, 5.3, inf, 2.5]) is False
    assert settling_times_shorten([6.0, 5.3, 5.4]) is False
    assert settling_times_shorten([inf, inf, 2.5]) is None
    assert settling_times_shorten([None, 3.0, 2.0]) is None


def test_an_overshoot_still_rising_at_the_end_is_a_lower_bound():
    # exceeds(a, a is a lower bound, b, b is a lower bound): is the true a above the true b?
    assert exceeds(8.0, False, 7.0, False) is True
    assert exceeds(8.0, True, 7.0, False) is True  # a can only be larger
    assert exceeds(8.0, False, 7.0, True) is None  # b may still pass a
    assert exceeds(7.0, False, 8.0, False) is False
    assert exceeds(7.0, False, 8.0, True) is False  # b can only be larger
    assert exceeds(7.0, True, 8.0, False) is None
    assert exceeds(None, False, 1.0, False) is None
    # Fig. 9 of the full run: λ = 0.1 has not peaked by 10 s; 0.5 → 1 → 2 still falls.
    assert overshoots_increase([(0.0, True), (7.8, False), (7.3, False), (7.2, False)]) is False
    assert overshoots_increase([(4.5, False), (7.3, False), (9.4, True), (9.8, True)]) is None
    assert overshoots_increase([(4.5, False), (7.3, False), (9.4, False)]) is True


def fig09_reproduction(overshoots):
    """Fig. 9's cases, λ = 0.1 ... 128, with the given (overshoot, peak at end) per λ."""
    sweep = load_sweep(paper_experiment("fig09"), FULL, PAPER_CONFIG_DIR)
    results = []
    for case in sweep.expand():
        value, at_end = overshoots.get(case.overrides["controller.lambda"], (7.0, False))
        metrics = {"force_overshoot_percent": value, "force_peak_at_end": at_end}
        results.append(CaseResult(case, "completed", "", metrics, None))
    return Reproduction(FULL, {"fig09": SweepTable(sweep, tuple(results))}, 0.0)


def test_fig09_overshoot_claim_leaves_a_cut_peak_undecided():
    def result(overshoots):
        (claim,) = [r for r in evaluate_claims(fig09_reproduction(overshoots))
                    if r.claim.key == "fig09_overshoot"]  # fmt: skip
        return claim

    rising = {0.1: (1.0, False), 0.5: (3.0, False), 1.0: (5.0, False), 2.0: (6.0, False)}
    assert result(rising).verdict == REPRODUCED
    cut = {**rising, 2.0: (4.0, True)}  # λ = 2 still rising at the end, below λ = 1 so far
    assert result(cut).verdict == NOT_EVALUATED
    assert "2→≥4 %" in result(cut).numbers
    falling = {**rising, 0.1: (0.0, True), 1.0: (7.0, False), 2.0: (6.0, False)}
    assert result(falling).verdict == NOT_REPRODUCED


def test_paper_metrics_flag_a_force_still_rising_at_the_end():
    t = np.linspace(0.0, 3.0, 301)
    arrays = {"t": t, "x": np.zeros((301, 2)), "x_d": np.zeros((301, 2)),
              "v": np.zeros((301, 2)), "tau": np.zeros((301, 2)), "F_d": np.full((301, 1), 20.0)}  # fmt: skip
    meta = {"axes": ["x", "z"]}
    rising = paper_metrics({**arrays, "F": (20.0 * t / 2.0)[:, None]}, meta)
    peaked = paper_metrics({**arrays, "F": (20.0 + np.sin(t))[:, None]}, meta)
    assert rising["force_peak_at_end"] is True
    assert peaked["force_peak_at_end"] is False


def test_a_resumed_reproduction_reruns_nothing_already_journaled(quick_report, monkeypatch):
    from afsmc_pin.experiments.studies import sweep_runner as sweep_module

    monkeypatch.setattr(sweep_module, "run_case", lambda *a: pytest.fail(f"reran {a[2]}"))
    before = read_csv(quick_report / "table3.csv")
    argv = ["reproduce", "--quick", "--resume", "--quiet", "--out", str(quick_report)]
    assert main(argv) == 0
    assert read_csv(quick_report / "table3.csv") == before


@pytest.mark.parametrize("name", ["nominal.yaml", "fig10_comparison.yaml"])
def test_paper_configs_run_afsmc_with_table2(name):
    """The paper's experiments keep Table 2 written out: a left-out θ0 or gain would be
    derived from the model (issue 9) and silently change the reproduced figures."""
    from afsmc_pin.controllers.sliding_mode.afsmc import PAPER_TABLE2
    from afsmc_pin.experiments import load_config
    from afsmc_pin.experiments.config import PROJECT_ROOT
    from afsmc_pin.experiments.runs.build import build_experiment

    config, base_dir = load_config(PROJECT_ROOT / "configs" / "paper" / name, [])
    params = build_experiment(config, base_dir).controller.params
    for key, value in PAPER_TABLE2.items():
        field = "lam" if key == "lambda" else key
        np.testing.assert_allclose(np.asarray(getattr(params, field), dtype=float), value)


def test_figures_drawn_in_two_processes_are_those_drawn_in_one(quick_report, tmp_path):
    from afsmc_pin.reproduce import run_reproduction
    from afsmc_pin.reproduce.figures import write_figures

    reproduction = run_reproduction(quick_report, QUICK, progress=False, resume=True)
    serial = write_figures(reproduction, tmp_path / "one", workers=1)
    names = [[f.path.name for f in figures] for figures in serial.values()]
    assert sum(names, []) == [
        "fig04.png", "fig05.png", "fig06.png", "fig07.png", "fig08.png", "fig09.png",
        "table3.png", "fig10.png",
    ]  # fmt: skip
    # The quick run (--workers 2) drew the same figures, in the same order and with the same
    # captions, in two processes.
    two = drawn_in_two_processes(quick_report)
    report = (two / "report.md").read_text(encoding="utf-8")
    captions = {
        name: caption for caption, name in re.findall(r"!\[([^]]*)\]\(figures/([\w.]+)\)", report)
    }
    assert list(captions) == sum(names, [])
    for one in sum(serial.values(), []):
        assert one.caption == captions[one.path.name], one.path.name
        assert one.path.read_bytes() == (two / "figures" / one.path.name).read_bytes(), (
            one.path.name
        )
