"""Cold against warm ``afsmc-pin run``: the first run on a machine (empty kernel cache) and the
next ones (kernels loaded from the disk cache), side by side.

Each round runs ``afsmc-pin run --no-plots --quiet CONFIG`` in a fresh process twice with the
same new, empty ``NUMBA_CACHE_DIR``: the first run compiles (cold), the second loads (warm).
Prints each round and the medians, the wall and CPU times and their ratio, the compile time
the cold run's metrics.json reports, and the load average (the machine may be shared).

    python benchmarks/first_run.py [--rounds 3] [CONFIG]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def timed_run(config: list[str], cache: str, out: Path) -> tuple[float, float, float]:
    """(wall [s], CPU of the child [s], compile_time_s from its metrics) of one run."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "afsmc_pin.cli", "run", *config, "--no-plots", "--quiet",
         "--out", str(out)],
        env={**os.environ, "NUMBA_CACHE_DIR": cache}, check=False, capture_output=True,
    )  # fmt: skip
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    metrics = json.loads((out / "metrics.json").read_text())
    return wall, cpu, float(metrics.get("compile_time_s", 0.0))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", default=None)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    config = [args.config] if args.config else []
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for round_ in range(args.rounds):
            cache = tempfile.mkdtemp(dir=scratch)
            load = os.getloadavg()[0]
            cold = timed_run(config, cache, Path(scratch) / f"cold{round_}")
            warm = timed_run(config, cache, Path(scratch) / f"warm{round_}")
            rows.append((cold, warm, load))
            print(
                f"round {round_ + 1}: cold {cold[0]:.1f} s wall ({cold[1]:.1f} s CPU, "
                f"compile {cold[2]:.1f} s), warm {warm[0]:.1f} s wall ({warm[1]:.1f} s CPU, "
                f"compile {warm[2]:.1f} s): {cold[0] / warm[0]:.1f}x wall, "
                f"{cold[1] / warm[1]:.1f}x CPU; load average {load:.1f}",
                flush=True,
            )
    median = statistics.median
    cold_wall, warm_wall = median(r[0][0] for r in rows), median(r[1][0] for r in rows)
    cold_cpu, warm_cpu = median(r[0][1] for r in rows), median(r[1][1] for r in rows)
    print(
        f"median of {len(rows)}: cold {cold_wall:.1f} s, warm {warm_wall:.1f} s wall "
        f"({cold_wall / warm_wall:.1f}x); CPU cold {cold_cpu:.1f} s, warm {warm_cpu:.1f} s "
        f"({cold_cpu / warm_cpu:.1f}x); compile {median(r[0][2] for r in rows):.1f} s"
    )


if __name__ == "__main__":
    main()
