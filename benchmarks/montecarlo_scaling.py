"""Scaling of a Monte Carlo study: the same study on 1 and 2 workers, and executor overhead.

Run: ``python benchmarks/montecarlo_scaling.py [--samples 200] [--out DIR]``. Prints, for
the local process pool and a dask LocalCluster: the study's wall time on 1 and 2 workers
and the speed-up; and the overhead of the executor alone (trivial tasks: per-task time and
tasks per second the dask scheduler sustains). The machine may be shared: repeat and take
medians (``--repeat``).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml

from afsmc_pin.experiments.config import DEFAULT_CONFIG
from afsmc_pin.experiments.executors.executor import Task, make_executor
from afsmc_pin.experiments.studies.montecarlo import MonteCarloStudy, run_study


def study_file(directory: Path, samples: int) -> Path:
    """A study of short runs (0.2 s of the paper's arm at 1 ms), one controller."""
    spec = {
        "name": "scaling",
        "base": str(DEFAULT_CONFIG),
        "samples": samples,
        "seed": 1,
        "overrides": {
            "simulation.duration": 0.2,
            "simulation.step": 1e-3,
            "controller.period": 1e-3,
            "estimates.stiffness": 1.0e4,
        },
        "parameters": {
            "environment.contact.stiffness": {
                "distribution": "lognormal",
                "median": 1.0e4,
                "sigma": 0.5,
            },
        },  # fmt: skip
        "criteria": ["status == completed"],
    }
    path = directory / "scaling.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def identity(x: int) -> int:
    return x


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=200)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--trivial", type=int, default=2000, help="trivial tasks for overhead")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        study = MonteCarloStudy.from_yaml(study_file(Path(scratch), args.samples))
        for dask in (False, True):
            walls = {}
            for workers in (1, 2):
                times = []
                for repeat in range(args.repeat):
                    with make_executor(workers, dask=dask) as executor:
                        start = time.perf_counter()
                        rows = run_study(
                            study, Path(scratch) / f"{dask}{workers}{repeat}", executor,
                            progress=False,
                        )  # fmt: skip
                        times.append(time.perf_counter() - start)
                simulation = statistics.median(
                    r["wall_time_s"] for r in rows if r.get("wall_time_s") is not None
                )
                walls[workers] = statistics.median(times)
                kind = "dask LocalCluster" if dask else "process pool"
                print(
                    f"{kind}, {workers} worker(s): {args.samples} runs in {walls[workers]:.2f} s "
                    f"({walls[workers] * workers / args.samples * 1e3:.0f} ms per run per "
                    f"worker; simulation alone {simulation * 1e3:.0f} ms median)",
                    flush=True,
                )
            speedup = walls[1] / walls[2]
            print(f"  speed-up 1 -> 2 workers: {speedup:.2f} (efficiency {speedup / 2:.0%})")
        for dask in (False, True):
            with make_executor(2, dask=dask) as executor:
                tasks = [Task(identity, (i,)) for i in range(args.trivial)]
                list(executor.run(tasks[:50]))  # warm the workers up
                start = time.perf_counter()
                results = list(executor.run(tasks))
                elapsed = time.perf_counter() - start
            assert sorted(results) == [(i, i) for i in range(args.trivial)]
            kind = "dask LocalCluster" if dask else "process pool"
            print(
                f"{kind}, 2 workers, {args.trivial} trivial tasks: {elapsed:.2f} s = "
                f"{elapsed / args.trivial * 1e3:.2f} ms per task, {args.trivial / elapsed:.0f} "
                "tasks/s"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
