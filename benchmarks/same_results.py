"""Same results before and after a restructuring: record the logs of a set of runs, compare.

Run with the code before a change: ``python benchmarks/same_results.py record DIR``; then
with the code after it: ``python benchmarks/same_results.py compare DIR`` (a case name or
more after DIR runs only those). Every field of each log is compared with
``np.array_equal`` (NaN equal to NaN, same shape and dtype), and the status, message,
contact-loss time and metrics (timings aside) with ``==``: bit for bit, not to a tolerance
(a metric added since the record is a new key, not a changed result, and is not compared).
Exit code 1 if any case differs. The cases cover the paper's arm, events, the Panda, noise
with measured sensing, online estimation, every controller, pushes and every sensor fault,
three guards firing, contact loss, the 3-link wall, the UR5 ball and two estimated models
unlike the plant (about 12 s in all).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from afsmc_pin.experiments import load_config, run_experiment

NOMINAL = "configs/paper/nominal.yaml"
MILLISECOND = ["controller.period=1e-3", "simulation.step=1e-3"]
FAULTS = (
    "events=[{type: push, at: 0.1, duration: 0.05, force: [0, 0, -50]}, "
    "{type: sensor_bias, at: 0.2, duration: 0.1, value: [1, 0, 0]}, "
    "{type: sensor_noise, at: 0.3, duration: 0.1, std: 0.5}, "
    "{type: sensor_drift, at: 0.4, rate: [1, 0, 0]}, "
    "{type: sensor_saturation, at: 0.5, limit: 15}]"
)
#: case name -> (config, overrides)
CASES: dict[str, tuple[str, list[str]]] = {
    "nominal": (NOMINAL, ["simulation.duration=1.0"]),
    "events": ("configs/events/paper_events.yaml", [*MILLISECOND, "simulation.duration=7.5"]),
    "panda": ("configs/arms/panda_table_circle.yaml", ["simulation.duration=1.5"]),
    "noise_measured": (
        NOMINAL,
        ["simulation.duration=0.5", "sensing.force_noise_std=0.5", "sensing.position=measured"],
    ),
    "online": (NOMINAL, ["simulation.duration=0.5", "estimates.online={type: rls}"]),
    "smc2": (NOMINAL, ["simulation.duration=0.3", "controller.type=smc2"]),
    "hybrid_pid": (NOMINAL, ["simulation.duration=0.3", "controller.type=hybrid_pid"]),
    "impedance": (NOMINAL, ["simulation.duration=0.3", "controller.type=impedance"]),
    "ideal": (NOMINAL, ["simulation.duration=0.3", "controller.type=ideal"]),
    "push_faults": (NOMINAL, [*MILLISECOND, "simulation.duration=1.0", FAULTS]),
    "diverge_speed": (
        NOMINAL,
        ["simulation.duration=0.5", "simulation.guards.max_joint_velocity=0.05"],
    ),
    "diverge_torque": (NOMINAL, ["simulation.duration=0.5", "simulation.guards.max_torque=50"]),
    "diverge_distance": (
        NOMINAL,
        ["simulation.duration=0.5", "simulation.guards.max_distance=0.01"],
    ),
    "contact_lost": (
        NOMINAL,
        [
            *MILLISECOND,
            "simulation.duration=1.0",
            "events=[{type: gap, at: 0.2, duration: 0.5, depth: 0.05}]",
        ],
    ),
    "planar3": ("configs/arms/planar3_wall.yaml", ["simulation.duration=0.5"]),
    "ur5_ball": ("configs/arms/ur5_ball_circle.yaml", ["simulation.duration=0.5"]),
    # An estimated model unlike the plant's: its start state and references are its own.
    "link_length": (NOMINAL, ["simulation.duration=2.0", "estimates.robot.link_length_scale=1.2"]),
    "fig10_smc2": ("configs/paper/fig10_comparison.yaml", ["simulation.duration=2.0"]),
}
#: not results: how long a run took (and compiled), ignored in the record and the compare
TIMING_METRICS = (
    "wall_time_s",
    "wall_time_per_simulated_second",
    "compile_time_s",
    "build_compile_time_s",
)


def run_case(name: str) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """The log of a case, and its status, message, contact-loss time and metrics (as JSON)."""
    path, overrides = CASES[name]
    config, base_dir = load_config(path, overrides)
    result = run_experiment(config, base_dir, plots=False)
    metrics = {k: v for k, v in result.metrics.items() if k not in TIMING_METRICS}
    outcome = {
        "status": result.meta["status"],
        "message": result.meta["message"],
        "contact_loss_time": result.meta["contact_loss_time"],
        "metrics": metrics,
    }
    return result.arrays, json.loads(json.dumps(outcome, default=str))


def differences(
    arrays: dict[str, np.ndarray], outcome: dict[str, Any], directory: Path, name: str
) -> list[str]:
    """What differs from the recorded case (empty: bit for bit the same)."""
    recorded = dict(np.load(directory / f"{name}.npz"))
    recorded_outcome = json.loads((directory / f"{name}.json").read_text())
    found = []
    if list(recorded) != list(arrays):
        found.append(f"fields {list(recorded)} -> {list(arrays)}")
    for key in set(recorded) & set(arrays):
        old, new = recorded[key], arrays[key]
        if old.shape != new.shape or old.dtype != new.dtype:
            found.append(f"{key}: {old.shape} {old.dtype} -> {new.shape} {new.dtype}")
        elif not np.array_equal(old, new, equal_nan=True):
            gap = np.nanmax(np.abs(old.astype(float) - new.astype(float)))
            found.append(f"{key}: differs by up to {gap:.3g}")
    for key, value in recorded_outcome.items():
        if key == "metrics":  # a metric added since the record is not a changed result
            changed = [
                name
                for name in value
                if name not in TIMING_METRICS and outcome[key].get(name, object()) != value[name]
            ]
            if changed:
                found.append(f"metrics differ: {', '.join(changed)}")
        elif outcome[key] != value:
            found.append(f"{key} differs")
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", choices=("record", "compare"))
    parser.add_argument("directory", type=Path)
    parser.add_argument("cases", nargs="*", help=f"default: all ({', '.join(CASES)})")
    args = parser.parse_args()
    args.directory.mkdir(parents=True, exist_ok=True)
    failed = 0
    for name in args.cases or list(CASES):
        arrays, outcome = run_case(name)
        if args.mode == "record":
            np.savez(args.directory / f"{name}.npz", **arrays)
            (args.directory / f"{name}.json").write_text(json.dumps(outcome, indent=1))
            print(f"{name}: recorded, {outcome['status']}, {len(arrays.get('t', []))} rows")
            continue
        found = differences(arrays, outcome, args.directory, name)
        failed += bool(found)
        print(f"{name}: " + ("same" if not found else "; ".join(found)), flush=True)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
