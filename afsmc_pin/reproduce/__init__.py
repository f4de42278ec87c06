"""Reproduce the paper's section 4: its experiments, claims, Table 3, figures and report."""

from afsmc_pin.reproduce.claim_evidence import Evidence
from afsmc_pin.reproduce.claims import CLAIMS, Claim, ClaimResult, evaluate_claims
from afsmc_pin.reproduce.paper_experiments import (
    FULL,
    PAPER_EXPERIMENTS,
    QUICK,
    PaperExperiment,
    RunMode,
    load_sweep,
    paper_experiment,
)
from afsmc_pin.reproduce.report import ReportFiles, write_report
from afsmc_pin.reproduce.results import Reproduction
from afsmc_pin.reproduce.runner import run_reproduction
from afsmc_pin.reproduce.table3 import PAPER_TABLE3, Table3, table3

__all__ = [
    "CLAIMS",
    "FULL",
    "PAPER_EXPERIMENTS",
    "PAPER_TABLE3",
    "QUICK",
    "Claim",
    "ClaimResult",
    "Evidence",
    "PaperExperiment",
    "ReportFiles",
    "Reproduction",
    "RunMode",
    "Table3",
    "evaluate_claims",
    "load_sweep",
    "paper_experiment",
    "run_reproduction",
    "table3",
    "write_report",
]
